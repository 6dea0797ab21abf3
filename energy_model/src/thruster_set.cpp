#include "waverley/energy_model/thruster_set.hpp"

#include "waverley/energy_model/power_curve.hpp"
#include "waverley/protocol/error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <string>

namespace waverley::energy {
namespace {

bool within_bounds(const QpVector& f, const QpVector& lo, const QpVector& hi) {
  for (int i = 0; i < f.size(); ++i) {
    if (!(f(i) >= lo(i) && f(i) <= hi(i))) return false;  // also rejects NaN
  }
  return true;
}

}  // namespace

ThrusterSet::ThrusterSet(const protocol::Vessel& vessel, AllocationMode mode)
    : thrusters_(vessel.thrusters), mode_(mode) {
  const bool ap = mode == AllocationMode::kAutopilot;
  const protocol::AllocationConfig& config = ap ? vessel.autopilot : vessel.dynamic_positioning;
  const std::string where = ap ? "/allocation/autopilot" : "/allocation/dynamic_positioning";
  const int n = static_cast<int>(thrusters_.size());
  if (n < 1 || n > kMaxBoxQpSize) {
    throw_invalid("/thrusters", "expected 1 to " + std::to_string(kMaxBoxQpSize) + " thrusters");
  }
  if (static_cast<int>(config.azimuth_rad.size()) != n) {
    throw_invalid(where + "/azimuth_rad", "expected one azimuth per thruster");
  }
  if (static_cast<int>(config.thrust_weight.size()) != n) {
    throw_invalid(where + "/thrust_weight", "expected one weight per thruster");
  }

  T_.resize(3, n);
  lo_.resize(n);
  hi_.resize(n);
  QpMatrix W = QpMatrix::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    const protocol::Thruster& t = thrusters_[i];
    const double a = config.azimuth_rad[i];
    const double w = config.thrust_weight[i];
    if (!std::isfinite(a)) throw_invalid(where + "/azimuth_rad/" + std::to_string(i), "not finite");
    if (!(w > 0.0 && std::isfinite(w))) {
      throw_invalid(where + "/thrust_weight/" + std::to_string(i), "expected a positive number");
    }
    if (!(t.f_min_n <= t.f_max_n)) {
      throw_invalid("/thrusters/" + std::to_string(i) + "/f_min_n", "expected f_min_n <= f_max_n");
    }
    T_(0, i) = std::cos(a);
    T_(1, i) = std::sin(a);
    T_(2, i) = t.x_m * std::sin(a) - t.y_m * std::cos(a);
    W(i, i) = w;
    lo_(i) = t.f_min_n;
    hi_(i) = t.f_max_n;
  }
  Q_.setZero();
  for (int k = 0; k < 3; ++k) {
    const double q = config.slack_weight[k];
    if (!(q > 0.0 && std::isfinite(q))) {
      throw_invalid(where + "/slack_weight/" + std::to_string(k), "expected a positive number");
    }
    Q_(k, k) = q;
  }

  // J(f) = f'Wf + (Tf - tau)'Q(Tf - tau) = 0.5 f'Hf + g'f + const with H = 2(W + T'QT) and
  // g = -2 T'Q tau; W > 0 makes H SPD whatever T is.
  const QpMatrix A = W + T_.transpose() * Q_ * T_;
  H_ = 2.0 * A;
  const GainMatrix TtQ = T_.transpose() * Q_;
  K_ = A.llt().solve(TtQ);
  G_ = -2.0 * TtQ;

  // Exact tracking: minimise f'Wf subject to T f = P tau (P the Q-orthogonal projection onto the
  // range of T). With S = W^-1/2 and R = Q^1/2: f = S (R T S)^+ R tau.
  QpVector s_diag(n);
  for (int i = 0; i < n; ++i) s_diag(i) = 1.0 / std::sqrt(W(i, i));
  const Eigen::Vector3d r_diag = Q_.diagonal().cwiseSqrt();
  const Eigen::MatrixXd scaled = r_diag.asDiagonal() * T_ * s_diag.asDiagonal();
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(scaled);
  rank_ = static_cast<int>(cod.rank());
  const Eigen::MatrixXd pinv = cod.pseudoInverse();
  K_exact_ = s_diag.asDiagonal() * pinv * r_diag.asDiagonal();
}

QpVector ThrusterSet::qp_thrust(const Eigen::Vector3d& tau, int* iterations) const {
  QpVector f;
  f.noalias() = K_ * tau;
  if (within_bounds(f, lo_, hi_)) {
    if (iterations != nullptr) *iterations = 0;
    return f;
  }
  QpVector g;
  g.noalias() = G_ * tau;
  // The clamped unconstrained solution is the natural start (and what solve_box_qp would compute
  // itself, at the cost of another factorisation).
  const QpVector x0 = f.cwiseMax(lo_).cwiseMin(hi_);
  BoxQpResult qp = solve_box_qp(H_, g, lo_, hi_, &x0);
  if (iterations != nullptr) *iterations = qp.iterations;
  return qp.x;
}

QpVector ThrusterSet::solve(const Eigen::Vector3d& tau, int* iterations) const {
  QpVector f;
  f.noalias() = K_exact_ * tau;
  if (within_bounds(f, lo_, hi_)) {
    *iterations = 0;
    return f;
  }
  // Some thruster would exceed its limit. With as many independent directions as thrusters the
  // exact solution is unique, so tau is unattainable and the finite-Q QP shares the shortfall.
  int qp_iterations = 0;
  const QpVector plain = qp_thrust(tau, &qp_iterations);
  *iterations = qp_iterations;
  if (rank_ >= size()) return plain;

  // Over-actuated: other thrusters may still make up for the saturated ones. Emulate the PID
  // integrator: raise the demand by the remaining error until the achieved force matches.
  // The attainable part of tau (its projection onto the range of T).
  const Eigen::Vector3d target = T_ * (K_exact_ * tau);
  const double tolerance = 1e-10 * (1.0 + target.norm());
  Eigen::Vector3d demand = tau;
  QpVector current = plain;
  double error = (target - T_ * current).norm();
  for (int k = 0; k < 20 && error > tolerance; ++k) {
    demand += target - T_ * current;
    int more = 0;
    const QpVector next = qp_thrust(demand, &more);
    *iterations += more;
    const double next_error = (target - T_ * next).norm();
    if (!(next_error < 0.5 * error)) break;  // not converging: tau is not attainable
    current = next;
    error = next_error;
  }
  return error <= tolerance ? current : plain;
}

QpVector ThrusterSet::allocate_thrust(const Eigen::Vector3d& tau) const {
  int iterations = 0;
  return solve(tau, &iterations);
}

AllocationResult ThrusterSet::allocate(const Eigen::Vector3d& tau) const {
  AllocationResult result;
  result.thrust_n = solve(tau, &result.iterations);
  result.tau_achieved = T_ * result.thrust_n;
  const int n = size();
  result.duty.resize(n);
  for (int i = 0; i < n; ++i) {
    const double f = result.thrust_n(i);
    result.duty(i) = duty_cycle(i, f);
    if (f <= lo_(i) || f >= hi_(i)) result.saturated = true;
  }
  return result;
}

double ThrusterSet::electrical_power_w(const QpVector& thrust_n, double power_scale) const {
  double sum = 0.0;
  const int n = std::min(size(), static_cast<int>(thrust_n.size()));
  for (int i = 0; i < n; ++i) sum += thruster_power_w(thrusters_[i].power, thrust_n(i));
  return sum * power_scale;
}

double ThrusterSet::duty_cycle(int thruster, double thrust_n) const {
  const protocol::CommandMap& map = thrusters_.at(thruster).command;
  if (thrust_n == 0.0) return 0.0;
  const double magnitude = std::abs(thrust_n);
  double command = 0.0;
  switch (map.law) {
    case protocol::CommandLaw::kLinear:
      command = map.k1 * magnitude + map.k0;
      break;
    case protocol::CommandLaw::kSquareRoot: {
      // Propeller T = k n|n|, so n = sqrt(|T| / k) with its own k for each direction.
      const double k = thrust_n > 0.0 ? map.k1 : map.k1_reverse;
      command = k > 0.0 ? std::sqrt(magnitude / k) : 0.0;
      break;
    }
  }
  if (command < map.dead_band || !(map.full_scale > 0.0)) return 0.0;
  const double duty = std::copysign(command / map.full_scale, thrust_n);
  return std::clamp(duty, -1.0, 1.0);
}

double curve_power_at_duties(const std::vector<protocol::Thruster>& thrusters,
                             const Eigen::Ref<const Eigen::VectorXd>& duty) {
  double power = 0.0;
  for (std::size_t i = 0; i < thrusters.size(); ++i) {
    const auto k = static_cast<Eigen::Index>(i);
    const double d = k < duty.size() ? duty(k) : 0.0;
    power += thruster_power_w(thrusters[i].power, thrust_from_duty(thrusters[i], d));
  }
  return power;
}

double thrust_from_duty(const protocol::Thruster& thruster, double duty) {
  const protocol::CommandMap& map = thruster.command;
  if (duty == 0.0 || !std::isfinite(duty)) return 0.0;
  const double command = std::min(std::abs(duty), 1.0) * map.full_scale;
  if (command < map.dead_band) return 0.0;
  double magnitude = 0.0;
  switch (map.law) {
    case protocol::CommandLaw::kLinear:
      magnitude = map.k1 > 0.0 ? std::max(0.0, (command - map.k0) / map.k1) : 0.0;
      break;
    case protocol::CommandLaw::kSquareRoot: {
      const double k = duty > 0.0 ? map.k1 : map.k1_reverse;
      magnitude = k > 0.0 ? k * command * command : 0.0;
      break;
    }
  }
  return std::clamp(std::copysign(magnitude, duty), thruster.f_min_n, thruster.f_max_n);
}

}  // namespace waverley::energy
