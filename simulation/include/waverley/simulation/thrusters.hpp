// The thrusters as the plant sees them: the ESC duty each one is sent is turned back into a
// thrust by inverting the vessel's command map (protocol::CommandMap, the map the allocator used
// to produce the duty), saturated to the thruster's limits, and followed with a first-order lag.
// The azimuths are those of the commanded allocation mode (ThrusterSet's configuration matrix
// T(alpha)); a mode change turns the thrusters instantly (the trial ASV's servos take well under
// a second, short against a leg).
#pragma once

#include "waverley/energy_model/box_qp.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <span>
#include <vector>

namespace waverley::simulation {

// The thrust an ESC duty produces: energy::thrust_from_duty (thruster_set.hpp, beside the
// duty_cycle it inverts; identification from logs uses it too).
using energy::thrust_from_duty;

class ThrusterBank {
 public:
  // `step_s`: the plant's fixed internal step (the lag is discretised exactly for it).
  ThrusterBank(const protocol::Vessel& vessel, double step_s);

  // A new command, held until the next one. `duty` is per thruster (empty = all 0); throws
  // std::invalid_argument on a size mismatch or a non-finite duty. Ignored after power_off().
  void command(energy::AllocationMode mode, std::span<const double> duty);
  void command(energy::AllocationMode mode, const std::vector<double>& duty) {
    command(mode, std::span<const double>(duty));
  }
  // All thrust 0 for good (the supervisor's emergency power save, or a browned-out battery).
  void power_off();

  // Advances the lag over one step. The mean thrust over the step (exact for the first-order
  // lag under a constant command) is what body_force() and electrical_power_w() use.
  void step();

  // Scales this step's delivered thrust (its mean, and the lag state at its end: the current
  // limit holds the propellers back, the lag then starts from there) down by one factor, the
  // least it takes for the electrical power to fit in `max_w` (the ESCs' current limit).
  // Returns the factor (1: no change).
  double limit_power(double max_w, double power_scale);

  int size() const { return static_cast<int>(thrusters_.size()); }
  bool powered_off() const { return off_; }
  energy::AllocationMode mode() const { return mode_; }
  const energy::QpVector& commanded_n() const { return commanded_; }  // saturated
  const energy::QpVector& thrust_n() const { return thrust_; }        // at the end of the step
  const energy::QpVector& mean_thrust_n() const { return mean_; }     // over the last step
  // tau = T(alpha_mode) f, f the mean thrust over the last step: [X (N), Y (N), N (N m)].
  Eigen::Vector3d body_force() const;
  // Sum of the thrusters' power curves at the mean thrust, times `power_scale` (W).
  double electrical_power_w(double power_scale) const;

 private:
  double curve_power(const energy::QpVector& thrust) const;
  std::vector<protocol::Thruster> thrusters_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> t_autopilot_, t_dp_;
  energy::AllocationMode mode_ = energy::AllocationMode::kAutopilot;
  bool off_ = false;
  energy::QpVector decay_;      // e^(-h/tau) per thruster (0 when tau = 0)
  energy::QpVector mean_gain_;  // (tau/h)(1 - e^(-h/tau)): weight of (f0 - fc) in the mean
  energy::QpVector commanded_, thrust_, mean_;
  double curve_power_w_ = 0.0;  // the power curves at mean_, summed (before the power scale)
};

}  // namespace waverley::simulation
