// A small fork-join loop for the Monte Carlo builders (matrix rows, leg rows, flights).
#pragma once

#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace waverley::energy {

// Runs fn(k) for k in [0, count) on `threads` threads; rethrows the first exception.
template <typename Fn>
void parallel_for(std::size_t count, int threads, Fn fn) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex mutex;
  auto work = [&] {
    try {
      for (std::size_t k = next++; k < count && !failed; k = next++) fn(k);
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& thread : pool) thread.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace waverley::energy
