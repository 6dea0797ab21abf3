// The per-vehicle rate limits of the vehicle write endpoints (replan, telemetry POST): one
// RateLimiter per endpoint, keyed by mission and vehicle; over the limit the handler answers 429
// rate_limited with Retry-After (whole seconds until the bucket holds a request again).
#pragma once

#include "waverley/protocol/error.hpp"
#include "waverley/server/rate_limit.hpp"

#include <httplib.h>

#include <string>

namespace waverley::server {

// Takes one request of (mission, vehicle) from `limiter`; throws Error(kRateLimited) after
// setting Retry-After when the bucket is empty. `what` names the endpoint in the message.
inline void take_or_throw(RateLimiter& limiter, const std::string& mission,
                          const std::string& vehicle, const char* what, httplib::Response& res) {
  if (const auto retry_after = limiter.take(mission + '\n' + vehicle)) {
    res.set_header("Retry-After", std::to_string(*retry_after));
    throw Error(ErrorCode::kRateLimited, std::string("too many ") + what + " for vehicle " +
                                             vehicle + "; retry after " +
                                             std::to_string(*retry_after) + " s");
  }
}

}  // namespace waverley::server
