#include "battery_fit.hpp"

#include "factor_solve.hpp"
#include "waverley/energy_model/battery_model.hpp"
#include "waverley/protocol/error.hpp"

#include <ceres/ceres.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>

namespace waverley::energy::identification {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// A log's soc_0 may be fitted this far beyond [0, 1] on the extended curve; at that limit its
// voltage is not this battery's curve at all (another nominal voltage or chemistry).
constexpr double kSocMargin = 0.5;
constexpr std::size_t kStartSamples = 20;  // the first samples, whose median starts soc_0
constexpr std::size_t kMinSamples = 20;    // fewer voltage samples in all: nothing to fit
constexpr int kBatteryRounds = 3;          // two parameters: at most two drops, then a refit

std::string short_number(double x, int precision = 3) {
  std::ostringstream out;
  out.precision(precision);
  out << x;
  return out.str();
}

std::string millivolts(double v) { return short_number(1000.0 * v) + " mV"; }

// V_oc extended linearly beyond [0, 1] with the end segments' slopes, so that a start the
// clamped curve cannot reach (a surface charge above 12.8 V just after charging) still has a
// slope for the solver to follow, and the value and derivative agree everywhere.
double extended_ocv_v(const BatteryModel& m, double soc) {
  const double c = std::clamp(soc, 0.0, 1.0);
  return m.open_circuit_voltage_v(c) + m.slope_v(c) * (soc - c);
}

double extended_slope_v(const BatteryModel& m, double soc) {
  return m.slope_v(std::clamp(soc, 0.0, 1.0));
}

// The residuals of one log, V_oc(soc_0 - E / C) - I R - V (volts), over the parameter blocks
// soc_0, theta (C = prior x e^theta) and R. The curve is piecewise linear: the derivatives are
// its segment slopes, exact away from the knots.
class LogVoltageCost final : public ceres::CostFunction {
 public:
  LogVoltageCost(const BatterySamples& samples, const BatteryModel& model, double prior_capacity_j)
      : samples_(samples), model_(model), prior_capacity_j_(prior_capacity_j) {
    set_num_residuals(static_cast<int>(samples.size()));
    *mutable_parameter_block_sizes() = {1, 1, 1};
  }

  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const double soc0 = p[0][0], capacity = prior_capacity_j_ * std::exp(p[1][0]), r = p[2][0];
    for (std::size_t k = 0; k < samples_.size(); ++k) {
      const double depth = samples_.energy_j[k] / capacity;
      const double soc = soc0 - depth;
      residuals[k] =
          extended_ocv_v(model_, soc) - samples_.current_a[k] * r - samples_.voltage_v[k];
      if (jacobians == nullptr) continue;
      const double slope = extended_slope_v(model_, soc);
      if (jacobians[0] != nullptr) jacobians[0][k] = slope;
      if (jacobians[1] != nullptr) jacobians[1][k] = slope * depth;
      if (jacobians[2] != nullptr) jacobians[2][k] = -samples_.current_a[k];
    }
    return true;
  }

 private:
  const BatterySamples& samples_;
  const BatteryModel& model_;
  double prior_capacity_j_;
};

double percentile(std::vector<double> x, double q) {
  const auto k = static_cast<std::ptrdiff_t>(q * static_cast<double>(x.size() - 1));
  std::nth_element(x.begin(), x.begin() + k, x.end());
  return x[static_cast<std::size_t>(k)];
}

// The data's sigmas at a fit: log capacity, resistance (ohm) and each log's soc_0; infinite
// for the parameters held, NaN for logs without samples.
struct BatterySigmas {
  bool ok = false;  // false: Ceres found the Jacobian rank-deficient
  double log_capacity = kInf, resistance_ohm = kInf;
  std::vector<double> soc0;
};

class BatteryFit {
 public:
  BatteryFit(std::vector<BatterySamples> logs, const BatteryModel& prior, double max_factor)
      : logs_(std::move(logs)),
        model_(prior),
        log_bound_(std::log(max_factor)),
        // The vessel format bounds R to [0, 10] ohm.
        max_resistance_ohm_(
            std::min(10.0, max_factor * std::max(prior.internal_resistance_ohm, 0.01 * scale()))),
        resistance_ohm_(prior.internal_resistance_ohm),
        soc0_(logs_.size(), kNaN) {
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      const BatterySamples& s = logs_[i];
      if (!fitted(i)) continue;
      samples_ += s.size();
      // soc_0 starts at the curve's charge for the first samples' load-compensated voltage with
      // the prior's R: close enough that the solver starts on the right segment of the curve.
      std::vector<double> compensated;
      for (std::size_t k = 0; k < std::min(kStartSamples, s.size()); ++k) {
        compensated.push_back(s.voltage_v[k] + s.current_a[k] * resistance_ohm_);
      }
      soc0_[i] = std::clamp(model_.state_of_charge_at(percentile(compensated, 0.5)), 0.0, 1.0);
      current_span_a_ =
          std::max(current_span_a_, percentile(s.current_a, 0.95) - percentile(s.current_a, 0.05));
    }
  }

  double scale() const { return model_.nominal_voltage_v / 12.0; }  // thresholds are per 12 V
  bool fitted(std::size_t log) const { return logs_[log].size() >= 2; }
  std::size_t samples() const { return samples_; }
  double capacity_j() const { return model_.capacity_j * std::exp(theta_); }
  double resistance_ohm() const { return resistance_ohm_; }
  const std::vector<double>& soc0() const { return soc0_; }
  double current_span_a() const { return current_span_a_; }

  SolveReport solve(bool free_capacity, bool free_resistance, int max_iterations) {
    ceres::Problem problem;
    build(problem, free_capacity, free_resistance);
    ceres::Solver::Options options;
    options.linear_solver_type = ceres::DENSE_QR;
    options.max_num_iterations = max_iterations;
    options.function_tolerance = 1e-12;
    options.parameter_tolerance = 1e-12;
    return solve_problem(options, problem);
  }

  // ceres::Covariance of the free parameters for unit-weight residuals, times the residuals'
  // variance and the autocorrelation inflation.
  BatterySigmas sigmas(bool free_capacity, bool free_resistance) {
    BatterySigmas out;
    out.soc0.assign(logs_.size(), kNaN);
    ceres::Problem problem;
    build(problem, free_capacity, free_resistance);
    std::vector<const double*> blocks;
    if (free_capacity) blocks.push_back(&theta_);
    if (free_resistance) blocks.push_back(&resistance_ohm_);
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (fitted(i)) blocks.push_back(&soc0_[i]);
    }
    ceres::Covariance::Options options;
    // Rank deficiency (a resistance the current never moves) must fail, not be projected out.
    options.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance covariance(options);
    if (!covariance.Compute(blocks, &problem)) return out;
    const auto n = static_cast<Eigen::Index>(blocks.size());
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(n, n);
    if (!covariance.GetCovarianceMatrix(blocks, c.data())) return out;
    const double dof = static_cast<double>(samples_) - static_cast<double>(n);
    const double variance = dof > 0.0 ? sum_of_squares() / dof : kInf;
    c *= variance * inflation();
    Eigen::Index at = 0;
    if (free_capacity) out.log_capacity = std::sqrt(c(at, at)), ++at;
    if (free_resistance) out.resistance_ohm = std::sqrt(c(at, at)), ++at;
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (fitted(i)) out.soc0[i] = std::sqrt(c(at, at)), ++at;
    }
    out.ok = true;
    return out;
  }

  double rms() const {
    return samples_ > 0 ? std::sqrt(sum_of_squares() / static_cast<double>(samples_)) : 0.0;
  }

  // (1 + rho) / (1 - rho) for the residuals' lag-1 autocorrelation within the logs: the
  // sensor's noise is white, but a curve that is not this battery's and unmodelled polarisation
  // make runs of residuals of one sign, which carry less information than as many white ones.
  double inflation() const {
    double lagged = 0.0, square = 0.0;
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (!fitted(i)) continue;
      const std::vector<double> e = residuals(i);
      for (std::size_t k = 0; k < e.size(); ++k) {
        square += e[k] * e[k];
        if (k > 0) lagged += e[k] * e[k - 1];
      }
    }
    const double rho = std::clamp(square > 0.0 ? lagged / square : 0.0, 0.0, 0.99);
    return (1.0 + rho) / (1.0 - rho);
  }

  // The largest open-circuit voltage change over one log's charge span, and that log.
  std::pair<double, std::size_t> ocv_span_v() const {
    std::pair<double, std::size_t> best{0.0, 0};
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (!fitted(i)) continue;
      const double span = std::abs(model_.open_circuit_voltage_v(soc0_[i]) -
                                   model_.open_circuit_voltage_v(end_soc(i)));
      if (span > best.first) best = {span, i};
    }
    return best;
  }
  double end_soc(std::size_t log) const {
    return soc0_[log] - logs_[log].energy_j.back() / capacity_j();
  }

  bool capacity_at_bound() const { return std::abs(theta_) > log_bound_ * (1.0 - 1e-6); }
  bool resistance_at_bound() const {
    return resistance_ohm_ <= 1e-9 || resistance_ohm_ >= max_resistance_ohm_ * (1.0 - 1e-6);
  }
  // The first log whose soc_0 is at the margin beyond the curve, or logs_.size().
  std::size_t log_beyond_curve() const {
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (fitted(i) && std::abs(soc0_[i] - 0.5) > 0.5 + kSocMargin * (1.0 - 1e-6)) return i;
    }
    return logs_.size();
  }

 private:
  void build(ceres::Problem& problem, bool free_capacity, bool free_resistance) {
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (!fitted(i)) continue;
      problem.AddResidualBlock(new LogVoltageCost(logs_[i], model_, model_.capacity_j), nullptr,
                               &soc0_[i], &theta_, &resistance_ohm_);
      problem.SetParameterLowerBound(&soc0_[i], 0, -kSocMargin);
      problem.SetParameterUpperBound(&soc0_[i], 0, 1.0 + kSocMargin);
    }
    if (samples_ == 0) return;
    problem.SetParameterLowerBound(&theta_, 0, -log_bound_);
    problem.SetParameterUpperBound(&theta_, 0, log_bound_);
    problem.SetParameterLowerBound(&resistance_ohm_, 0, 0.0);
    problem.SetParameterUpperBound(&resistance_ohm_, 0, max_resistance_ohm_);
    if (!free_capacity) problem.SetParameterBlockConstant(&theta_);
    if (!free_resistance) problem.SetParameterBlockConstant(&resistance_ohm_);
  }

  std::vector<double> residuals(std::size_t log) const {
    const BatterySamples& s = logs_[log];
    std::vector<double> e(s.size());
    for (std::size_t k = 0; k < s.size(); ++k) {
      e[k] = extended_ocv_v(model_, soc0_[log] - s.energy_j[k] / capacity_j()) -
             s.current_a[k] * resistance_ohm_ - s.voltage_v[k];
    }
    return e;
  }

  double sum_of_squares() const {
    double sum = 0.0;
    for (std::size_t i = 0; i < logs_.size(); ++i) {
      if (!fitted(i)) continue;
      for (double e : residuals(i)) sum += e * e;
    }
    return sum;
  }

  std::vector<BatterySamples> logs_;
  BatteryModel model_;
  double log_bound_, max_resistance_ohm_;
  double theta_ = 0.0, resistance_ohm_;
  std::vector<double> soc0_;
  std::size_t samples_ = 0;
  double current_span_a_ = 0.0;
};

// Why no parameter is identified when a log's voltage is beyond the open-circuit curve (empty:
// none is).
std::string beyond_curve(const BatteryFit& fit) {
  const std::size_t beyond = fit.log_beyond_curve();
  if (beyond >= fit.soc0().size()) return "";
  return "implausible: log " + std::to_string(beyond) +
         "'s voltage lies beyond the vessel's open-circuit curve (a battery of another nominal "
         "voltage or chemistry, or the wrong vessel file?)";
}

// Why the capacity is not identified at `fit` (empty: it is), with sigma `sigma` (log space).
std::string capacity_verdict(const BatteryFit& fit, double sigma,
                             const IdentificationOptions& options) {
  if (std::string why = beyond_curve(fit); !why.empty()) return why;
  if (fit.capacity_at_bound()) {
    return "implausible: the estimate is at " + short_number(options.max_factor) + " x or 1/" +
           short_number(options.max_factor) +
           " x the prior (a voltage the battery model does not explain, or the wrong vessel "
           "file?)";
  }
  const auto [span, log] = fit.ocv_span_v();
  const double needed = options.min_ocv_span_v * fit.scale();
  if (span < needed) {
    return "not excited: the logs span too little charge: the open-circuit voltage moves by at "
           "most " +
           millivolts(span) + " within one log (log " + std::to_string(log) + ", soc " +
           short_number(fit.soc0()[log], 2) + " to " + short_number(fit.end_soc(log), 2) +
           "), against the " + millivolts(needed) +
           " needed: on the flat middle of a lead-acid curve the voltage says little about the "
           "charge (a longer discharge, or one into the steep part below soc 0.1, identifies it)";
  }
  if (!(sigma <= options.max_capacity_sigma)) {
    return "weakly excited: the data give it a sigma of " +
           (std::isfinite(sigma) ? short_number(100.0 * sigma, 2) + " %" : "infinity") +
           ", more than the " + short_number(100.0 * options.max_capacity_sigma, 2) + " % needed";
  }
  return "";
}

// The resistance the current's variation is measured against: the prior's, or the estimate's
// when larger (a prior of 0 ohm would otherwise never see any).
double reference_resistance(const BatteryFit& fit, double prior_ohm) {
  return std::max(prior_ohm, fit.resistance_ohm());
}

std::string resistance_verdict(const BatteryFit& fit, double sigma, double prior_ohm,
                               const IdentificationOptions& options) {
  if (std::string why = beyond_curve(fit); !why.empty()) return why;
  if (fit.resistance_at_bound()) {
    return "implausible: the estimate is at the search's limit (" +
           short_number(fit.resistance_ohm()) +
           " ohm): a voltage the battery model does not explain, or the wrong vessel file?";
  }
  const double r = reference_resistance(fit, prior_ohm);
  const double sag = fit.current_span_a() * r;
  const double needed = options.min_sag_span_v * fit.scale();
  if (sag < needed) {
    return "not excited: the current varies by at most " + short_number(fit.current_span_a()) +
           " A (5-95 %) within one log, which moves the voltage by " + millivolts(sag) + " at " +
           short_number(r) + " ohm, against the " + millivolts(needed) +
           " needed (load changes: speed changes, turns, holds)";
  }
  if (!(sigma <= options.max_resistance_sigma * r)) {
    return "weakly excited: the data give it a sigma of " + short_number(sigma) +
           " ohm, more than the " + short_number(options.max_resistance_sigma * r) + " ohm needed";
  }
  return "";
}

struct Round {
  bool capacity = true, resistance = true;  // free in this round
};

void record(BatteryParameterEstimate& p, double fitted, double sigma) {
  p.fitted = fitted;
  p.sigma = sigma;
}

BatteryParameterEstimate unfitted(const std::string& name, double prior) {
  BatteryParameterEstimate p;
  p.name = name;
  p.prior = p.estimate = p.fitted = prior;
  p.sigma = kInf;
  return p;
}

// What the logs cannot excite is not fitted at all (its reason into `out`). The current's
// variation says at once whether R can be seen. The charge span needs each log's soc_0, which a
// wrong R biases by (R - R_prior) x the mean current (0.3 V, a third of the charge on the flat
// of the curve, for 0.03 ohm at 11 A), so it is measured with R fitted where the current lets
// it be. `fit` is left there: where every round starts.
Round prescreen(BatteryFit& fit, const protocol::Battery& prior,
                const IdentificationOptions& options, BatteryIdentification* out) {
  Round free;
  if (prior.internal_resistance_ohm > 0.0) {
    if (std::string why = resistance_verdict(fit, 0.0, prior.internal_resistance_ohm, options);
        !why.empty()) {
      free.resistance = false;
      out->resistance.reason = why;
    }
  }
  if (free.resistance) fit.solve(false, true, options.max_iterations);
  if (std::string why = capacity_verdict(fit, 0.0, options); !why.empty()) {
    free.capacity = false;
    out->capacity.reason = why;
  }
  return free;
}

// Fit what `free` frees, screen at the estimate, refit from the start without what failed,
// until the set holds still; each parameter's last fitted value and sigma, and the reasons, go
// into `out`. Leaves `fit` at the final set's estimate and returns its sigmas.
BatterySigmas screen_in_rounds(BatteryFit& fit, const protocol::Battery& prior,
                               const IdentificationOptions& options, Round* free,
                               SolveReport* report, BatteryIdentification* out) {
  const BatteryFit start = fit;
  BatterySigmas sigma;
  for (int round = 0; round < kBatteryRounds; ++round) {
    fit = start;
    *report = fit.solve(free->capacity, free->resistance, options.max_iterations);
    sigma = fit.sigmas(free->capacity, free->resistance);
    if (!free->capacity && !free->resistance) break;
    const double log_c = sigma.ok ? sigma.log_capacity : kInf;
    const double r_sigma = sigma.ok ? sigma.resistance_ohm : kInf;
    std::string c_why = free->capacity ? capacity_verdict(fit, log_c, options) : "";
    std::string r_why =
        free->resistance ? resistance_verdict(fit, r_sigma, prior.internal_resistance_ohm, options)
                         : "";
    if (free->capacity) record(out->capacity, fit.capacity_j(), fit.capacity_j() * log_c);
    if (free->resistance) record(out->resistance, fit.resistance_ohm(), r_sigma);
    if (c_why.empty() && r_why.empty()) break;
    // Both only weakly determined: drop the weaker first, since the two may be confounded
    // (a current that grows as the charge falls) and the other may stand alone.
    if (c_why.rfind("weakly", 0) == 0 && r_why.rfind("weakly", 0) == 0) {
      const double c_ratio = log_c / options.max_capacity_sigma;
      const double r_ratio = r_sigma / (options.max_resistance_sigma *
                                        reference_resistance(fit, prior.internal_resistance_ohm));
      (c_ratio >= r_ratio ? r_why : c_why).clear();
    }
    if (!c_why.empty()) {
      free->capacity = false;
      out->capacity.reason = c_why;
    }
    if (!r_why.empty()) {
      free->resistance = false;
      out->resistance.reason = r_why;
    }
    if (round + 1 == kBatteryRounds) {
      fit = start;  // out of rounds: refit the last set so that the estimates match it
      *report = fit.solve(free->capacity, free->resistance, options.max_iterations);
      sigma = fit.sigmas(free->capacity, free->resistance);
    }
  }
  return sigma;
}

// The final fit into `out`: what was identified replaces the prior's, with its sigma.
void collect_battery(const BatteryFit& fit, const BatterySigmas& sigma, Round free,
                     const protocol::Battery& prior, BatteryIdentification* out) {
  out->capacity.identified = free.capacity;
  out->resistance.identified = free.resistance;
  if (free.capacity) {
    const double log_c = sigma.ok ? sigma.log_capacity : kInf;
    record(out->capacity, fit.capacity_j(), fit.capacity_j() * log_c);
    out->capacity.estimate = fit.capacity_j();
    // The prior's spread is of one discharge's capacity about the battery's (temperature, rate):
    // it stays, and the estimate's own uncertainty adds to it (docs/identification.md).
    out->capacity_std_j = std::hypot(prior.capacity_std_j, out->capacity.sigma);
  }
  if (free.resistance) {
    record(out->resistance, fit.resistance_ohm(), sigma.ok ? sigma.resistance_ohm : kInf);
    out->resistance.estimate = fit.resistance_ohm();
  }
  for (std::size_t i = 0; i < out->initial_soc.size(); ++i) {
    if (!fit.fitted(i)) continue;
    out->initial_soc[i] = fit.soc0()[i];
    out->initial_soc_sigma[i] = sigma.ok ? sigma.soc0[i] : kInf;
  }
  out->ocv_span_v = fit.ocv_span_v().first;
  out->current_span_a = fit.current_span_a();
  out->identified_rms_v = fit.rms();
  out->inflation = fit.inflation();
}

}  // namespace

BatterySamples battery_samples(const VehicleLog& log, const protocol::Battery& battery,
                               const std::string& where) {
  BatterySamples s;
  const bool has_current = !log.current_a.empty(), has_energy = !log.energy_j.empty();
  std::vector<double> t, logged_energy;
  double previous_v = kNaN, previous_i = kNaN;
  for (std::size_t k = 0; k < log.rows(); ++k) {
    const double v = log.voltage_v[k];
    const double i =
        has_current && std::isfinite(log.current_a[k]) ? log.current_a[k] : log.power_w[k] / v;
    // The power sensor is slower than the log: a row repeating the previous row's voltage and
    // current holds the same sample.
    const bool repeated = v == previous_v && i == previous_i;
    previous_v = v;
    previous_i = i;
    // No sample yet (the monitor reads 0 V before its first) or a battery that has cut out.
    if (repeated ||
        !(std::isfinite(v) && v > 0.5 * battery.nominal_voltage_v && std::isfinite(i))) {
      continue;
    }
    s.voltage_v.push_back(v);
    s.current_a.push_back(i);
    t.push_back(log.t_s[k]);
    logged_energy.push_back(has_energy ? log.energy_j[k] : kNaN);
  }
  const std::size_t n = s.size();
  const auto negative =
      std::count_if(s.current_a.begin(), s.current_a.end(), [](double i) { return i < 0.0; });
  if (2 * static_cast<std::size_t>(negative) > n) {
    throw Error(ErrorCode::kInvalidField,
                log.path + ": the current (column " + (has_current ? "I" : "P / V") +
                    ") is negative in " + std::to_string(negative) + " of " + std::to_string(n) +
                    " samples: the battery model counts discharge as positive (a current sensor "
                    "the other way round?)",
                where);
  }
  const bool counted = has_energy && n > 0 &&
                       std::all_of(logged_energy.begin(), logged_energy.end(),
                                   [](double e) { return std::isfinite(e); });
  s.energy_j.assign(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) {
    if (!counted) {
      // The agent's own count: the trapezoid rule over the samples.
      s.energy_j[k] =
          s.energy_j[k - 1] +
          0.5 * (s.voltage_v[k] * s.current_a[k] + s.voltage_v[k - 1] * s.current_a[k - 1]) *
              (t[k] - t[k - 1]);
      continue;
    }
    if (logged_energy[k] < logged_energy[k - 1] - 1e-3 * battery.capacity_j) {
      throw Error(ErrorCode::kInvalidField,
                  log.path + ": column E falls from " + short_number(logged_energy[k - 1], 8) +
                      " J to " + short_number(logged_energy[k], 8) +
                      " J at t = " + short_number(t[k], 8) +
                      " s: the energy count restarted (split the log there: the battery model "
                      "counts the terminal energy from the log's start)",
                  where);
    }
    s.energy_j[k] = logged_energy[k] - logged_energy[0];
  }
  return s;
}

BatteryIdentification fit_battery(const std::vector<VehicleLog>& logs,
                                  const protocol::Battery& prior,
                                  const IdentificationOptions& options) {
  BatteryIdentification out;
  out.capacity = unfitted("capacity_j", prior.capacity_j);
  out.resistance = unfitted("internal_resistance_ohm", prior.internal_resistance_ohm);
  out.capacity_std_j = prior.capacity_std_j;
  out.initial_soc.assign(logs.size(), kNaN);
  out.initial_soc_sigma.assign(logs.size(), kNaN);
  std::vector<BatterySamples> samples;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    samples.push_back(battery_samples(logs[i], prior, "/logs/" + std::to_string(i)));
  }
  BatteryFit fit(std::move(samples), battery_model(prior), options.max_factor);
  out.samples = fit.samples();
  if (fit.samples() < kMinSamples) {
    out.capacity.reason = out.resistance.reason = "not excited: the logs hold " +
                                                  std::to_string(fit.samples()) +
                                                  " voltage samples (columns V and I, or P, empty)";
    return out;
  }
  // The prior: each log's charge alone, for the residual the prior leaves.
  const SolveReport at_prior = fit.solve(false, false, options.max_iterations);
  out.prior_rms_v = fit.rms();
  Round free = prescreen(fit, prior, options, &out);
  SolveReport report;
  const BatterySigmas sigma = screen_in_rounds(fit, prior, options, &free, &report, &out);
  collect_battery(fit, sigma, free, prior, &out);
  out.converged = at_prior.converged && report.converged;
  out.report = report.brief;
  return out;
}

}  // namespace waverley::energy::identification
