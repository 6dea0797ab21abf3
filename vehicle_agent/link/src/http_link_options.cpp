#include "waverley/agent/http_link.hpp"

#include "waverley/protocol/invalid.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

bool positive_seconds(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool HttpLinkOptions::IsValid(std::string* why) const {
  if (server_url.rfind("http://", 0) != 0 && server_url.rfind("https://", 0) != 0) {
    return invalid(why, "server_url: expected http://host[:port] or https://host[:port]");
  }
  if (server_url.find('/', server_url.find("//") + 2) != std::string::npos) {
    return invalid(why, "server_url: no path expected after host[:port]");
  }
  if (token.empty()) return invalid(why, "token: required (the vehicle's bearer token)");
  if (mission.empty()) return invalid(why, "mission: required");
  if (vehicle.empty()) return invalid(why, "vehicle: required");
  if (!positive_seconds(request_timeout_s)) return invalid(why, "request_timeout_s: expected > 0");
  if (!positive_seconds(telemetry_period_s))
    return invalid(why, "telemetry_period_s: expected > 0");
  if (!positive_seconds(command_poll_period_s)) {
    return invalid(why, "command_poll_period_s: expected > 0");
  }
  if (max_batch < 1 || max_batch > protocol::kMaxTelemetryBatch) {
    return invalid(why, "max_batch: expected 1 to " + std::to_string(protocol::kMaxTelemetryBatch));
  }
  if (!ca_file.empty() && server_url.rfind("https://", 0) != 0) {
    return invalid(why, "ca_file: only for an https:// server_url");
  }
  return true;
}

}  // namespace waverley::agent
