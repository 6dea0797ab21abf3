#include "waverley/agent/forecast_evaluation.hpp"

#include "waverley/agent/onboard_plan.hpp"
#include "waverley/energy_model/power_curve.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/forecast/log_table.hpp"
#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <optional>

namespace waverley::agent {
namespace {

using forecast::LogTable;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

struct TimedPlan {
  double t_s = 0.0;
  OnboardPlan plan;
};

// plans.jsonl beside the log, oldest first; none when the log has no plans file.
std::vector<TimedPlan> read_plans(const std::string& csv_path) {
  std::vector<TimedPlan> plans;
  std::ifstream in(std::filesystem::path(csv_path).parent_path() / "plans.jsonl");
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    plans.push_back({j.at("t").get<double>(), parse_onboard_plan(j.at("plan"))});
  }
  return plans;
}

const OnboardPlan* plan_at(const std::vector<TimedPlan>& plans, double t_s) {
  const OnboardPlan* in_force = nullptr;
  for (const TimedPlan& p : plans) {
    if (p.t_s <= t_s + 1e-9) in_force = &p.plan;
  }
  return in_force;
}

// std / mean of the leg the vehicle is on: into `task`, or home when there is none.
std::optional<double> leg_spread(const OnboardPlan* plan, const std::string& task) {
  if (plan == nullptr || plan->legs.empty()) return std::nullopt;
  const OnboardLeg* leg = &plan->legs.back();
  if (!task.empty()) {
    leg = nullptr;
    for (std::size_t k = 0; k < plan->tasks.size(); ++k) {
      if (plan->tasks[k].id == task) leg = &plan->legs[k];
    }
    if (leg == nullptr) return std::nullopt;
  }
  if (!(leg->mean_j > 0.0)) return std::nullopt;
  return leg->std_j / leg->mean_j;
}

// The logged manoeuvre at a row: a transit (from finite), a hold (target without from), or none.
struct LoggedManoeuvre {
  enum Kind { kNone, kTransit, kHold } kind = kNone;
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  bool operator==(const LoggedManoeuvre& o) const {
    return kind == o.kind && from == o.from && target == o.target;
  }
};

class LogReplay {
 public:
  LogReplay(const LogTable& log, const protocol::Vessel& vessel, double step_s)
      : log_(log), rows_(forecast::rows_at_step(log, step_s)), vessel_(vessel) {
    for (const char* c : {"t", "x", "y", "psi", "u", "v", "r", "tau_x", "tau_y", "tau_n", "P", "E",
                          "from_x", "from_y", "target_x", "target_y", "target_psi"}) {
      columns_.push_back(&log.column(c));
    }
    if (log.has("wind_x") && log.has("wind_y")) {
      wind_ = {&log.column("wind_x"), &log.column("wind_y")};
    }
    duties_ = log.names_with_prefix("duty_");
    if (duties_.size() != vessel.thrusters.size()) {
      throw Error(ErrorCode::kInvalidField,
                  "the log \"" + log.source() + "\" has " + std::to_string(duties_.size()) +
                      " duty columns for the vessel's " + std::to_string(vessel.thrusters.size()) +
                      " thrusters",
                  "--vessel");
    }
    for (const std::string& d : duties_) duty_columns_.push_back(&log.column(d));
  }

  std::size_t size() const { return rows_.size(); }
  double value(int column, std::size_t k) const { return (*columns_[column])[rows_[k]]; }
  double t(std::size_t k) const { return value(0, k); }
  double energy(std::size_t k) const { return value(11, k); }
  const std::string& task(std::size_t k) const { return log_.text("task")[rows_[k]]; }

  ForecastObservation observation(std::size_t k) const {
    ForecastObservation o;
    o.eta = {value(1, k), value(2, k), value(3, k)};
    o.nu = {value(4, k), value(5, k), value(6, k)};
    o.tau = {value(7, k), value(8, k), value(9, k)};
    o.duty.resize(static_cast<Eigen::Index>(duties_.size()));
    for (std::size_t i = 0; i < duties_.size(); ++i) {
      o.duty(static_cast<Eigen::Index>(i)) = (*duty_columns_[i])[rows_[k]];
    }
    o.curve_power_w = energy::curve_power_at_duties(vessel_.thrusters, o.duty);
    o.power_w = value(10, k);
    if (wind_.first != nullptr) {
      const Eigen::Vector2d wind((*wind_.first)[rows_[k]], (*wind_.second)[rows_[k]]);
      if (wind.allFinite()) o.wind = wind;
    }
    for (double* x : {&o.eta.x(), &o.eta.y(), &o.eta.z(), &o.nu.x(), &o.nu.y(), &o.nu.z()}) {
      if (!std::isfinite(*x)) *x = 0.0;  // before the EKF's first fix
    }
    return o;
  }

  LoggedManoeuvre manoeuvre(std::size_t k) const {
    LoggedManoeuvre m;
    const double fx = value(12, k), fy = value(13, k);
    const double tx = value(14, k), ty = value(15, k), tpsi = value(16, k);
    if (std::isfinite(fx) && std::isfinite(tx)) {
      m.kind = LoggedManoeuvre::kTransit;
      m.from = {fx, fy};
      m.target = {tx, ty, 0.0};
    } else if (std::isfinite(tx) && std::isfinite(tpsi)) {
      m.kind = LoggedManoeuvre::kHold;
      m.target = {tx, ty, tpsi};
    }
    return m;
  }

 private:
  const LogTable& log_;
  std::vector<std::size_t> rows_;
  const protocol::Vessel& vessel_;
  std::vector<const std::vector<double>*> columns_;
  std::vector<std::string> duties_;
  std::vector<const std::vector<double>*> duty_columns_;
  // wind_x, wind_y where the log has them (an anemometer), else null.
  std::pair<const std::vector<double>*, const std::vector<double>*> wind_{nullptr, nullptr};
};

// A transit that starts at row k: each forecaster's energy for the whole leg, from its start (the
// copy's controllers fresh, as the vehicle's were) to the copy's arrival, against what the leg
// took. Legs the log
// does not hold to their end are left out.
void forecast_leg(const LogReplay& replay, std::size_t k, const LoggedManoeuvre& m,
                  const std::vector<TimedPlan>& plans, const protocol::Vessel& vessel,
                  const std::vector<EnergyForecaster*>& forecasters,
                  std::vector<ForecasterEvaluation>& out, EnergyForecast& forecast) {
  std::size_t last = k;
  while (last + 1 < replay.size() && replay.manoeuvre(last + 1) == m) ++last;
  if (last + 1 >= replay.size() || last == k) return;  // the log ends inside the leg
  const OnboardPlan* plan = plan_at(plans, replay.t(k));
  Pilot pilot(plan ? at_plan_speed(vessel, *plan) : vessel);
  pilot.transit(m.from, m.target.head<2>());
  // Twice the leg's logged length is room enough for any forecast that arrives at all.
  const int steps = static_cast<int>(2 * (last - k));
  const double actual = replay.energy(last) - replay.energy(k);
  for (std::size_t f = 0; f < forecasters.size(); ++f) {
    forecasters[f]->forecast(pilot, steps, forecast);
    // A forecaster that knows no arrival (persistence, or a copy that never got there) is
    // taken at the leg's real duration: told when the leg ends, what would it have said.
    const double forecast_j = forecast.arrival_step >= 0
                                  ? forecast.energy_j.back()
                                  : forecast.energy_at(replay.t(last) - replay.t(k));
    out[f].leg_error_j.push_back(actual - forecast_j);
    out[f].leg_actual_j.push_back(actual);
  }
}

}  // namespace

bool ForecastEvaluationOptions::IsValid(std::string* error) const {
  if (horizons_s.empty()) return invalid(error, "horizons_s must not be empty");
  for (std::size_t k = 0; k < horizons_s.size(); ++k) {
    if (!(horizons_s[k] > 0.0) || (k > 0 && !(horizons_s[k] > horizons_s[k - 1]))) {
      return invalid(error, "horizons_s must be positive and increasing");
    }
  }
  if (!(origin_every_s > 0.0)) return invalid(error, "origin_every_s must be > 0");
  if (!(feed_in_s >= 0.0)) return invalid(error, "feed_in_s must be >= 0");
  return true;
}

std::vector<ForecasterEvaluation> evaluate_forecasters(
    const std::vector<std::string>& logs, const protocol::Vessel& vessel,
    const std::vector<EnergyForecaster*>& forecasters, const ForecastEvaluationOptions& options,
    const std::function<void(std::size_t, std::size_t)>& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("forecast evaluation: " + error);
  if (forecasters.empty()) throw std::invalid_argument("forecast evaluation: no forecasters");
  const double step = forecasters.front()->step_s();
  for (const EnergyForecaster* f : forecasters) {
    if (std::abs(f->step_s() - step) > 1e-12) {
      throw Error(ErrorCode::kInvalidField,
                  "the forecasters' steps differ (" + std::string(f->name()) + ")", "--model");
    }
  }
  std::vector<ForecasterEvaluation> out(forecasters.size());
  for (std::size_t f = 0; f < forecasters.size(); ++f) {
    out[f].forecaster = std::string(forecasters[f]->name());
    for (double h : options.horizons_s) out[f].horizons.push_back({h, {}, {}, {}});
  }
  const int max_steps = static_cast<int>(std::lround(options.horizons_s.back() / step));
  EnergyForecast forecast;

  for (std::size_t l = 0; l < logs.size(); ++l) {
    const LogTable table = LogTable::read(logs[l]);
    const std::vector<TimedPlan> plans = read_plans(logs[l]);
    const LogReplay replay(table, vessel, step);
    for (EnergyForecaster* f : forecasters) f->reset();
    std::optional<double> first_t;
    double next_origin = -1.0;
    for (std::size_t k = 0; k < replay.size(); ++k) {
      const ForecastObservation now = replay.observation(k);
      for (EnergyForecaster* f : forecasters) f->observe(now);
      if (!first_t) first_t = replay.t(k);
      const LoggedManoeuvre m = replay.manoeuvre(k);
      if (m.kind == LoggedManoeuvre::kTransit && k > 0 && !(replay.manoeuvre(k - 1) == m) &&
          replay.t(k) >= *first_t + options.feed_in_s) {
        forecast_leg(replay, k, m, plans, vessel, forecasters, out, forecast);
      }
      if (m.kind == LoggedManoeuvre::kNone || replay.t(k) < *first_t + options.feed_in_s ||
          replay.t(k) + 1e-9 < next_origin) {
        continue;
      }
      next_origin = replay.t(k) + options.origin_every_s;
      // How far the logged manoeuvre lasts from here: the forecast is compared that far.
      std::size_t last = k;
      while (last + 1 < replay.size() && last - k < static_cast<std::size_t>(max_steps) &&
             replay.manoeuvre(last + 1) == m) {
        ++last;
      }
      const int steps = static_cast<int>(last - k);
      if (steps < 1) continue;
      const OnboardPlan* plan = plan_at(plans, replay.t(k));
      Pilot pilot(plan ? at_plan_speed(vessel, *plan) : vessel);
      if (m.kind == LoggedManoeuvre::kTransit) {
        pilot.transit(m.from, m.target.head<2>());
      } else {
        pilot.hold(m.target);
      }
      // The copy's controllers replayed on the logged estimates since the manoeuvre began (the
      // vehicle's pilot reset them then): their integrators then hold what the vehicle's held,
      // as a copy of the vehicle's own pilot would onboard.
      std::size_t first = k;
      while (first > 0 && replay.manoeuvre(first - 1) == m) --first;
      for (std::size_t j = first; j < k; ++j) {
        const ForecastObservation then = replay.observation(j);
        pilot.step(then.eta, then.nu, step);
      }
      const std::optional<double> spread = leg_spread(plan, replay.task(k));
      for (std::size_t f = 0; f < forecasters.size(); ++f) {
        const double cpu = thread_cpu_s();
        forecasters[f]->forecast(pilot, steps, forecast);
        out[f].forecast_cpu_s += thread_cpu_s() - cpu;
        ++out[f].forecasts;
        out[f].forecast_steps += forecast.steps();
        for (HorizonEvaluation& h : out[f].horizons) {
          const auto ahead = static_cast<std::size_t>(std::lround(h.horizon_s / step));
          if (ahead > static_cast<std::size_t>(steps)) break;
          const double actual = replay.energy(k + ahead) - replay.energy(k);
          const double miss = actual - forecast.energy_at(h.horizon_s);
          h.error_j.push_back(miss);
          h.actual_j.push_back(actual);
          if (spread && *spread > 0.0 && actual > 0.0) {
            h.normalised.push_back(miss / (*spread * actual));
          }
        }
      }
    }
    if (progress) progress(l + 1, logs.size());
  }
  return out;
}

namespace {

double rmse(const std::vector<double>& errors) {
  double sum = 0.0;
  for (double e : errors) sum += e * e;
  return errors.empty() ? std::nan("") : std::sqrt(sum / static_cast<double>(errors.size()));
}

// Bias and RMSE of `errors` (non-empty), and the RMSE over the mean of `actual`.
void error_figures(const std::vector<double>& errors, const std::vector<double>& actual,
                   double& bias, double& root_mean_square, double& relative) {
  double sum = 0.0, drawn = 0.0;
  for (std::size_t i = 0; i < errors.size(); ++i) {
    sum += errors[i];
    drawn += actual[i];
  }
  const auto n = static_cast<double>(errors.size());
  bias = sum / n;
  root_mean_square = rmse(errors);
  relative = drawn > 0.0 ? root_mean_square / (drawn / n) : std::nan("");
}

const ForecasterEvaluation* named(const std::vector<ForecasterEvaluation>& all,
                                  std::string_view name) {
  for (const ForecasterEvaluation& e : all) {
    if (e.forecaster == name) return &e;
  }
  return nullptr;
}

std::optional<forecast::ReliableHorizon> reliable(const ForecasterEvaluation& e, double coverage) {
  std::vector<forecast::HorizonErrors> errors;
  for (const HorizonEvaluation& h : e.horizons) {
    if (h.normalised.empty()) continue;
    errors.push_back({h.horizon_s, h.normalised, 1.0});  // already in units of sigma_E(t)
  }
  if (errors.empty()) return std::nullopt;
  return forecast::reliable_horizon(errors, coverage);
}

}  // namespace

std::vector<ForecasterFigures> summarise(const std::vector<ForecasterEvaluation>& evaluations) {
  const ForecasterEvaluation* persistence = named(evaluations, "persistence");
  const ForecasterEvaluation* physics = named(evaluations, "physics");
  const auto skill = [](double own, const ForecasterEvaluation* other, std::size_t h) {
    if (other == nullptr) return std::nan("");
    return 1.0 - own / rmse(other->horizons[h].error_j);
  };
  std::vector<ForecasterFigures> out;
  for (const ForecasterEvaluation& e : evaluations) {
    ForecasterFigures f;
    f.forecaster = e.forecaster;
    for (std::size_t k = 0; k < e.horizons.size(); ++k) {
      const HorizonEvaluation& h = e.horizons[k];
      HorizonFigures g;
      g.horizon_s = h.horizon_s;
      g.samples = static_cast<long>(h.error_j.size());
      if (!h.error_j.empty()) {
        error_figures(h.error_j, h.actual_j, g.bias_j, g.rmse_j, g.relative_rmse);
        g.band_low_j = forecast::quantile(h.error_j, 0.025);
        g.band_high_j = forecast::quantile(h.error_j, 0.975);
      }
      const auto band = [&h](double coverage) {
        if (h.normalised.empty()) return std::nan("");
        return std::max(forecast::quantile(h.normalised, 0.5 + 0.5 * coverage),
                        -forecast::quantile(h.normalised, 0.5 - 0.5 * coverage));
      };
      g.sigma_band_95 = band(0.95);
      g.sigma_band_50 = band(0.50);
      g.skill_vs_persistence = skill(g.rmse_j, persistence, k);
      g.skill_vs_physics = skill(g.rmse_j, physics, k);
      f.horizons.push_back(g);
    }
    f.reliable_95 = reliable(e, 0.95);
    f.reliable_50 = reliable(e, 0.50);
    f.legs = static_cast<long>(e.leg_error_j.size());
    if (f.legs > 0) {
      error_figures(e.leg_error_j, e.leg_actual_j, f.leg_bias_j, f.leg_rmse_j, f.leg_relative_rmse);
    }
    f.cpu_us_per_step =
        e.forecast_steps > 0 ? 1e6 * e.forecast_cpu_s / static_cast<double>(e.forecast_steps) : 0.0;
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace waverley::agent
