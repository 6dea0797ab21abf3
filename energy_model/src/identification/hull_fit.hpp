// The hull's log factors by output error over windows with an AR(1) model of the logged
// velocity's error (see hull_fit.cpp for why).
// Private to the identification target.
#pragma once

#include "factor_solve.hpp"
#include "log_forces.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/vehicle_log.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace waverley::energy::identification {

// The hull factors, in protocol::identifiable_parameters() order.
inline constexpr int kHullFactors = 11;
extern const std::array<const char*, kHullFactors> kHullFactorNames;

struct HullWindow {
  std::vector<double> tau;  // 3 (L - 1): the force over each step
  std::vector<double> dt;   // L - 1
  std::vector<double> nu;   // 3 L: the logged u, v, r
  int length() const { return static_cast<int>(dt.size()) + 1; }
};

class HullFit {
 public:
  HullFit(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
          const HullModel& prior, double window_s, double max_factor);

  std::size_t windows() const { return windows_.size(); }
  std::size_t samples() const;

  // Fits the factors marked free (the others stay where they are) and every window's initial
  // velocity. `free` all false: the initial velocities only.
  SolveReport solve(const std::array<bool, kHullFactors>& free, int max_iterations, int threads);
  // The noise model from the residuals now: each channel's AR(1) coefficient (the lag-1
  // autocorrelation of simulated - logged) and weight (1 / RMS of the whitened residual).
  void reweight();
  // RMS of simulated - logged per channel (u, v, r) now.
  Eigen::Vector3d rms() const;
  // Lag-1 autocorrelation of the whitened residuals within windows, pooled over channels: what
  // the AR(1) model leaves.
  double autocorrelation() const;
  const std::array<double, 3>& noise_ar() const { return phi_; }
  // Fisher information of the factors (weighted residuals), the initial velocities eliminated.
  Eigen::MatrixXd information() const;
  // ceres::Covariance of the free factors (others 0), with the initial velocities as nuisance.
  // False when Ceres cannot compute it (rank deficient).
  bool covariance(const std::array<bool, kHullFactors>& free, Eigen::MatrixXd* out) const;

  const std::array<double, kHullFactors>& theta() const { return theta_; }
  void reset_theta() { theta_.fill(0.0); }
  HullModel model() const;  // the prior scaled by exp(theta)
  bool at_bound(int factor) const;

 private:
  struct Problem;
  void build(Problem& p, const std::array<bool, kHullFactors>* free) const;
  // Simulated - logged, per window (3 L each: u, v, r per row).
  std::vector<std::vector<double>> raw_residuals() const;

  HullModel prior_;
  double log_bound_;
  std::vector<HullWindow> windows_;
  std::array<double, kHullFactors> theta_{};
  std::vector<std::array<double, 3>> initial_;  // per window
  std::array<double, 3> weight_{1.0 / 0.05, 1.0 / 0.05, 1.0 / 0.01};
  std::array<double, 3> phi_{};  // AR(1) coefficient of the logged velocity's error
};

}  // namespace waverley::energy::identification
