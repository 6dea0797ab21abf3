// The agent's link to the shoreside planning server. Every call returns at once: the onboard loop
// never waits on the network. An HTTP link does its requests on its own thread; the in-process
// link of `waverley sim` answers at once. The documents are the server's v1 JSON:
//  - a plan: {"mission", "plan_version", "status", "method", "vehicle": {...}}, as
//    GET /v1/missions/{id}/vehicles/{vehicle}/plan and the replan answer give it;
//  - a replan request: {"request_id", "plan_version", "completed", "skipped", "task_energies",
//    "location": {"x", "y"} or {"lat", "lon"}, "energy_consumed_j"};
//  - a telemetry sample: one element of the telemetry POST's "samples";
//  - an operator command: {"seq", "command": "pause" | "resume" | "goto" | "return_home", ...}.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

enum class LinkStatus {
  kOk,           // 2xx: body is the answer
  kUnreachable,  // no answer: out of range, connection refused, timeout
  kRejected,     // 4xx: the server refused the request (body has its error); retrying won't help
  kServerError,  // 5xx (draining, queue full, a fault), 408 or 429: worth retrying later
};

const char* to_string(LinkStatus status);

struct LinkReply {
  LinkStatus status = LinkStatus::kUnreachable;
  int http_status = 0;  // 0 when there was no answer
  nlohmann::json body;  // the answer's JSON (null when none)
  std::string error;    // for logs: what went wrong
};

class ShoreLink {
 public:
  virtual ~ShoreLink() = default;

  // The vehicle's position (local metres about home), every tick: a range model uses it.
  virtual void set_position(const Eigen::Vector2d& position_m) { (void)position_m; }

  // Starts fetching this vehicle's current plan; the reply comes through poll_plan().
  virtual void start_plan_fetch() = 0;
  virtual std::optional<LinkReply> poll_plan() = 0;

  // Starts one replan attempt with this request; a retry sends the same request (same
  // request_id, so the server answers a retry of a request it did carry out with the same plan).
  // At most one attempt is in flight. The reply comes through poll_replan(), once.
  virtual void start_replan(const nlohmann::json& request) = 0;
  virtual std::optional<LinkReply> poll_replan() = 0;

  // Queues a sample. The link delivers queued samples in order, in batches, and keeps each until
  // the shore has acknowledged it: nothing is lost while out of range or while the server is down.
  virtual void queue_telemetry(nlohmann::json sample) = 0;
  virtual std::size_t telemetry_backlog() const = 0;  // queued, not yet acknowledged

  // Operator commands received since the last call, oldest first, each once.
  virtual std::vector<nlohmann::json> take_commands() = 0;

  // Waits (wall clock) until every queued sample is acknowledged, or the timeout; true when
  // nothing is left. For the end of a mission.
  virtual bool flush(double timeout_s) = 0;
};

}  // namespace waverley::agent
