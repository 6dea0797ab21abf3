// The time limit, checked cheaply from inside every loop of the search (construction included).
#pragma once

#include <atomic>
#include <chrono>

namespace waverley::solver::internal {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  Deadline(Clock::time_point start, double seconds)
      : start_(start),
        limited_(seconds > 0.0),
        end_(start + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(limited_ ? seconds : 0.0))) {}

  // True once the limit has passed (latched, and shared by all threads).
  bool Expired() const {
    if (expired_.load(std::memory_order_relaxed)) return true;
    if (!limited_) return false;
    if (Clock::now() >= end_) {
      expired_.store(true, std::memory_order_relaxed);
      return true;
    }
    return false;
  }
  double Elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  Clock::time_point start_;
  bool limited_;
  Clock::time_point end_;
  mutable std::atomic<bool> expired_{false};
};

}  // namespace waverley::solver::internal
