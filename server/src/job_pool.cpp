#include "waverley/server/job_pool.hpp"

namespace waverley::server {

JobPool::JobPool(std::size_t workers, std::size_t capacity) : capacity_(capacity) {
  for (std::size_t i = 0; i < workers; ++i) workers_.emplace_back([this] { run(); });
}

JobPool::~JobPool() { stop(); }

bool JobPool::try_submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || queue_.size() >= capacity_) return false;
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

bool JobPool::submit_acknowledged(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return false;
    queue_.push_back(std::move(job));
  }
  cv_.notify_one();
  return true;
}

void JobPool::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    queue_.clear();
  }
  cv_.notify_all();
  for (auto& w : workers_) {
    if (w.joinable()) w.join();
  }
}

std::size_t JobPool::queued() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

void JobPool::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      ++running_;
    }
    job();  // jobs catch their own errors: one bad mission must not kill a worker
    std::lock_guard lock(mutex_);
    --running_;
  }
}

// Counted by run() above, under the same mutex.
std::size_t JobPool::running() const {
  std::lock_guard lock(mutex_);
  return running_;
}

}  // namespace waverley::server
