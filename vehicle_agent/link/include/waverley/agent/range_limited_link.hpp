// A ShoreLink decorator that models the shore station's Wi-Fi range (the trials measured
// 50-60 m): beyond `range_m` of the station nothing reaches the shore. Used by the simulator and
// by tests; the real link sees the real radio.
//  - Out of range, start_plan_fetch/start_replan answer kUnreachable ("out of range") at once
//    without touching the inner link; telemetry waits in this decorator's own queue and is handed
//    to the inner link, in order, once back in range; commands the inner link has received are
//    held back until in range (the operator's radio could not have reached the vehicle).
//  - telemetry_backlog() counts both queues; flush() waits only on what is in range (the inner
//    link), and is true only when nothing is held here either.
// Starts in range (a vehicle starts at the shore) until the first set_position says otherwise.
#pragma once

#include "waverley/agent/shore_link.hpp"

#include <deque>
#include <functional>
#include <mutex>

namespace waverley::agent {

class RangeLimitedLink : public ShoreLink {
 public:
  // station_m: the shore antenna in local metres about home; range_m <= 0: unlimited.
  RangeLimitedLink(ShoreLink& inner, const Eigen::Vector2d& station_m, double range_m);

  // Also hands the held telemetry to the inner link when back in range.
  void set_position(const Eigen::Vector2d& position_m) override;
  bool in_range() const;

  // Out of range: answered kUnreachable ("out of range") at once, the inner link untouched.
  void start_plan_fetch() override;
  std::optional<LinkReply> poll_plan() override;
  void start_replan(const nlohmann::json& request) override;
  std::optional<LinkReply> poll_replan() override;
  // Out of range (or while older samples wait here): held here, in order.
  void queue_telemetry(nlohmann::json sample) override;
  std::size_t telemetry_backlog() const override;  // both queues
  // Out of range: none (the inner link keeps them).
  std::vector<nlohmann::json> take_commands() override;
  bool flush(double timeout_s) override;

 private:
  static LinkReply out_of_range();
  // A request in range goes to the inner link; out of range, `local` answers it.
  void start(std::optional<LinkReply>& local, const std::function<void()>& inner);
  // The local answer first, else the inner link's.
  std::optional<LinkReply> take(std::optional<LinkReply>& local,
                                std::optional<LinkReply> (ShoreLink::*poll)());

  ShoreLink& inner_;
  const Eigen::Vector2d station_m_;
  const double range_m_;

  mutable std::mutex mutex_;
  bool in_range_ = true;
  std::deque<nlohmann::json> held_;  // telemetry queued while out of range, oldest first
  std::optional<LinkReply> plan_reply_, replan_reply_;  // the local "out of range" answers
};

}  // namespace waverley::agent
