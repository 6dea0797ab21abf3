#include "waverley/agent/range_limited_link.hpp"

#include <utility>

namespace waverley::agent {

RangeLimitedLink::RangeLimitedLink(ShoreLink& inner, const Eigen::Vector2d& station_m,
                                   double range_m)
    : inner_(inner), station_m_(station_m), range_m_(range_m) {}

LinkReply RangeLimitedLink::out_of_range() {
  LinkReply reply;
  reply.status = LinkStatus::kUnreachable;
  reply.error = "out of range";
  return reply;
}

void RangeLimitedLink::set_position(const Eigen::Vector2d& position_m) {
  inner_.set_position(position_m);
  std::lock_guard lock(mutex_);
  in_range_ = range_m_ <= 0.0 || (position_m - station_m_).norm() <= range_m_;
  if (!in_range_) return;
  // Back in range: what waited here goes first, in order, so the shore sees the samples in the
  // order they were taken.
  while (!held_.empty()) {
    inner_.queue_telemetry(std::move(held_.front()));
    held_.pop_front();
  }
}

bool RangeLimitedLink::in_range() const {
  std::lock_guard lock(mutex_);
  return in_range_;
}

void RangeLimitedLink::start(std::optional<LinkReply>& local, const std::function<void()>& inner) {
  std::lock_guard lock(mutex_);
  if (in_range_) {
    local.reset();
    inner();
  } else {
    local = out_of_range();
  }
}

std::optional<LinkReply> RangeLimitedLink::take(std::optional<LinkReply>& local,
                                                std::optional<LinkReply> (ShoreLink::*poll)()) {
  std::lock_guard lock(mutex_);
  if (local) return std::exchange(local, std::nullopt);
  return (inner_.*poll)();
}

void RangeLimitedLink::start_plan_fetch() {
  start(plan_reply_, [this] { inner_.start_plan_fetch(); });
}

std::optional<LinkReply> RangeLimitedLink::poll_plan() {
  return take(plan_reply_, &ShoreLink::poll_plan);
}

void RangeLimitedLink::start_replan(const nlohmann::json& request) {
  start(replan_reply_, [this, &request] { inner_.start_replan(request); });
}

std::optional<LinkReply> RangeLimitedLink::poll_replan() {
  return take(replan_reply_, &ShoreLink::poll_replan);
}

void RangeLimitedLink::queue_telemetry(nlohmann::json sample) {
  std::lock_guard lock(mutex_);
  if (in_range_ && held_.empty()) {
    inner_.queue_telemetry(std::move(sample));
  } else {
    held_.push_back(std::move(sample));
  }
}

std::size_t RangeLimitedLink::telemetry_backlog() const {
  std::lock_guard lock(mutex_);
  return held_.size() + inner_.telemetry_backlog();
}

std::vector<nlohmann::json> RangeLimitedLink::take_commands() {
  std::lock_guard lock(mutex_);
  if (!in_range_) return {};  // the inner link keeps them until the vehicle is back in range
  return inner_.take_commands();
}

bool RangeLimitedLink::flush(double timeout_s) {
  // Not under the lock: the inner flush may wait for seconds.
  const bool inner_done = inner_.flush(timeout_s);
  std::lock_guard lock(mutex_);
  return inner_done && held_.empty();
}

}  // namespace waverley::agent
