// A vessel's thrusters in one fixed-azimuth configuration, and Fossen's constrained allocation
// (Handbook of Marine Craft Hydrodynamics and Motion Control, ch. 12):
//   minimise f'Wf + s'Qs  subject to  T f = tau + s,  f_min <= f <= f_max
// T's column i is [cos a_i, sin a_i, l_x,i sin a_i - l_y,i cos a_i]. Substituting s = T f - tau
// leaves a box-constrained QP in f, solved exactly by solve_box_qp. The unconstrained solution is a
// fixed linear map of tau, precomputed, so the common unsaturated case costs one 3x3 product.
#pragma once

#include "waverley/energy_model/box_qp.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <vector>

namespace waverley::energy {

enum class AllocationMode { kAutopilot, kDynamicPositioning };

struct AllocationResult {
  QpVector thrust_n;            // per thruster
  Eigen::Vector3d tau_achieved;  // T f: [X (N), Y (N), N (N·m)]
  QpVector duty;                // ESC duty per thruster, [-1, 1] (or [0, 1])
  bool saturated = false;       // some thruster at a limit
  int iterations = 0;
};

class ThrusterSet {
 public:
  ThrusterSet(const protocol::Vessel& vessel, AllocationMode mode);

  AllocationResult allocate(const Eigen::Vector3d& tau) const;
  // Thrusts only (the Monte Carlo hot path): skips duty cycles.
  QpVector allocate_thrust(const Eigen::Vector3d& tau) const;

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

  // The optimal thrusts; `iterations` is 0 on the unconstrained fast path.
  QpVector solve(const Eigen::Vector3d& tau, int* iterations) const;

  std::vector<protocol::Thruster> thrusters_;
  AllocationMode mode_;
  Eigen::Matrix<double, 3, Eigen::Dynamic> T_;
  Eigen::Matrix3d Q_;
  QpMatrix H_;    // 2 (W + T'QT)
  GainMatrix K_;  // unconstrained f = K tau = (W + T'QT)^-1 T'Q tau
  GainMatrix G_;  // QP linear term g = G tau = -2 T'Q tau
  QpVector lo_, hi_;
};

}  // namespace waverley::energy
