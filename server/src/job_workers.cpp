#include "waverley/server/job_workers.hpp"

#include <exception>
#include <iostream>

namespace waverley::server {

JobWorkers::JobWorkers(Store& store, JobKind kind, JobSettings settings, Run run)
    : store_(store), kind_(kind), settings_(std::move(settings)), run_(std::move(run)) {}

JobWorkers::~JobWorkers() { stop(); }

void JobWorkers::start() {
  std::lock_guard lock(mutex_);
  if (started_ || stopping_) return;
  started_ = true;
  for (std::size_t i = 0; i < settings_.workers; ++i) threads_.emplace_back([this] { work(); });
  threads_.emplace_back([this] { keep_leases(); });
}

void JobWorkers::wake() {
  {
    std::lock_guard lock(mutex_);
    ++wakes_;
  }
  wake_.notify_one();
}

void JobWorkers::pause() {
  paused_ = true;
  wake_.notify_all();
}

void JobWorkers::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  paused_ = true;
  wake_.notify_all();
  stopped_.notify_all();
  for (auto& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void JobWorkers::work() {
  for (;;) {
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(mutex_);
      seen = wakes_;
    }
    std::optional<std::string> id;
    if (!paused_) {
      try {
        id = store_.claim_job(kind_, settings_.replica, settings_.lease_s);
      } catch (const std::exception& e) {  // the database away for a moment: try again later
        std::cerr << "jobs: claim failed: " << e.what() << "\n";
      }
    }
    if (id) {
      ++running_;
      try {
        run_(*id);  // jobs catch their own errors; this is for the database failing under them
      } catch (const std::exception& e) {
        std::cerr << "jobs: " << *id << " stopped: " << e.what() << "; queued again\n";
        try {
          store_.requeue(kind_, *id, settings_.replica);
        } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): its lease runs out
        }
      }
      --running_;
      continue;
    }
    std::unique_lock lock(mutex_);
    wake_.wait_for(lock, settings_.poll, [&] { return stopping_ || wakes_ != seen; });
    if (stopping_) return;
  }
}

void JobWorkers::keep_leases() {
  // Three renewals per lease: a renewal late by a loaded machine still lands in time.
  const auto every = std::chrono::milliseconds(settings_.lease_s * 1000 / 3);
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      if (stopped_.wait_for(lock, every, [this] { return stopping_; })) return;
    }
    if (running_ == 0) continue;
    try {
      store_.renew_leases(kind_, settings_.replica, settings_.lease_s);
    } catch (const std::exception& e) {
      std::cerr << "jobs: lease renewal failed: " << e.what() << "\n";
    }
  }
}

}  // namespace waverley::server
