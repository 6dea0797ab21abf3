// Electrical energy of following a reference trajectory with one sampled vessel: inverse dynamics
// for the body force, wind load averaged over gusts, constrained thrust allocation in the state's
// configuration (autopilot or DP), thrust -> power curves, plus the hotel load, integrated over
// the trajectory's durations.
#pragma once

#include "waverley/energy_model/environment.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/energy_model/trajectory.hpp"
#include "waverley/protocol/vessel.hpp"

namespace waverley::energy {

struct PowerBreakdown {
  double propulsion_w = 0.0;
  double hotel_w = 0.0;
  double total_w() const { return propulsion_w + hotel_w; }
};

class LegEnergyModel {
 public:
  explicit LegEnergyModel(const protocol::Vessel& vessel);

  // Mean electrical power while holding `state` (gust-averaged).
  PowerBreakdown power(const SampleModel& sample, const ReferenceState& state) const;
  double energy_j(const SampleModel& sample, const Trajectory& trajectory) const;

  const protocol::Vessel& vessel() const { return vessel_; }
  const ThrusterSet& thrusters(AllocationMode mode) const {
    return mode == AllocationMode::kAutopilot ? autopilot_ : dp_;
  }

 private:
  protocol::Vessel vessel_;
  ThrusterSet autopilot_;
  ThrusterSet dp_;
};

}  // namespace waverley::energy
