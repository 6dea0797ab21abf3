// Outcome campaigns as server jobs (POST /v1/campaigns): validate the request and store it
// (every mission inlined, so the campaign never depends on the missions table), run it with
// campaign/ on job workers of their own (claimed from the store, as missions are), report progress
// (runs done of the total), store the CLI's outputs (summary.json, runs.csv, the SVG plots) and
// serve them. Private to server/src.
//
// Workers of their own rather than the planning ones: a campaign may fly for hours, and missions
// queued behind it would wait for all of it; the planning pool's semantics (one job at a time,
// each on every core) suit short jobs that operators wait for. Campaign jobs fly on
// `threads` threads each (CampaignOptions::threads), not every hardware thread, so planning keeps
// cores to itself.
#pragma once

#include "waverley/server/events.hpp"
#include "waverley/server/job_workers.hpp"
#include "waverley/server/missions.hpp"
#include "waverley/server/store.hpp"

#include "campaign_store.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace waverley::server {

struct CampaignSettings {
  std::size_t workers = 1;  // campaigns at a time
  std::size_t queue = 16;   // campaigns waiting; 503 queue_full beyond
  std::size_t threads = 2;  // flight threads per campaign
  int max_runs = 10000;     // per mission (413 beyond)
  std::size_t max_missions = 8;
  MissionLimits mission_limits;  // each mission's, as POST /v1/missions
  JobSettings jobs;              // its workers are `workers`
};

class CampaignService {
 public:
  CampaignService(Store& store, CampaignSettings settings, EventBus* events,
                  VesselLookup stored_vessels);
  ~CampaignService();
  CampaignService(const CampaignService&) = delete;
  CampaignService& operator=(const CampaignService&) = delete;

  // Validates (throws the 400 / 404 / 413 naming the field), stores and queues the campaign
  // (throws kQueueFull when the pool's queue is full: the campaign is then stored as failed).
  // Returns the new campaign's status document.
  nlohmann::json create(const std::string& body);

  // The status document; nothing for an unknown id. A positive `wait` blocks until the campaign
  // is done or failed, the wait is over or the server drains.
  std::optional<nlohmann::json> status(const std::string& id, std::chrono::milliseconds wait = {});
  nlohmann::json list();  // {"campaigns": [status, ...]}, newest first
  bool exists(const std::string& id);
  // An output of a done campaign ("summary.json", "runs.csv", "<mission>-reward.svg", ...).
  // Throws kNotFound for an unknown campaign, one not done yet, or no such output.
  std::string output(const std::string& id, const std::string& name);

  // Re-queues every campaign this replica's earlier process left running (as missions do),
  // flown from its first run, whatever the queue bound (acknowledged work is not failed by a
  // restart); then starts the workers.
  void resume_unfinished();

  // The drain's start: no queued campaign starts, and a running one stops at its next run
  // boundary and goes back to "queued" (the next start flies it from the beginning).
  void drain();
  // As drain, then joins the pool's workers.
  void stop();

  std::size_t jobs_queued() const { return missions_.queued_jobs(JobKind::kCampaign); }
  std::size_t jobs_running() const { return jobs_.running(); }

 private:
  nlohmann::json status_document(const CampaignRecord& record);
  void run_job(const std::string& id);
  // Stores the status and announces it on the event bus (under the campaign's id).
  void set_status(const std::string& id, const std::string& status, const std::string& error = {});
  void announce(const std::string& id, const std::string& status, const std::string& error = {});

  Store& missions_;
  CampaignStore store_;
  CampaignSettings settings_;
  EventBus* events_;
  VesselLookup stored_vessels_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, std::size_t> runs_done_;  // campaigns running in this process
  // Set by drain/stop: run_campaign checks it before each run (CampaignOptions::cancel).
  std::atomic<bool> cancel_{false};
  JobWorkers jobs_;  // last: destroyed (joined) first, while the members its jobs use still live
};

}  // namespace waverley::server
