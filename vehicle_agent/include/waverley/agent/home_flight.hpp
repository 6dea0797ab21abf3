// The energy home as the vehicle's own physics puts it: a copy of its pilot flown from its state
// straight home over the vessel's nominal hull (energy_model's 3-DOF dynamics, RK4) in a given
// wind, the thrust's power from the vessel's curves plus the hotel load. The belief checks use
// it for the weather the plan's worlds did not hold: the ratio of the flight home in the wind the
// anemometer measured to the same flight in the worlds' mean wind scales the belief's energy
// home (its worlds flew the leg with navigation noise and the real turn; the ratio keeps that
// and adds the weather's effect on the way home, which a scale learned on other legs cannot).
#pragma once

#include "waverley/agent/pilot.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

namespace waverley::agent {

class HomeFlight {
 public:
  explicit HomeFlight(const protocol::Vessel& vessel);

  // The energy (J) of flying `pilot`'s copy from (eta, nu) to `home` in the wind `wind_to`
  // (east, north, where the air moves to; `gust_mps` its speed's spread, added in quadrature);
  // NaN when it has not arrived within max_s.
  double energy_j(Pilot pilot, const Eigen::Vector3d& eta, const Eigen::Vector3d& nu,
                  const Eigen::Vector2d& home, const Eigen::Vector2d& wind_to, double gust_mps,
                  double max_s = 1800.0) const;

 private:
  protocol::Hull geometry_;
  energy::HullModel hull_;
  Eigen::Matrix3d mass_inverse_;
  double hotel_w_;
  double dt_;
};

}  // namespace waverley::agent
