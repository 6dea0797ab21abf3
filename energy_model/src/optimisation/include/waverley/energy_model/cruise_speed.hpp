// Energy-optimal cruise speed: the speed U that minimises the energy per metre of a straight
// cruise in calm water, (P_propulsion(U) + P_hotel) / U, over the vessel's allowed speed range.
// Slow cruising wastes hotel energy, fast cruising propulsion energy; the optimum balances them.
#pragma once

#include "waverley/protocol/vessel.hpp"

#include <string>

namespace waverley::energy {

struct CruiseSpeedOptions {
  double min_speed_mps = 0.0;  // 0: the vessel's control.min_speed_mps (or 0.05 m/s)
  double max_speed_mps = 0.0;  // 0: the vessel's control.max_speed_mps
  double tolerance_mps = 1e-4;
  bool IsValid(std::string* error) const;
};

struct CruiseSpeed {
  double speed_mps = 0.0;
  double energy_per_m_j = 0.0;  // J/m at the optimum
  double propulsion_w = 0.0;    // at the optimum
  double hotel_w = 0.0;
  bool at_bound = false;  // the optimum lies on the allowed range's edge
  int evaluations = 0;
};

// Energy per metre at speed U of the nominal vessel (calm water, no current).
double cruise_energy_per_m(const protocol::Vessel& vessel, double speed_mps);

CruiseSpeed optimal_cruise_speed(const protocol::Vessel& vessel,
                                 const CruiseSpeedOptions& options = {});

}  // namespace waverley::energy
