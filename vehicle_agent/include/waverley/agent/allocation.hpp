// Thrust allocation with the mode switch (SPEC §5): the autopilot and DP azimuth configurations
// of energy_model's ThrusterSet, picked by the control mode, give per-thruster thrust, the body
// force actually achieved T f, ESC duty cycles (the vessel's command map) and the predicted
// electrical power (its thrust -> power curves).
#pragma once

#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <string>

namespace waverley::agent {

using energy::AllocationMode;

struct AllocatorOptions {
  // false (default): the finite-slack QP exactly as the vehicle computes it each tick
  // (ThrusterSet::qp_thrust; the PID integrators remove its O(W/Q) shortfall). true: the
  // exact-tracking limit the energy model uses (ThrusterSet::allocate), for the forecaster's copy.
  bool exact_tracking = false;
  bool IsValid(std::string* error) const;
};

struct ThrustCommand {
  AllocationMode mode = AllocationMode::kAutopilot;
  energy::QpVector thrust_n;  // per thruster (N)
  energy::QpVector duty;      // per thruster, [-1, 1]
  Eigen::Vector3d tau_demand = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_achieved = Eigen::Vector3d::Zero();  // T(alpha_mode) f
  double power_w = 0.0;    // predicted thruster power (curves), without hotel load
  bool saturated = false;  // some thruster at a limit
};

class ModeAllocator {
 public:
  // Throws waverley::Error when the vessel's configurations are invalid (ThrusterSet).
  explicit ModeAllocator(const protocol::Vessel& vessel, AllocatorOptions options = {});

  ThrustCommand allocate(AllocationMode mode, const Eigen::Vector3d& tau) const;
  const energy::ThrusterSet& set(AllocationMode mode) const;
  int thrusters() const { return autopilot_.size(); }

 private:
  AllocatorOptions options_;
  energy::ThrusterSet autopilot_;
  energy::ThrusterSet dp_;
};

}  // namespace waverley::agent
