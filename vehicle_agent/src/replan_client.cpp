#include "waverley/agent/replan_client.hpp"

#include <algorithm>
#include <iomanip>
#include <random>
#include <sstream>
#include <utility>

namespace waverley::agent {

std::string random_request_prefix() {
  std::random_device device;
  std::ostringstream out;
  out << std::hex << std::setw(8) << std::setfill('0') << device() << std::setw(8) << device();
  return out.str();
}

ReplanClient::ReplanClient(ShoreLink& link, ReplanClientOptions options, std::string prefix)
    : link_(link), options_(options), prefix_(std::move(prefix)) {}

void ReplanClient::request(const std::string& vehicle, protocol::ReplanRequest request,
                           double t_s) {
  ++count_;
  request.request_id = vehicle + "-" + prefix_ + "-" + std::to_string(count_);
  request_ = protocol::to_json(request);
  asked_s_ = t_s;
  backoff_s_ = options_.backoff_initial_s;
  link_.start_replan(request_);
  in_flight_ = true;
}

ReplanPoll ReplanClient::fail(nlohmann::json fields, std::string home_reason) {
  ReplanPoll p;
  p.kind = ReplanPoll::Kind::kFailed;
  p.fields = std::move(fields);
  p.home_reason = std::move(home_reason);
  return p;
}

ReplanPoll ReplanClient::poll(double t_s) {
  ReplanPoll p;
  if (!in_flight_) {
    if (t_s - asked_s_ > options_.timeout_s) {
      return fail({{"reason", "no answer within the timeout"}}, "shore unreachable");
    }
    if (t_s >= next_try_s_) {
      p.kind = ReplanPoll::Kind::kRetry;
      p.fields = {{"request_id", request_["request_id"]}};
      link_.start_replan(request_);
      in_flight_ = true;
    }
    return p;
  }
  std::optional<LinkReply> reply = link_.poll_replan();
  if (!reply) return p;
  in_flight_ = false;
  if (reply->status == LinkStatus::kOk) {
    p.kind = ReplanPoll::Kind::kPlan;
    p.plan = std::move(reply->body);
    return p;
  }
  if (reply->status == LinkStatus::kRejected) {
    return fail({{"reason", "refused by the shore"},
                 {"http_status", reply->http_status},
                 {"error", reply->error}},
                "replan refused");
  }
  // Unreachable or a server error: try again after the back-off, until the timeout.
  next_try_s_ = t_s + backoff_s_;
  backoff_s_ = std::min(2.0 * backoff_s_, options_.backoff_max_s);
  p.kind = ReplanPoll::Kind::kUnanswered;
  p.fields = {{"status", to_string(reply->status)},
              {"error", reply->error},
              {"retry_in_s", next_try_s_ - t_s}};
  return p;
}

}  // namespace waverley::agent
