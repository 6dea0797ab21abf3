#include "power_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

namespace waverley::energy::identification {
namespace {

struct PowerResidual {
  double measured, propulsion, hotel, weight;

  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    using std::exp;
    residual[0] =
        T(weight) * (T(measured) - T(hotel) * exp(theta[1]) - exp(theta[0]) * T(propulsion));
    return true;
  }
};

struct Built {
  ceres::Problem problem;
  std::array<double, kPowerFactors> theta{};
};

void build(Built& b, const std::vector<double>& measured, const std::vector<double>& propulsion,
           double hotel, double weight, double log_bound,
           const std::array<bool, kPowerFactors>* free) {
  for (std::size_t i = 0; i < measured.size(); ++i) {
    b.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PowerResidual, 1, kPowerFactors>(
                                   new PowerResidual{measured[i], propulsion[i], hotel, weight}),
                               nullptr, b.theta.data());
  }
  if (measured.empty()) return;
  for (int i = 0; i < kPowerFactors; ++i) {
    b.problem.SetParameterLowerBound(b.theta.data(), i, -log_bound);
    b.problem.SetParameterUpperBound(b.theta.data(), i, log_bound);
  }
  if (free != nullptr) hold_fixed_factors(b.problem, b.theta.data(), *free);
}

}  // namespace

PowerFit::PowerFit(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
                   double prior_hotel_w, double max_factor)
    : hotel_w_(prior_hotel_w), log_bound_(std::log(max_factor)) {
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const VehicleLog& log = logs[l];
    bool previous_kept = false;
    for (std::size_t k = 0; k < log.rows(); ++k) {
      const double p = log.power_w[k];
      // The power sensor is slower than the log: a row repeating the previous row's value holds
      // the same sample, which was taken at the first of those rows.
      const bool repeated = k > 0 && log.power_w[k - 1] == p;
      // No sample yet reads 0 (the monitor's start); a vessel with power has a hotel load.
      if (!(std::isfinite(p) && p > 0.0) || repeated || !forces[l].usable[k]) {
        if (!repeated) previous_kept = false;
        continue;
      }
      measured_.push_back(p);
      propulsion_.push_back(forces[l].propulsion_w[k]);
      follows_previous_.push_back(previous_kept && !forces[l].segment_start[k]);
      previous_kept = true;
    }
  }
}

SolveReport PowerFit::solve(const std::array<bool, kPowerFactors>& free, int max_iterations) {
  if (measured_.empty()) return {};
  Built b;
  b.theta = theta_;
  build(b, measured_, propulsion_, hotel_w_, 1.0, log_bound_, &free);
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.parameter_tolerance = 1e-12;
  const SolveReport report = solve_problem(options, b.problem);
  theta_ = b.theta;
  return report;
}

std::vector<double> PowerFit::residuals() const {
  std::vector<double> out(measured_.size());
  for (std::size_t i = 0; i < measured_.size(); ++i) {
    out[i] = measured_[i] - hotel_w_ * std::exp(theta_[1]) - std::exp(theta_[0]) * propulsion_[i];
  }
  return out;
}

double PowerFit::rms() const {
  const std::vector<double> e = residuals();
  double sum = 0.0;
  for (double x : e) sum += x * x;
  return e.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(e.size()));
}

double PowerFit::autocorrelation() const {
  const std::vector<double> e = residuals();
  double lagged = 0.0, square = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    square += e[i] * e[i];
    if (i > 0 && follows_previous_[i]) lagged += e[i] * e[i - 1];
  }
  return square > 0.0 ? lagged / square : 0.0;
}

Eigen::MatrixXd PowerFit::information() const {
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(kPowerFactors, kPowerFactors);
  const double sigma = rms();
  if (measured_.empty() || !(sigma > 0.0)) return info;
  for (std::size_t i = 0; i < measured_.size(); ++i) {
    // d(model)/d(theta): the residual's Jacobian up to its sign.
    const Eigen::Vector2d a(std::exp(theta_[0]) * propulsion_[i], hotel_w_ * std::exp(theta_[1]));
    info += a * a.transpose();
  }
  return info / (sigma * sigma);
}

bool PowerFit::covariance(const std::array<bool, kPowerFactors>& free, Eigen::MatrixXd* out) const {
  *out = Eigen::MatrixXd::Zero(kPowerFactors, kPowerFactors);
  const double sigma = rms();
  if (measured_.empty() || std::none_of(free.begin(), free.end(), [](bool f) { return f; })) {
    return true;
  }
  if (!(sigma > 0.0)) return false;
  Built b;
  b.theta = theta_;
  build(b, measured_, propulsion_, hotel_w_, 1.0 / sigma, log_bound_, &free);
  return factor_covariance<kPowerFactors>(b.problem, b.theta.data(), out);
}

bool PowerFit::at_bound(int factor) const {
  return std::abs(theta_[static_cast<std::size_t>(factor)]) > log_bound_ * (1.0 - 1e-6);
}

double PowerFit::propulsion_energy() const {
  double sum = 0.0;
  for (double p : propulsion_) sum += std::abs(p);
  return sum;
}

}  // namespace waverley::energy::identification
