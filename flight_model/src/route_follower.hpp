// The agent's way of following a plan's stops (Agent::control and Agent::arrived), as a state
// machine over a pilot: transit to each stop; on arrival a hold stop keeps station at the stop
// (DP, at the heading of arrival) until its hold time is over, and the next leg starts from where
// the vehicle is. A hold starts on the arrival tick, a next leg on the tick after. Private to
// flight_model/src: the flight model and the navigation-error calibration fly routes with it.
#pragma once

#include "waverley/agent/pilot.hpp"
#include "waverley/flight_model/route_flight.hpp"

#include <Eigen/Core>

#include <span>

namespace waverley::flight::detail {

class RouteFollower {
 public:
  RouteFollower(agent::Pilot& pilot, std::span<const RouteStop> stops, const Eigen::Vector2d& from)
      : pilot_(pilot), stops_(stops) {
    if (!stops_.empty()) pilot_.transit(from, stops_[0].position_m);
  }

  struct Tick {
    agent::ThrustCommand command;
    bool leg_done = false;  // the current stop was reached (and held): a new leg starts now
  };

  // One control tick at time t from the estimate (eta, nu).
  Tick tick(double t, const Eigen::Vector3d& eta, const Eigen::Vector3d& nu, double dt) {
    Tick out;
    if (holding_) {
      out.leg_done = t >= hold_until_s_;
      out.command = out.leg_done ? pilot_.idle() : pilot_.step(eta, nu, dt).command;
    } else {
      const agent::PilotStep s = pilot_.step(eta, nu, dt);
      out.command = s.command;
      const RouteStop& stop = stops_[current_];
      if (s.arrived && stop.hold_s > 0.0) {
        holding_ = true;
        hold_until_s_ = t + stop.hold_s;
        pilot_.hold({stop.position_m.x(), stop.position_m.y(), eta.z()});
        out.command = pilot_.step(eta, nu, dt).command;
      } else if (s.arrived) {
        out.leg_done = true;
      }
    }
    if (out.leg_done) {
      holding_ = false;
      if (++current_ < stops_.size()) pilot_.transit(eta.head<2>(), stops_[current_].position_m);
    }
    return out;
  }

  bool finished() const { return current_ >= stops_.size(); }
  std::size_t current() const { return current_; }

 private:
  agent::Pilot& pilot_;
  std::span<const RouteStop> stops_;
  std::size_t current_ = 0;
  bool holding_ = false;
  double hold_until_s_ = 0.0;
};

}  // namespace waverley::flight::detail
