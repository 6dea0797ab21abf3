// ServerConfig::validate: every field checked in one place, naming the field by its
// waverley-server option, so that main.cpp's flags, a config file and tests that build a
// ServerConfig by hand all get the same refusal, before anything is opened or bound.
#include "waverley/protocol/error.hpp"
#include "waverley/server/server.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

namespace waverley::server {
namespace {

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw Error(ErrorCode::kInvalidField, what, field);
}

// "*" or scheme://host[:port] as browsers send it in Origin: no path, no whitespace, nothing
// that could end the header line.
bool is_origin(const std::string& o) {
  if (o == "*") return true;
  const std::size_t scheme = o.find("://");
  if (scheme == std::string::npos || scheme == 0 || scheme + 3 >= o.size()) return false;
  for (char c : o) {
    if (static_cast<unsigned char>(c) <= ' ' || c == 0x7f || c == ',') return false;
  }
  return o.find('/', scheme + 3) == std::string::npos;
}

}  // namespace

void ServerConfig::validate() const {
  require(!host.empty(), "--host", "must not be empty");
  require(port >= 0 && port <= 65535, "--port", "must be in [0, 65535] (0: any free port)");
  require(!db.empty(), "--db", "must not be empty");
  require(replica_id.size() <= 64 && std::all_of(replica_id.begin(), replica_id.end(),
                                                 [](unsigned char ch) {
                                                   return std::isalnum(ch) || ch == '-' ||
                                                          ch == '_' || ch == '.' || ch == ':';
                                                 }),
          "--replica-id", "must be at most 64 letters, digits and - _ . :");
  require(job_lease_s >= 3 && job_lease_s <= 3600, "--job-lease", "must be in [3, 3600] seconds");
  require(http_threads >= 1, "--threads", "must be at least 1");
  require(replan_threads >= 1, "--replan-threads", "must be at least 1");
  require(job_workers >= 1, "--job-workers", "must be at least 1");
  // queue_capacity 0 is allowed: a queue that holds nothing (every POST /v1/missions 503s).
  http.validate();
  require(limits.max_tasks >= 1, "--max-tasks", "must be at least 1");
  require(limits.max_vehicles >= 1, "--max-vehicles", "must be at least 1");
  require(limits.max_samples >= 1, "--max-samples", "must be at least 1");
  require(limits.max_scenarios >= 0, "--max-scenarios", "must not be negative");
  require(std::isfinite(limits.max_time_limit_s) && limits.max_time_limit_s > 0.0,
          "--max-time-limit", "must be a positive number of seconds");
  require(campaign_workers >= 1, "--campaign-workers", "must be at least 1");
  require(campaign_threads >= 1, "--campaign-threads", "must be at least 1");
  require(max_campaign_runs >= 1, "--max-campaign-runs", "must be at least 1");
  require(max_campaign_missions >= 1, "--max-campaign-missions", "must be at least 1");
  require(tls_cert.empty() == tls_key.empty(), tls_cert.empty() ? "--tls-cert" : "--tls-key",
          "TLS needs both a certificate and a key");
  require(cors_origin.empty() || is_origin(cors_origin), "--cors-origin",
          "must be * or an origin such as https://ops.example.org (scheme://host[:port], no "
          "path)");
  // Retention and rate limits (the retention counts take any value: 0 keeps everything).
  const auto check_rate = [](const RateLimit& r, const std::string& rate,
                             const std::string& burst) {
    require(std::isfinite(r.per_second) && r.per_second >= 0.0, rate,
            "must be a number of requests per second >= 0 (0: no limit)");
    require(std::isfinite(r.burst) && r.burst >= 1.0, burst, "must be at least 1 request");
  };
  check_rate(rate_limits.replan, "--replan-rate", "--replan-burst");
  check_rate(rate_limits.telemetry, "--telemetry-rate", "--telemetry-burst");
}

void HttpLimits::validate() const {
  using std::chrono::milliseconds;
  const auto positive = [](milliseconds t) { return t.count() > 0; };
  require(positive(idle_timeout), "--idle-timeout", "must be a positive number of seconds");
  require(positive(head_timeout), "--head-timeout", "must be a positive number of seconds");
  require(positive(body_timeout), "--body-timeout", "must be a positive number of seconds");
  require(positive(write_timeout), "--write-timeout", "must be a positive number of seconds");
  require(keepalive_max_requests >= 1, "--keepalive-max-requests", "must be at least 1");
  require(max_url_bytes >= 64, "--max-url-bytes", "must be at least 64");
  require(max_head_bytes >= max_url_bytes + 64, "--max-head-bytes",
          "must be at least --max-url-bytes + 64 (the head holds the request line)");
  require(max_header_count >= 8, "--max-headers", "must be at least 8");
  require(max_body_bytes >= 1, "--max-body-mb", "must be more than 0");
  require(body_budget_bytes >= max_body_bytes, "--body-budget-mb",
          "must be at least --max-body-mb (one largest body must fit)");
  require(max_connections >= 1, "--max-connections", "must be at least 1");
  require(max_connections_per_client >= 1 && max_connections_per_client <= max_connections,
          "--max-connections-per-client", "must be in [1, --max-connections]");
  require(max_event_streams >= 1, "--max-event-streams", "must be at least 1");
  require(max_queued_requests >= 1, "--max-queued-requests", "must be at least 1");
}

}  // namespace waverley::server
