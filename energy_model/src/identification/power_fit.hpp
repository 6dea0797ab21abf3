// The power model's log factors: measured P = hotel e^theta_h + e^theta_s sum_i P_i(f_i), with
// P_i the prior's curves at the thrust the duties delivered when the sample was taken. Private
// to the identification target.
#pragma once

#include "factor_solve.hpp"
#include "log_forces.hpp"
#include "waverley/energy_model/vehicle_log.hpp"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace waverley::energy::identification {

// [power_scale, hotel_w], in protocol::identifiable_parameters() order.
inline constexpr int kPowerFactors = 2;

class PowerFit {
 public:
  PowerFit(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
           double prior_hotel_w, double max_factor);

  std::size_t samples() const { return measured_.size(); }
  SolveReport solve(const std::array<bool, kPowerFactors>& free, int max_iterations);
  double rms() const;  // W, now
  double autocorrelation() const;
  Eigen::MatrixXd information() const;  // of the factors, residuals weighted by 1 / rms
  bool covariance(const std::array<bool, kPowerFactors>& free, Eigen::MatrixXd* out) const;
  const std::array<double, kPowerFactors>& theta() const { return theta_; }
  bool at_bound(int factor) const;
  // Sum of |thrust power| over the samples: 0 when the logs never thrust.
  double propulsion_energy() const;

 private:
  std::vector<double> residuals() const;  // measured - model, W

  std::vector<double> measured_, propulsion_;
  std::vector<bool> follows_previous_;  // the sample before it is its neighbour in time
  double hotel_w_;
  double log_bound_;
  std::array<double, kPowerFactors> theta_{};
};

}  // namespace waverley::energy::identification
