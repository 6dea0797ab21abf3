#include "waverley/server/rate_limit.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::server {

std::optional<int> RateLimiter::take(const std::string& key, Clock::time_point now) {
  if (limit_.per_second <= 0.0) return std::nullopt;
  std::lock_guard lock(mutex_);
  if (buckets_.size() >= next_sweep_) forget_full(now);
  auto [it, fresh] = buckets_.try_emplace(key, Bucket{limit_.burst, now});
  Bucket& b = it->second;
  if (!fresh) {
    const double elapsed = std::chrono::duration<double>(now - b.at).count();
    b.tokens = std::min(limit_.burst, b.tokens + std::max(0.0, elapsed) * limit_.per_second);
    b.at = now;
  }
  if (b.tokens >= 1.0) {
    b.tokens -= 1.0;
    return std::nullopt;
  }
  const double wait_s = (1.0 - b.tokens) / limit_.per_second;
  return std::max(1, static_cast<int>(std::ceil(wait_s)));
}

void RateLimiter::forget_full(Clock::time_point now) {
  for (auto it = buckets_.begin(); it != buckets_.end();) {
    const double elapsed = std::chrono::duration<double>(now - it->second.at).count();
    if (it->second.tokens + elapsed * limit_.per_second >= limit_.burst) {
      it = buckets_.erase(it);
    } else {
      ++it;
    }
  }
  next_sweep_ = std::max<std::size_t>(1024, 2 * buckets_.size());
}

}  // namespace waverley::server
