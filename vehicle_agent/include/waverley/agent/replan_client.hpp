// The vehicle's side of a replan (SPEC §3): one request at a time through the ShoreLink, retried
// with exponential back-off in agent time while the shore is unreachable or failing (5xx), given
// up past the timeout or on a refusal (4xx). The client decides nothing about the vehicle: each
// poll says what happened (a retry, an unanswered attempt, a plan, a failure with the reason to
// go home) and the agent acts on it and reports it, so the client has no clock and no events.
#pragma once

#include "waverley/agent/shore_link.hpp"
#include "waverley/protocol/replan.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace waverley::agent {

struct ReplanClientOptions {
  double timeout_s = 30.0;  // a replan with no answer this long after it was asked is given up
  double backoff_initial_s = 1.0;  // first retry delay; doubles up to the max
  double backoff_max_s = 8.0;
};

struct ReplanPoll {
  enum class Kind {
    kWaiting,     // an attempt is out, or the next one is not due yet
    kRetry,       // a new attempt of the same request was sent (fields: request_id)
    kUnanswered,  // an attempt failed, retried later (fields: status, error, retry_in_s)
    kPlan,        // the shore's answer (plan)
    kFailed,      // given up (fields: reason, ...): the vehicle should go home for home_reason
  };
  Kind kind = Kind::kWaiting;
  nlohmann::json fields = nlohmann::json::object();  // of the event that reports it
  nlohmann::json plan;                               // kPlan
  std::string home_reason;                           // kFailed
};

// Request ids must not repeat across runs of the agent for one vehicle (the server would answer a
// new request with an old run's stored plan): 16 random hex digits to put in them.
std::string random_request_prefix();

class ReplanClient {
 public:
  // Ids are "<vehicle>-<prefix>-<n>", n counting the requests from 1.
  ReplanClient(ShoreLink& link, ReplanClientOptions options, std::string prefix);

  // Sends a new request (a new request id; request.request_id is ignored) at agent time t_s.
  void request(const std::string& vehicle, protocol::ReplanRequest request, double t_s);
  // Once a tick while the vehicle waits for the answer.
  ReplanPoll poll(double t_s);
  // Stops waiting (the operator sent the vehicle home): an answer still coming is not awaited.
  void cancel() { in_flight_ = false; }

  double asked_s() const { return asked_s_; }
  const nlohmann::json& last_request() const { return request_; }
  double backoff_s() const { return backoff_s_; }  // the delay after the next failed attempt

 private:
  ReplanPoll fail(nlohmann::json fields, std::string home_reason);

  ShoreLink& link_;
  ReplanClientOptions options_;
  std::string prefix_;
  nlohmann::json request_;  // sent again as it is on a retry
  double asked_s_ = 0.0;
  double next_try_s_ = 0.0;
  double backoff_s_ = 0.0;
  bool in_flight_ = false;
  int count_ = 0;
};

}  // namespace waverley::agent
