#include "waverley/energy_model/identification.hpp"

#include "battery_fit.hpp"
#include "factor_screening.hpp"
#include "hull_fit.hpp"
#include "identified_vessel.hpp"
#include "log_forces.hpp"
#include "power_fit.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <utility>

namespace waverley::energy {
namespace {

using identification::FactorInfo;
using identification::FactorScreen;
using identification::hull_value;
using identification::HullFit;
using identification::kHullFactorNames;
using identification::kHullFactors;
using identification::kPowerFactors;
using identification::LogForces;
using identification::PowerFit;

constexpr int kMaxRounds = 4;

std::string short_number(double x) {
  std::ostringstream out;
  out.precision(3);
  out << x;
  return out.str();
}

// What moves each factor, for the reasons of those the logs do not pin down.
const char* excited_by(const std::string& name) {
  static const std::map<std::string, const char*, std::less<>> motion = {
      {"x_udot", "surge acceleration (speed changes)"},
      {"y_vdot", "sway acceleration"},
      {"n_rdot", "yaw acceleration (turns starting and stopping)"},
      {"x_u", "surge at different speeds"},
      {"x_uu", "surge at different speeds"},
      {"y_v", "sway motion"},
      {"y_vv", "sway at different speeds"},
      {"n_r", "turning at different rates"},
      {"n_rr", "turning at different rates"},
      {"y_r", "sway force while turning"},
      {"n_v", "yaw moment while drifting sideways"},
      {"power_scale", "thrust"},
      {"hotel_w", "power samples"}};
  const auto it = motion.find(name);
  return it == motion.end() ? "excitation" : it->second;
}

std::string group_of(const std::string& name) {
  if (name == "power_scale" || name == "hotel_w") return "power";
  if (name.find("dot") != std::string::npos) return "added_mass";
  return "damping";
}

double inflation_of(double rho) {
  const double r = std::clamp(rho, 0.0, 0.99);
  return (1.0 + r) / (1.0 - r);
}

// Prior sigma of a factor (log space): the prior's own identified block when it names it,
// else its group's sigma (the hotel load's relative std).
double prior_sigma(const protocol::Vessel& v, const std::string& name) {
  const auto& joint = v.uncertainty.identified;
  for (std::size_t i = 0; i < joint.parameters.size(); ++i) {
    if (joint.parameters[i] == name) return std::sqrt(joint.covariance[i][i]);
  }
  const std::string group = group_of(name);
  if (name == "power_scale") return v.uncertainty.power_curve_sigma;
  if (name == "hotel_w") return v.hotel.mean_w > 0.0 ? v.hotel.std_w / v.hotel.mean_w : 0.0;
  return group == "added_mass" ? v.uncertainty.added_mass_sigma : v.uncertainty.damping_sigma;
}

void check_logs(const std::vector<VehicleLog>& logs, const protocol::Vessel& prior) {
  std::size_t rows = 0;
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const VehicleLog& log = logs[l];
    const std::string where = "/logs/" + std::to_string(l);
    const std::size_t n = log.rows();
    if (log.u.size() != n || log.v.size() != n || log.r.size() != n || log.duty.size() != n ||
        log.power_w.size() != n || log.voltage_v.size() != n || log.mode.size() != n) {
      throw Error(ErrorCode::kInvalidField, "columns of different lengths", where);
    }
    // The battery columns are optional: empty, or one value per row.
    if ((!log.current_a.empty() && log.current_a.size() != n) ||
        (!log.energy_j.empty() && log.energy_j.size() != n)) {
      throw Error(ErrorCode::kInvalidField, "columns of different lengths", where);
    }
    for (std::size_t k = 0; k < n; ++k) {
      if (log.duty[k].size() != prior.thrusters.size()) {
        throw Error(ErrorCode::kInvalidField,
                    log.path + ": " + std::to_string(log.duty[k].size()) + " duties for the " +
                        std::to_string(prior.thrusters.size()) + " thrusters of vessel \"" +
                        prior.name + "\"",
                    where);
      }
      if (k > 0 && !(log.t_s[k] > log.t_s[k - 1])) {
        throw Error(ErrorCode::kInvalidField, log.path + ": time does not increase", where);
      }
    }
    rows += n;
  }
  if (rows == 0) throw Error(ErrorCode::kInvalidField, "the logs hold no rows", "/logs");
}

struct Factors {
  std::vector<FactorInfo> info;  // all 13, identifiable order
  std::vector<double> prior_value;
};

Factors describe(const protocol::Vessel& prior) {
  Factors f;
  protocol::Hull hull = prior.hull;
  for (const std::string& name : protocol::identifiable_parameters()) {
    FactorInfo info;
    info.name = name;
    info.prior_sigma = prior_sigma(prior, name);
    info.excited_by = excited_by(name);
    double value = 1.0;
    if (name == "hotel_w") {
      value = prior.hotel.mean_w;
    } else if (double* h = hull_value(hull, name)) {
      value = *h;
    }
    if (value == 0.0) {
      info.candidate = false;
      info.excluded_reason =
          "the prior value is 0: identification scales a coefficient by a factor, which cannot "
          "move 0";
    }
    f.info.push_back(info);
    f.prior_value.push_back(value);
  }
  return f;
}

// Every candidate of a group the logs cannot fit at all is excluded for `reason`.
void exclude_all(std::vector<FactorInfo>& factors, const std::string& reason) {
  for (FactorInfo& f : factors) {
    if (!f.candidate) continue;
    f.candidate = false;
    f.excluded_reason = reason;
  }
}

struct GroupOutcome {
  std::vector<bool> identified;
  std::vector<double> sigma;
  std::vector<std::string> reason;
  std::vector<double> theta;   // 0 for the factors not identified
  Eigen::MatrixXd covariance;  // of the identified factors (others 0), inflated
  double inflation = 1.0;
  bool converged = true;
  std::string report;
};

// Fit, screen at the estimate, refit, until the identified set holds still: `start` is
// the fit at the prior, `solve(fit, free)` fits the free factors from there and returns
// (converged, report). Factors at the plausible limit are dropped too.
template <typename Fit, std::size_t N, typename Solve>
GroupOutcome fit_group(const Fit& start, std::vector<FactorInfo> factors,
                       const IdentificationOptions& options, const Solve& solve,
                       const std::function<void()>& advance) {
  GroupOutcome out;
  const auto drop = [&](std::size_t i, const std::string& reason) {
    factors[i].candidate = false;
    factors[i].excluded_reason = reason;
  };
  // Every candidate first: at the prior the residuals carry the prior's own error, which would
  // understate what the data say. The soft bounds keep a factor the data do not move near its
  // start meanwhile.
  std::array<bool, N> free{};
  for (std::size_t i = 0; i < N; ++i) free[i] = factors[i].candidate;
  FactorScreen screen;
  Fit fit = start;
  for (int round = 0; round < kMaxRounds; ++round) {
    fit = start;
    const auto [converged, report] = solve(fit, free);
    out.converged = converged;
    out.report = report;
    out.inflation = inflation_of(fit.autocorrelation());
    screen = identification::screen_factors(fit.information() / out.inflation, factors,
                                            options.identified_sigma_ratio);
    // A factor the data pin down but put beyond the plausible range: the model or the log is
    // wrong about it, so it keeps the prior (a weak factor's wandering is reported as weak).
    bool implausible = false;
    for (std::size_t i = 0; i < N; ++i) {
      if (screen.identified[i] && fit.at_bound(static_cast<int>(i))) {
        screen.identified[i] = false;
        screen.reason[i] = "implausible: the estimate is beyond " +
                           short_number(options.max_factor) +
                           " x the prior (wind or current in the logs, or the wrong vessel file?)";
        implausible = true;
      }
    }
    if (implausible) {
      std::vector<bool> keep = screen.identified;
      const Eigen::MatrixXd c =
          identification::restricted_inverse(fit.information() / out.inflation, keep);
      for (std::size_t i = 0; i < N; ++i) {
        if (keep[i])
          screen.sigma[i] =
              std::sqrt(c(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(i)));
      }
    }
    if (advance) advance();
    std::array<bool, N> next{};
    for (std::size_t i = 0; i < N; ++i) {
      next[i] = screen.identified[i];
      if (!next[i]) drop(i, screen.reason[i]);
    }
    if (next == free) break;
    free = next;
    if (round + 1 == kMaxRounds) {
      fit = start;  // out of rounds: refit the last set so that the estimate matches it
      solve(fit, free);
    }
  }
  out.identified.assign(free.begin(), free.end());
  out.sigma = screen.sigma;
  out.reason = screen.reason;
  out.theta.assign(N, 0.0);
  for (std::size_t i = 0; i < N; ++i) {
    if (free[i]) out.theta[i] = fit.theta()[i];
  }
  Eigen::MatrixXd covariance;
  if (!fit.covariance(free, &covariance)) {
    // Ceres refuses a numerically rank-deficient Jacobian; the screened set should not be one,
    // and where both exist the eigen-thresholded inverse is the same matrix.
    covariance = identification::restricted_inverse(fit.information(), out.identified);
  }
  out.covariance = covariance * out.inflation;
  for (std::size_t i = 0; i < N; ++i) {
    const auto ii = static_cast<Eigen::Index>(i);
    if (free[i]) out.sigma[i] = std::sqrt(out.covariance(ii, ii));
  }
  return out;
}

// Power: the two factors after the hull's eleven, fitted to the logged power.
GroupOutcome fit_power(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
                       const protocol::Vessel& prior, const Factors& factors,
                       const IdentificationOptions& options, IdentificationResult* result) {
  std::vector<FactorInfo> power_factors(factors.info.begin() + kHullFactors, factors.info.end());
  PowerFit power_fit(logs, forces, prior.hotel.mean_w, options.max_factor);
  result->power_samples = power_fit.samples();
  if (power_fit.samples() == 0) {
    exclude_all(power_factors, "not excited: the logs hold no power samples (column P empty)");
  } else if (power_fit.propulsion_energy() == 0.0 && power_factors[0].candidate) {
    power_factors[0].candidate = false;
    power_factors[0].excluded_reason = "not excited: the logs have no thrust";
  }
  PowerFit power_final = power_fit;
  const GroupOutcome power = fit_group<PowerFit, kPowerFactors>(
      power_fit, power_factors, options,
      [&](PowerFit& f, const std::array<bool, kPowerFactors>& free) {
        const auto solved = f.solve(free, options.max_iterations);
        power_final = f;
        return std::pair{solved.converged || f.samples() == 0, solved.brief};
      },
      {});
  result->power_inflation = power.inflation;
  result->residuals.push_back({"power_w", power_fit.rms(), power_final.rms(), power_fit.samples()});
  return power;
}

// Hull: the prior first (initial velocities only, channel weights from its residuals), then the
// screened factors; `advance` reports each round.
GroupOutcome fit_hull(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
                      const protocol::Vessel& prior, const Factors& factors,
                      const IdentificationOptions& options, const std::function<void()>& advance,
                      IdentificationResult* result) {
  std::vector<FactorInfo> hull_factors(factors.info.begin(), factors.info.begin() + kHullFactors);
  HullFit hull_fit(logs, forces, HullModel::from(prior.hull), options.window_s, options.max_factor);
  result->windows = hull_fit.windows();
  if (hull_fit.windows() == 0) {
    exclude_all(hull_factors, "not excited: the logs hold no stretch of motion to fit");
  }
  const std::array<bool, kHullFactors> none{};
  hull_fit.solve(none, options.max_iterations, options.threads);
  hull_fit.reweight();
  hull_fit.solve(none, options.max_iterations, options.threads);
  const Eigen::Vector3d prior_rms = hull_fit.rms();
  advance();
  HullFit hull_final = hull_fit;
  const GroupOutcome hull = fit_group<HullFit, kHullFactors>(
      hull_fit, hull_factors, options,
      [&](HullFit& f, const std::array<bool, kHullFactors>& free) {
        const auto first = f.solve(free, options.max_iterations, options.threads);
        f.reweight();
        const auto second = f.solve(free, options.max_iterations, options.threads);
        hull_final = f;
        return std::pair{(first.converged && second.converged) || f.windows() == 0, second.brief};
      },
      advance);
  result->hull_inflation = hull.inflation;
  const Eigen::Vector3d identified_rms = hull_final.rms();
  const char* channels[3] = {"u_mps", "v_mps", "r_rps"};
  for (int c = 0; c < 3; ++c) {
    result->residuals.push_back(
        {channels[c], prior_rms(c), identified_rms(c), hull_final.samples()});
  }
  return hull;
}

// The estimates, in identifiable order (the hull's eleven, then power_scale, hotel_w), and the
// joint covariance block of the identified ones (each group's block; none across groups).
void collect_estimates(const protocol::Vessel& prior, const Factors& factors,
                       const GroupOutcome& hull, const GroupOutcome& power,
                       IdentificationResult* result) {
  const std::vector<std::string>& names = protocol::identifiable_parameters();
  std::vector<double> theta(names.size(), 0.0);
  std::vector<bool> identified(names.size(), false);
  Eigen::MatrixXd covariance = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(names.size()),
                                                     static_cast<Eigen::Index>(names.size()));
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool is_hull = i < static_cast<std::size_t>(kHullFactors);
    const std::size_t g = is_hull ? i : i - kHullFactors;
    const GroupOutcome& outcome = is_hull ? hull : power;
    ParameterEstimate e;
    e.name = names[i];
    e.group = group_of(names[i]);
    e.prior = factors.prior_value[i];
    e.prior_sigma = factors.info[i].prior_sigma;
    e.identified = outcome.identified[g];
    e.sigma = outcome.sigma[g];
    e.reason = e.identified ? "" : outcome.reason[g];
    theta[i] = e.identified ? outcome.theta[g] : 0.0;
    e.estimate = e.prior * std::exp(theta[i]);
    identified[i] = e.identified;
    result->parameters.push_back(e);
    for (std::size_t j = 0; j < names.size(); ++j) {
      const bool same_group = (j < static_cast<std::size_t>(kHullFactors)) == is_hull;
      if (!same_group) continue;
      const std::size_t h = is_hull ? j : j - kHullFactors;
      covariance(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) =
          outcome.covariance(static_cast<Eigen::Index>(g), static_cast<Eigen::Index>(h));
    }
  }
  result->joint = identification::joint_block(prior.uncertainty.identified, identified, covariance);
}

}  // namespace

bool IdentificationOptions::IsValid(std::string* error) const {
  if (!(window_s > 0.0 && std::isfinite(window_s))) {
    return invalid(error, "window_s: expected a positive number of seconds");
  }
  if (!(max_gap_s > 0.0 && std::isfinite(max_gap_s))) {
    return invalid(error, "max_gap_s: expected a positive number of seconds");
  }
  if (!(identified_sigma_ratio > 0.0 && identified_sigma_ratio <= 1.0)) {
    return invalid(error, "identified_sigma_ratio: expected a number in (0, 1]");
  }
  if (!(max_factor > 1.0 && std::isfinite(max_factor))) {
    return invalid(error, "max_factor: expected a finite number > 1");
  }
  if (!(max_capacity_sigma > 0.0 && std::isfinite(max_capacity_sigma))) {
    return invalid(error, "max_capacity_sigma: expected a positive fraction");
  }
  if (!(min_ocv_span_v >= 0.0 && std::isfinite(min_ocv_span_v))) {
    return invalid(error, "min_ocv_span_v: expected a number of volts >= 0");
  }
  if (!(max_resistance_sigma > 0.0 && std::isfinite(max_resistance_sigma))) {
    return invalid(error, "max_resistance_sigma: expected a positive fraction");
  }
  if (!(min_sag_span_v >= 0.0 && std::isfinite(min_sag_span_v))) {
    return invalid(error, "min_sag_span_v: expected a number of volts >= 0");
  }
  if (max_iterations < 1) return invalid(error, "max_iterations: expected an integer >= 1");
  if (threads < 1) return invalid(error, "threads: expected an integer >= 1");
  return true;
}

IdentificationResult identify_vessel(const std::vector<VehicleLog>& logs,
                                     const protocol::Vessel& prior,
                                     const IdentificationOptions& options,
                                     const ProgressCallback& progress) {
  std::string why;
  if (!options.IsValid(&why)) {
    throw Error(ErrorCode::kInvalidField, why.substr(why.find(':') + 2),
                "/options/" + why.substr(0, why.find(':')));
  }
  check_logs(logs, prior);
  constexpr std::size_t kSteps = 5 + kMaxRounds;
  std::size_t step = 0;
  const std::function<void()> advance = [&] {
    if (progress) progress(++step, kSteps);
  };

  IdentificationResult result;
  std::vector<LogForces> forces;
  for (const VehicleLog& log : logs) {
    forces.push_back(identification::reconstruct_forces(log, prior, options.max_gap_s));
    result.rows += log.rows();
  }
  const Factors factors = describe(prior);
  advance();
  // First: it is the quickest, and it refuses battery columns it cannot read before the long
  // fits.
  result.battery = identification::fit_battery(logs, prior.battery, options);
  advance();
  const GroupOutcome power = fit_power(logs, forces, prior, factors, options, &result);
  advance();
  const GroupOutcome hull = fit_hull(logs, forces, prior, factors, options, advance, &result);
  result.converged = power.converged && hull.converged && result.battery.converged;
  result.power_report = power.report;
  result.hull_report = hull.report;
  collect_estimates(prior, factors, hull, power, &result);
  result.vessel = identification::identified_vessel(prior, result, logs, options);
  if (progress) progress(kSteps, kSteps);
  return result;
}

}  // namespace waverley::energy
