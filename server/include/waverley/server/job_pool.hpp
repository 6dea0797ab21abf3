// A fixed set of worker threads draining a bounded FIFO. Planning runs here rather than on the
// HTTP threads, so a slow Monte Carlo job never blocks health checks or status reads, and the
// bound turns overload into an immediate "queue full" instead of unbounded memory.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace waverley::server {

class JobPool {
 public:
  JobPool(std::size_t workers, std::size_t capacity);
  ~JobPool();  // stops: running jobs finish, queued ones are dropped (the store still has them)
  JobPool(const JobPool&) = delete;
  JobPool& operator=(const JobPool&) = delete;

  // False when the queue already holds `capacity` jobs or the pool is stopping.
  bool try_submit(std::function<void()> job);
  // Queues `job` whatever the queue holds (false only when the pool is stopping): for work that
  // was already acknowledged, such as missions a previous process left unfinished. The bound
  // governs the admission of new work only.
  bool submit_acknowledged(std::function<void()> job);
  void stop();

  std::size_t queued() const;
  std::size_t running() const;

 private:
  void run();

  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t running_ = 0;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace waverley::server
