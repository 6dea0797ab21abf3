// Mission lifecycle: validate and store a posted mission, plan it (a job in the store, claimed
// by this replica's workers or another's), report status and progress, serve plan versions.
// HTTP handlers stay thin and call only this.
#pragma once

#include "waverley/protocol/mission.hpp"
#include "waverley/server/events.hpp"
#include "waverley/server/job_workers.hpp"
#include "waverley/server/plan_state_cache.hpp"
#include "waverley/server/store.hpp"

#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace waverley::server {

// Bounds on what one request may ask the planner to do, checked right after parsing and before
// anything is stored or queued: the Monte Carlo and solver costs grow with each of these.
struct MissionLimits {
  std::size_t max_tasks = 500;
  std::size_t max_vehicles = 16;
  int max_samples = 100000;
  int max_scenarios = 20000;
  double max_time_limit_s = 60.0;
};

// The stored vessel profile of a name (POST /v1/vessels), for vehicles[].vessel; nothing when
// there is none.
using VesselLookup = std::function<std::optional<nlohmann::json>(const std::string& name)>;

// Throws Error(kTooLarge) naming the field over a limit.
void check_limits(const protocol::Mission& mission, bool geojson, const MissionLimits& limits);

// The body parsed once and checked against `limits`: the task and vehicle counts on the raw
// document first (so that 100,000 tasks are refused before they are parsed one by one), then
// the parsed mission. Throws the 400 / 404 / 413. Vessel names resolve to the presets, then to
// `stored` profiles.
protocol::Mission parse_limited_mission(const std::string& body, const MissionLimits& limits,
                                        const VesselLookup& stored = {});

struct MissionStatus {
  MissionRecord record;
  double progress = 0.0;  // 0-1; 1 once ready
  std::optional<int> plan_version;
};

class MissionService {
 public:
  // `events`, when given, receives a "status" event on every status change of a mission.
  // `stored_vessels` resolves vehicles[].vessel names that are not presets; such a vessel is
  // inlined into the stored mission, so that the mission never depends on the profile table.
  MissionService(Store& store, JobSettings jobs, std::size_t queue_capacity,
                 MissionLimits limits = {}, EventBus* events = nullptr,
                 VesselLookup stored_vessels = {});
  ~MissionService();
  MissionService(const MissionService&) = delete;
  MissionService& operator=(const MissionService&) = delete;

  // Parses and validates synchronously (throws waverley::Error: the caller's 400), stores the
  // mission and queues its planning job (throws kQueueFull when `queue_capacity` missions are
  // queued already, counted in the store, so across replicas; the mission is then not stored,
  // so the client can simply retry). Returns the new id.
  std::string create(const std::string& body);

  // Nothing for an unknown id. With a positive `wait`, blocks until the mission is ready or
  // failed, or the wait is over.
  std::optional<MissionStatus> status(const std::string& id, std::chrono::milliseconds wait = {});
  std::optional<PlanRecord> latest_plan(const std::string& id);

  // Re-queues the missions this replica's previous process left planning (on SQLite: any
  // process's, since one owns the file; other replicas' dead claims are taken over when their
  // lease runs out), regardless of the queue bound, which governs only the admission of new
  // missions: an acknowledged mission is never failed by a restart. Then starts the workers.
  void resume_unfinished();

  // The drain's start: no further job starts (queued ones stay "queued" in the store for the
  // next start), status waits return at once; running jobs go on until stop(). A closed event
  // bus (Server::drain closes it first) means the same.
  void drain();
  bool draining() const;

  // Running jobs finish; queued ones stay "queued" in the store for the next start.
  void stop();

  // Planning states for replans: filled when a planning job finishes (see plan_state_cache.hpp).
  PlanStateCache& plan_states() { return plan_states_; }

  std::size_t jobs_queued() const { return store_.queued_jobs(JobKind::kMission); }
  std::size_t jobs_running() const { return jobs_.running(); }

 private:
  void run_job(const std::string& id);
  // The job's end, written only while this replica still holds the job.
  void finish(const std::string& id, const std::string* plan_json, const std::string& status,
              const std::string& error);
  void announce(const std::string& id, const std::string& status, const std::string& error = {});

  Store& store_;
  std::string replica_;
  std::size_t queue_capacity_;
  MissionLimits limits_;
  EventBus* events_;
  VesselLookup stored_vessels_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::map<std::string, double> progress_;  // missions being planned by this process
  bool stopping_ = false;
  std::atomic<bool> draining_{false};
  PlanStateCache plan_states_;
  JobWorkers jobs_;  // last: destroyed (joined) first, while the members its jobs use still live
};

// The mission document as the server accepts it (native JSON or GeoJSON). Vessels may be
// built-in presets, `stored` vessel profiles or inline objects; file paths are refused because a
// request must not make the server read arbitrary files.
nlohmann::json parse_body_json(const std::string& body);
protocol::Mission parse_mission_document(const nlohmann::json& document,
                                         const VesselLookup& stored = {});
protocol::Mission parse_mission_body(const std::string& body);

// `document` with every vehicles[].vessel that names a stored profile (not a preset) replaced by
// the profile's vessel object, its name kept in "vessel_ref". Unchanged when none does.
nlohmann::json inline_stored_vessels(nlohmann::json document, const VesselLookup& stored);

}  // namespace waverley::server
