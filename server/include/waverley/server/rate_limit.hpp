// Per-vehicle rate limits on the vehicle endpoints that write (replans, telemetry): a token
// bucket per (mission, vehicle), so that one vehicle token cannot take the server's write
// bandwidth and disk for itself. Over the limit: 429 rate_limited with Retry-After.
#pragma once

#include <chrono>
#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>

namespace waverley::server {

// A bucket of `burst` requests refilled at `per_second`; per_second 0 means no limit.
struct RateLimit {
  double per_second = 0.0;
  double burst = 1.0;
};

// The defaults are far above what a vehicle needs (a replan per task reached, telemetry at
// about 1 Hz) and above what the load test asks even back to back (16 vehicles on one mission:
// about 35 replans/s each, telemetry at 1 Hz), so they only stop a runaway client.
struct RateLimits {
  RateLimit replan{50.0, 100.0};
  RateLimit telemetry{20.0, 100.0};
};

class RateLimiter {
 public:
  using Clock = std::chrono::steady_clock;
  explicit RateLimiter(RateLimit limit) : limit_(limit) {}

  // Takes one request from `key`'s bucket. Nothing when it may go on; otherwise the whole
  // seconds until the bucket holds a request again (at least 1: the Retry-After value).
  std::optional<int> take(const std::string& key, Clock::time_point now = Clock::now());

 private:
  struct Bucket {
    double tokens = 0.0;
    Clock::time_point at;
  };
  // Forgets buckets that have refilled completely (they are the same as a new one), so the
  // map holds only the vehicles active in the last burst / per_second seconds.
  void forget_full(Clock::time_point now);

  RateLimit limit_;
  std::mutex mutex_;
  std::unordered_map<std::string, Bucket> buckets_;
  std::size_t next_sweep_ = 1024;
};

}  // namespace waverley::server
