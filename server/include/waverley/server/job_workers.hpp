// The workers of one kind of job (missions' planning, campaigns): jobs are queued in the store
// and each worker claims the next with a lease (Store::claim_job), so that any replica sharing
// the database plans what any other accepted, and a job whose replica died is taken over when
// its lease runs out. A keeper thread renews this replica's leases. Used by MissionService and
// CampaignService.
#pragma once

#include "waverley/server/store.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace waverley::server {

struct JobSettings {
  std::size_t workers = 1;
  std::string replica;  // who claims (ServerConfig::replica_id)
  int lease_s = 15;     // a claim not renewed for this long is taken over
  // How often an idle worker looks for jobs another replica queued (a job queued here wakes
  // one at once).
  std::chrono::milliseconds poll{250};
};

class JobWorkers {
 public:
  // `run` plans the claimed job and writes its end itself (only while still holding it).
  using Run = std::function<void(const std::string& id)>;
  JobWorkers(Store& store, JobKind kind, JobSettings settings, Run run);
  ~JobWorkers();
  JobWorkers(const JobWorkers&) = delete;
  JobWorkers& operator=(const JobWorkers&) = delete;

  // Starts the workers and the lease keeper (once).
  void start();
  void wake();   // a job was queued here
  void pause();  // no further claims (a drain): queued jobs stay queued
  // Claims stop, running jobs finish, the threads are joined.
  void stop();
  std::size_t running() const { return running_; }

 private:
  void work();
  void keep_leases();

  Store& store_;
  JobKind kind_;
  JobSettings settings_;
  Run run_;
  std::mutex mutex_;
  std::condition_variable wake_;     // workers: a job queued here, or stopping
  std::condition_variable stopped_;  // the lease keeper
  std::uint64_t wakes_ = 0;
  bool started_ = false;
  bool stopping_ = false;
  std::atomic<bool> paused_{false};
  std::atomic<std::size_t> running_{0};
  std::vector<std::thread> threads_;
};

}  // namespace waverley::server
