#include "waverley/energy_model/power_curve_fit.hpp"

#include "waverley/energy_model/power_curve.hpp"
#include "waverley/protocol/error.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace waverley::energy {
namespace {

// Exponent search range: propeller theory gives 1.5; anything outside [0.5, 3] means the table is
// not a thruster bollard curve.
constexpr double kMinExponent = 0.5;
constexpr double kMaxExponent = 3.0;
// Ceres stops: tight, since a bollard table has a handful of rows and the fit costs milliseconds
// even so.
constexpr double kFunctionTolerance = 1e-12;
constexpr double kGradientTolerance = 1e-14;
constexpr double kParameterTolerance = 1e-12;

// Relative residual (k |T|^a - P) / P: every table row weighs alike whatever its power.
struct RelativeResidual {
  RelativeResidual(double thrust_magnitude, double power)
      : log_thrust(std::log(thrust_magnitude)), power_w(power) {}

  template <typename S>
  bool operator()(const S* const k, const S* const exponent, S* residual) const {
    using std::exp;
    residual[0] = (k[0] * exp(exponent[0] * log_thrust) - power_w) / power_w;
    return true;
  }

  double log_thrust;
  double power_w;
};

// Starting k for exponent a: the median of P / |T|^a over one direction, robust to one odd row.
double initial_k(const std::vector<PowerSample>& table, bool forward, double a) {
  std::vector<double> ratios;
  for (const PowerSample& s : table) {
    if ((s.thrust_n > 0.0) == forward)
      ratios.push_back(s.power_w / std::pow(std::abs(s.thrust_n), a));
  }
  std::nth_element(ratios.begin(), ratios.begin() + ratios.size() / 2, ratios.end());
  return ratios[ratios.size() / 2];
}

// Built by appending: GCC 12 flags `"/" + std::to_string(i)` with a false -Wrestrict.
std::string row_pointer(size_t i) {
  std::string pointer(1, '/');
  pointer += std::to_string(i);
  return pointer;
}

}  // namespace

bool PowerCurveFitOptions::IsValid(std::string* error) const {
  auto fail = [error](const char* message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(initial_exponent >= kMinExponent && initial_exponent <= kMaxExponent)) {
    return fail("initial_exponent: expected a number in [0.5, 3]");
  }
  if (!(dead_band_n >= 0.0 && std::isfinite(dead_band_n))) {
    return fail("dead_band_n: expected a finite number >= 0");
  }
  if (max_iterations < 1) return fail("max_iterations: expected an integer >= 1");
  return true;
}

namespace {

// Checks every row (fields are JSON pointers into the table as an array of {thrust_n, power_w}
// rows; "" is the whole table) and that the table determines the free parameters. Returns the
// number of reverse rows.
int check_table(const std::vector<PowerSample>& table, const PowerCurveFitOptions& options) {
  int forward = 0;
  int reverse = 0;
  for (size_t i = 0; i < table.size(); ++i) {
    const std::string row = row_pointer(i);
    const PowerSample& s = table[i];
    if (!std::isfinite(s.thrust_n) || s.thrust_n == 0.0) {
      throw Error(ErrorCode::kInvalidField, "expected a finite non-zero thrust", row + "/thrust_n");
    }
    if (!(s.power_w > 0.0 && std::isfinite(s.power_w))) {
      throw Error(ErrorCode::kInvalidField, "expected a finite positive power", row + "/power_w");
    }
    if (std::abs(s.thrust_n) <= options.dead_band_n) {
      throw Error(ErrorCode::kInvalidField, "thrust lies inside the dead band", row + "/thrust_n");
    }
    (s.thrust_n > 0.0 ? forward : reverse)++;
  }
  if (forward == 0) {
    throw Error(ErrorCode::kInvalidField, "the table needs at least one forward (positive) thrust",
                "");
  }
  const int free_parameters = 1 + (reverse > 0 ? 1 : 0) + (options.fit_exponent ? 1 : 0);
  if (static_cast<int>(table.size()) < free_parameters) {
    throw Error(
        ErrorCode::kInvalidField,
        "the table has fewer rows than free parameters (" + std::to_string(free_parameters) + ")",
        "");
  }
  return reverse;
}

// The least-squares fit of the relative power errors, from the start values in *curve (k_reverse
// is left alone without reverse rows).
ceres::Solver::Summary solve_curve(const std::vector<PowerSample>& table,
                                   const PowerCurveFitOptions& options, bool has_reverse,
                                   protocol::PowerCurve* curve) {
  ceres::Problem problem;
  for (const PowerSample& s : table) {
    auto* cost = new ceres::AutoDiffCostFunction<RelativeResidual, 1, 1, 1>(
        new RelativeResidual(std::abs(s.thrust_n), s.power_w));
    problem.AddResidualBlock(
        cost, nullptr, s.thrust_n > 0.0 ? &curve->k_forward : &curve->k_reverse, &curve->exponent);
  }
  problem.SetParameterLowerBound(&curve->k_forward, 0, 0.0);
  if (has_reverse) problem.SetParameterLowerBound(&curve->k_reverse, 0, 0.0);
  if (options.fit_exponent) {
    problem.SetParameterLowerBound(&curve->exponent, 0, kMinExponent);
    problem.SetParameterUpperBound(&curve->exponent, 0, kMaxExponent);
  } else {
    problem.SetParameterBlockConstant(&curve->exponent);
  }
  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_QR;
  solver_options.max_num_iterations = options.max_iterations;
  solver_options.function_tolerance = kFunctionTolerance;
  solver_options.gradient_tolerance = kGradientTolerance;
  solver_options.parameter_tolerance = kParameterTolerance;
  solver_options.logging_type = ceres::SILENT;
  solver_options.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  return summary;
}

// Largest and RMS relative error of the fitted curve over the table.
void measure_errors(const std::vector<PowerSample>& table, PowerCurveFit* fit) {
  double sum_sq = 0.0;
  for (const PowerSample& s : table) {
    const double e = std::abs(thruster_power_w(fit->curve, s.thrust_n) - s.power_w) / s.power_w;
    fit->max_relative_error = std::max(fit->max_relative_error, e);
    sum_sq += e * e;
  }
  fit->rms_relative_error = std::sqrt(sum_sq / static_cast<double>(table.size()));
}

}  // namespace

PowerCurveFit fit_power_curve(const std::vector<PowerSample>& table,
                              const PowerCurveFitOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) {
    const std::string field = why.substr(0, why.find(':'));
    throw Error(ErrorCode::kInvalidField, why.substr(why.find(':') + 2), "/options/" + field);
  }
  const int reverse = check_table(table, options);
  PowerCurveFit fit;
  fit.curve.exponent = options.initial_exponent;
  fit.curve.k_forward = initial_k(table, true, fit.curve.exponent);
  fit.curve.k_reverse =
      reverse > 0 ? initial_k(table, false, fit.curve.exponent) : fit.curve.k_forward;
  const ceres::Solver::Summary summary = solve_curve(table, options, reverse > 0, &fit.curve);
  // No reverse rows: assume a symmetric curve rather than invent a reverse penalty.
  if (reverse == 0) fit.curve.k_reverse = fit.curve.k_forward;
  fit.curve.dead_band_n = options.dead_band_n;
  fit.converged = summary.IsSolutionUsable() && summary.termination_type == ceres::CONVERGENCE;
  fit.report = summary.BriefReport();
  measure_errors(table, &fit);
  return fit;
}

// ../shared/VESSELS.md §3: Blue Robotics T200 bollard data, negative thrust = reverse.
std::vector<PowerSample> t200_12v_table() {
  return {{3.8, 6.0}, {12.6, 40.0}, {24.1, 107.0}, {36.4, 203.0}, {-10.0, 40.0}, {-28.4, 204.0}};
}

std::vector<PowerSample> t200_16v_table() {
  return {{5.9, 13.0}, {17.8, 74.0}, {33.5, 190.0}, {51.5, 381.0}, {-14.1, 70.0}, {-39.9, 389.0}};
}

}  // namespace waverley::energy
