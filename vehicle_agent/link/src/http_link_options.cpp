#include "waverley/agent/http_link.hpp"

#include <cmath>

namespace waverley::agent {
namespace {

bool fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

bool positive_seconds(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool HttpLinkOptions::IsValid(std::string* why) const {
  if (server_url.rfind("http://", 0) != 0 && server_url.rfind("https://", 0) != 0) {
    return fail(why, "server_url: expected http://host[:port] or https://host[:port]");
  }
  if (server_url.find('/', server_url.find("//") + 2) != std::string::npos) {
    return fail(why, "server_url: no path expected after host[:port]");
  }
  if (token.empty()) return fail(why, "token: required (the vehicle's bearer token)");
  if (mission.empty()) return fail(why, "mission: required");
  if (vehicle.empty()) return fail(why, "vehicle: required");
  if (!positive_seconds(request_timeout_s)) return fail(why, "request_timeout_s: expected > 0");
  if (!positive_seconds(telemetry_period_s)) return fail(why, "telemetry_period_s: expected > 0");
  if (!positive_seconds(command_poll_period_s)) {
    return fail(why, "command_poll_period_s: expected > 0");
  }
  if (max_batch < 1 || max_batch > kServerMaxTelemetryBatch) {
    return fail(why, "max_batch: expected 1 to " + std::to_string(kServerMaxTelemetryBatch));
  }
  if (!ca_file.empty() && server_url.rfind("https://", 0) != 0) {
    return fail(why, "ca_file: only for an https:// server_url");
  }
  return true;
}

}  // namespace waverley::agent
