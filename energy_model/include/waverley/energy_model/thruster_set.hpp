// A vessel's thrusters in one fixed-azimuth configuration, and Fossen's constrained allocation
// (Handbook of Marine Craft Hydrodynamics and Motion Control, ch. 12):
//   minimise f'Wf + s'Qs  subject to  T f = tau + s,  f_min <= f <= f_max
// T's column i is [cos a_i, sin a_i, l_x,i sin a_i - l_y,i cos a_i]. Substituting s = T f - tau
// leaves a box-constrained QP in f, solved exactly by solve_box_qp.
//
// The energy model and the simulator need the force the vessel really gets. With a finite slack
// weight the QP under-delivers every demand by s = O(W/Q) (about 5e-3 N of a 20 N surge demand
// for the trial ASV); on the vessel the PID integrators remove that steady error by raising the
// demand. allocate() therefore returns the Q -> infinity limit of the QP: when tau is attainable
// within the thrust limits, T f = tau exactly (minimum f'Wf among the exact solutions; only the
// part of tau in the range of T when T is rank deficient, e.g. sway for two fixed propellers);
// when it is not, the finite-Q QP decides how the shortfall is shared. The unsaturated exact
// solution is a fixed linear map of tau, precomputed, so the common case costs one 3x3 product.
// qp_thrust() is the plain finite-Q QP (what the onboard allocator computes in one tick).
#pragma once

#include "waverley/energy_model/box_qp.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <vector>

namespace waverley::energy {

enum class AllocationMode { kAutopilot, kDynamicPositioning };

struct AllocationResult {
  QpVector thrust_n;             // per thruster
  Eigen::Vector3d tau_achieved;  // T f: [X (N), Y (N), N (N·m)]
  QpVector duty;                 // ESC duty per thruster, [-1, 1] (or [0, 1])
  bool saturated = false;        // some thruster at a limit
  int iterations = 0;
};

// The thrust an ESC duty produces (N), the inverse of ThrusterSet::duty_cycle (what the
// simulated thrusters deliver, and what identification reads back from a log's duties):
//   command c = |duty| full_scale; c < dead_band -> 0;
//   linear:      |f| = (c - k0) / k1   (0 when c <= k0)
//   square_root: |f| = k c^2 with k = k1 (duty > 0) or k1_reverse (duty < 0)
// with the duty's sign, then saturated to [f_min, f_max]. |duty| is clamped to 1 first.
double thrust_from_duty(const protocol::Thruster& thruster, double duty);
// The thrusters' electrical power by their curves at ESC duties (one per thruster; missing
// duties read as 0), W: what the planner's model says a command draws.
double curve_power_at_duties(const std::vector<protocol::Thruster>& thrusters,
                             const Eigen::Ref<const Eigen::VectorXd>& duty);

class ThrusterSet {
 public:
  ThrusterSet(const protocol::Vessel& vessel, AllocationMode mode);

  AllocationResult allocate(const Eigen::Vector3d& tau) const;
  // Thrusts only (the Monte Carlo hot path): skips duty cycles.
  QpVector allocate_thrust(const Eigen::Vector3d& tau) const;
  // The finite-slack-weight QP exactly as stated above, without the exact-tracking limit.
  QpVector qp_thrust(const Eigen::Vector3d& tau, int* iterations = nullptr) const;

  // Electrical power of a thrust vector (sum over thrusters), scaled by `power_scale`.
  double electrical_power_w(const QpVector& thrust_n, double power_scale = 1.0) const;
  double duty_cycle(int thruster, double thrust_n) const;

  int size() const { return static_cast<int>(thrusters_.size()); }
  AllocationMode mode() const { return mode_; }
  const Eigen::Matrix<double, 3, Eigen::Dynamic>& configuration() const { return T_; }
  const std::vector<protocol::Thruster>& thrusters() const { return thrusters_; }

 private:
  // Fixed-max-size (stack) types so that the per-call products never touch the heap.
  using GainMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, 0, kMaxBoxQpSize, 3>;

  // The allocated thrusts; `iterations` is 0 on the unconstrained fast path.
  QpVector solve(const Eigen::Vector3d& tau, int* iterations) const;

  std::vector<protocol::Thruster> thrusters_;
  AllocationMode mode_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> T_;
  Eigen::Matrix3d Q_;
  QpMatrix H_;          // 2 (W + T'QT)
  GainMatrix K_;        // unconstrained finite-Q optimum f = K tau = (W + T'QT)^-1 T'Q tau
  GainMatrix K_exact_;  // its Q -> infinity limit: W^-1/2 (Q^1/2 T W^-1/2)^+ Q^1/2
  int rank_ = 0;        // rank of T
  GainMatrix G_;        // QP linear term g = G tau = -2 T'Q tau
  QpVector lo_, hi_;
};

}  // namespace waverley::energy
