#include "waverley/agent/supervisor.hpp"

#include "waverley/protocol/invalid.hpp"

#include "waverley/core/enum_names.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace waverley::agent {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool valid_leg(const LegBelief& leg) {
  return std::isfinite(leg.mean_j) && leg.mean_j >= 0.0 && std::isfinite(leg.std_j) &&
         leg.std_j >= 0.0;
}

bool below(double survival, double threshold) { return threshold >= 0.0 && survival < threshold; }

double mean_of(const std::vector<double>& x) {
  return x.empty() ? 0.0 : std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
}

constexpr core::EnumName<SupervisorMode> kSupervisorModeNames[] = {
    {SupervisorMode::kFollowingPlan, "following_plan"},
    {SupervisorMode::kHoldingForReplan, "holding_for_replan"},
    {SupervisorMode::kReturningHome, "returning_home"},
    {SupervisorMode::kEmergency, "emergency"},
    {SupervisorMode::kDone, "done"},
};

constexpr core::EnumName<Recourse> kRecourseNames[] = {
    {Recourse::kContinue, "continue"},   {Recourse::kTaskSkip, "task_skip"},
    {Recourse::kReplan, "replan"},       {Recourse::kReturnHome, "return_home"},
    {Recourse::kEmergency, "emergency"},
};

constexpr core::EnumName<ReturnReason> kReturnReasonNames[] = {
    {ReturnReason::kNone, "none"},
    {ReturnReason::kBattery, "battery"},
    {ReturnReason::kSafeReturn, "safe_return"},
    {ReturnReason::kLowVoltage, "low_voltage"},
};

}  // namespace

bool SupervisorPlan::IsValid(std::string* error) const {
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (!valid_leg(tasks[i].leg)) {
      return invalid(error, "tasks[" + std::to_string(i) + "].leg: mean and std must be >= 0");
    }
    if (!std::isfinite(tasks[i].reward)) {
      return invalid(error, "tasks[" + std::to_string(i) + "].reward must be finite");
    }
  }
  if (!valid_leg(home_leg)) return invalid(error, "home_leg: mean and std must be >= 0");
  if (!(std::isfinite(battery.mean) && battery.mean > 0.0 && std::isfinite(battery.std) &&
        battery.std >= 0.0)) {
    return invalid(error, "battery: mean must be > 0 and std >= 0");
  }
  if (!worlds.empty() && worlds.leg_j.size() != tasks.size() + 1) {
    return invalid(error, "worlds: expected one leg per task and the leg home");
  }
  return true;
}

bool SupervisorOptions::IsValid(std::string* error) const {
  for (double d :
       {delta_b, delta_p, delta_t, delta_r, delta_p_en_route, forecast_delta_b.value_or(0.0),
        forecast_delta_p.value_or(0.0), forecast_delta_t.value_or(0.0)}) {
    if (!std::isfinite(d) || d > 1.0) {
      return invalid(error, "thresholds must be finite and <= 1 (< 0 disables a check)");
    }
  }
  if (!std::isfinite(limit_voltage_v)) return invalid(error, "limit_voltage_v must be finite");
  if (!std::isfinite(low_voltage_v)) {
    return invalid(error, "low_voltage_v must be finite (<= 0 disables)");
  }
  if (low_voltage_v > 0.0 && limit_voltage_v > 0.0 && low_voltage_v <= limit_voltage_v) {
    // ArduPilot refuses to arm likewise: the low level would never act before V_lim.
    return invalid(error, "low_voltage_v must be > limit_voltage_v (when both are enabled)");
  }
  if (!(std::isfinite(low_voltage_timer_s) && low_voltage_timer_s >= 0.0)) {
    return invalid(error, "low_voltage_timer_s must be finite and >= 0");
  }
  if (!(std::isfinite(spare_legs) && spare_legs >= 0.0) || !std::isfinite(delta_spare) ||
      delta_spare > 1.0) {
    return invalid(error, "spare_legs must be >= 0 and delta_spare <= 1 (< 0 disables)");
  }
  if (!(std::isfinite(budget_tolerance) && budget_tolerance >= 0.0)) {
    return invalid(error, "budget_tolerance must be finite and >= 0");
  }
  if (!(std::isfinite(belief_period_s) && belief_period_s > 0.0)) {
    return invalid(error, "belief_period_s must be finite and > 0");
  }
  return belief.IsValid(error);
}

constexpr const auto& enum_names(SupervisorMode) { return kSupervisorModeNames; }
const char* to_string(SupervisorMode mode) { return core::name_of(mode).data(); }

constexpr const auto& enum_names(Recourse) { return kRecourseNames; }
const char* to_string(Recourse recourse) { return core::name_of(recourse).data(); }

constexpr const auto& enum_names(ReturnReason) { return kReturnReasonNames; }
const char* to_string(ReturnReason reason) { return core::name_of(reason).data(); }

const char* to_string(ReplanReason reason) { return core::name_of(reason).data(); }

Supervisor::Supervisor(SupervisorPlan plan, SupervisorOptions options)
    : options_(options), belief_(options.belief) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("supervisor options: " + error);
  load(std::move(plan));
}

void Supervisor::load(SupervisorPlan plan) {
  std::string error;
  if (!plan.IsValid(&error)) throw std::invalid_argument("supervisor plan: " + error);
  plan_ = std::move(plan);
  current_ = 0;
  leg_as_planned_ = true;
  at_boundary_ = false;
  leg_started_s_.reset();
  next_belief_s_ = -std::numeric_limits<double>::infinity();
  if (belief_checks()) belief_.set_route(belief_route());

  // Scenario survivals only when every leg has samples of one common length.
  const std::size_t ns = plan_.home_leg.scenarios_j.size();
  scenarios_ = options_.use_scenarios && ns > 0;
  for (const SupervisedTask& t : plan_.tasks) {
    if (t.leg.scenarios_j.size() != ns) scenarios_ = false;
  }
  leg_scenarios_.clear();
  plan_scenarios_ = EmpiricalSurvival();
  if (!scenarios_) return;
  std::vector<double> sums(ns, 0.0);
  auto add_leg = [&](const LegBelief& leg) {
    std::vector<double> samples(leg.scenarios_j.begin(), leg.scenarios_j.end());
    for (std::size_t s = 0; s < ns; ++s) sums[s] += samples[s];
    leg_scenarios_.emplace_back(std::move(samples));
  };
  for (const SupervisedTask& t : plan_.tasks) add_leg(t.leg);
  add_leg(plan_.home_leg);
  plan_scenarios_ = EmpiricalSurvival(std::move(sums));
}

BeliefRoute Supervisor::belief_route() const {
  BeliefRoute r;
  const protocol::RouteWorlds& w = plan_.worlds;
  if (!w.empty()) {
    r.worlds = w.index;
    for (std::size_t i = 0; i < w.size(); ++i) {
      r.wind.emplace_back(w.wind_east_mps[i], w.wind_north_mps[i]);
    }
    for (std::size_t k = 0; k < w.leg_j.size(); ++k) {
      r.legs.push_back({w.leg_j[k], w.home_j[k], 0.0, w.leg_s[k]});
    }
    return r;
  }
  // A Gaussian plan: one world of the legs' means, each leg's own spread as its noise. Home
  // from a leg's start is not known: the rest of the route is an upper bound of it.
  r.worlds = {-1};
  std::vector<const LegBelief*> legs;
  for (const SupervisedTask& t : plan_.tasks) legs.push_back(&t.leg);
  legs.push_back(&plan_.home_leg);
  double rest = 0.0;
  std::vector<double> home(legs.size());
  for (std::size_t k = legs.size(); k-- > 0;) home[k] = rest += legs[k]->mean_j;
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const double mean = legs[k]->mean_j;
    r.legs.push_back({{mean}, {home[k]}, mean > 0.0 ? legs[k]->std_j / mean : 0.0, {}});
  }
  return r;
}

const SupervisedTask* Supervisor::current_task() const {
  return on_home_leg() ? nullptr : &plan_.tasks[current_];
}

const LegBelief& Supervisor::current_leg() const {
  return on_home_leg() ? plan_.home_leg : plan_.tasks[current_].leg;
}

double Supervisor::battery_survival(double e_b) const {
  return gaussian_survival(plan_.battery, e_b);
}

double Supervisor::plan_survival(double e_p) const {
  if (scenarios_) return plan_scenarios_(e_p);
  double mean = plan_.home_leg.mean_j;
  double var = plan_.home_leg.std_j * plan_.home_leg.std_j;
  for (const SupervisedTask& t : plan_.tasks) {
    mean += t.leg.mean_j;
    var += t.leg.std_j * t.leg.std_j;
  }
  return gaussian_survival({mean, std::sqrt(var)}, e_p);
}

double Supervisor::task_survival(double e_t) const {
  if (mode_ == SupervisorMode::kReturningHome || mode_ == SupervisorMode::kEmergency ||
      mode_ == SupervisorMode::kDone) {
    return kNaN;
  }
  if (scenarios_) return leg_scenarios_[current_](e_t);
  const LegBelief& leg = current_leg();
  return gaussian_survival({leg.mean_j, leg.std_j}, e_t);
}

void Supervisor::decide(SupervisorDecision& d, SupervisorMode mode, Recourse recourse) {
  mode_ = mode;
  d.recourse = recourse;
  d.mode = mode;
}

SupervisorDecision Supervisor::tick(const SupervisorInput& in) {
  SupervisorDecision d;
  d.mode = mode_;
  // 1. Voltage: never paused, latched.
  if (mode_ == SupervisorMode::kEmergency) return d;
  if (options_.limit_voltage_v > 0.0 && in.voltage_v < options_.limit_voltage_v) {
    decide(d, SupervisorMode::kEmergency, Recourse::kEmergency);
    return d;
  }
  // 1b. Low voltage: like V_lim never paused (a replan hold draws little but does not charge),
  // but only once V_m has stayed below V_low for the timer, so that load sag does not trigger it.
  if (options_.low_voltage_v > 0.0 && in.voltage_v < options_.low_voltage_v) {
    if (!low_voltage_since_s_) low_voltage_since_s_ = in.time_s;
    d.low_voltage_s = in.time_s - *low_voltage_since_s_;
  } else {
    low_voltage_since_s_.reset();  // a recovery restarts the timer
  }
  const bool may_go_home =
      mode_ == SupervisorMode::kFollowingPlan || mode_ == SupervisorMode::kHoldingForReplan;
  if (may_go_home && low_voltage_since_s_ && d.low_voltage_s >= options_.low_voltage_timer_s) {
    if (belief_checks()) belief_goes_home();
    decide(d, SupervisorMode::kReturningHome, Recourse::kReturnHome);
    d.return_reason = ReturnReason::kLowVoltage;
    return d;
  }
  last_input_ = in;
  if (!leg_started_s_) leg_started_s_ = in.time_s;
  if (belief_checks() && mode_ != SupervisorMode::kDone) {
    update_belief(in);
    d.belief = belief_summary_;
  }
  // Holding for a replan (checks paused), already going home, or done.
  if (mode_ != SupervisorMode::kFollowingPlan) return d;
  if (belief_checks()) {
    belief_checks(in, d);
  } else {
    paper_checks(in, d);
  }
  return d;
}

template <typename Cost>
void Supervisor::run_task_skip(const SupervisorInput& in, double e_t, Cost cost,
                               SupervisorDecision& d) {
  TaskSkipInput skip;
  skip.task_energy_j = e_t;
  skip.distance_remaining_m = in.distance_remaining_m;
  skip.trajectory_length_m = in.trajectory_length_m;
  skip.current_reward = plan_.tasks[current_].reward;
  for (std::size_t i = current_ + 1; i < plan_.tasks.size(); ++i) {
    skip.remaining.push_back({cost(i), plan_.tasks[i].reward});
  }
  d.skip = task_skip(skip);
  if (d.skip->skip) {
    d.recourse = Recourse::kTaskSkip;
    d.skipped_task = plan_.tasks[current_].id;
    record_.skipped.push_back(d.skipped_task);
    ++current_;
    leg_started_s_.reset();
    leg_as_planned_ = false;  // the next leg starts where this one was given up
    next_belief_s_ = -std::numeric_limits<double>::infinity();
  }
}

void Supervisor::paper_checks(const SupervisorInput& in, SupervisorDecision& d) {
  d.s_b = battery_survival(in.battery_energy_j);
  d.s_p = plan_survival(in.plan_energy_j);
  d.s_t = task_survival(in.task_energy_j);
  const bool forecast = std::isfinite(in.forecast_energy_j);
  const double ahead = forecast ? std::max(0.0, in.forecast_energy_j) : 0.0;
  if (forecast) {
    d.s_b_forecast = battery_survival(in.battery_energy_j + ahead);
    d.s_p_forecast = plan_survival(in.plan_energy_j + ahead);
    d.s_t_forecast = task_survival(in.task_energy_j + ahead);
  }
  // Which check fires at a level: the measured one, else its forecast twin.
  const auto fires = [&](double measured, double forecast_survival, double delta,
                         double forecast_delta) {
    if (below(measured, delta)) return true;
    if (forecast && below(forecast_survival, forecast_delta)) {
      d.forecast_triggered = true;
      return true;
    }
    return false;
  };
  // 2. Battery.
  if (fires(d.s_b, d.s_b_forecast, options_.delta_b,
            options_.forecast_delta_b.value_or(options_.delta_b))) {
    decide(d, SupervisorMode::kReturningHome, Recourse::kReturnHome);
    d.return_reason = ReturnReason::kBattery;
    return;
  }
  // Nothing left to replan or skip on the leg home; nothing being flown under operator hold.
  if (on_home_leg() || operator_hold_) return;
  // 3. Plan.
  if (fires(d.s_p, d.s_p_forecast, options_.delta_p,
            options_.forecast_delta_p.value_or(options_.delta_p))) {
    decide(d, SupervisorMode::kHoldingForReplan, Recourse::kReplan);
    return;
  }
  // 4. Task: Alg. 1 decides, on the energy the check fired on.
  if (fires(d.s_t, d.s_t_forecast, options_.delta_t, options_.forecast_delta_t.value_or(-1.0))) {
    run_task_skip(
        in, in.task_energy_j + (d.forecast_triggered ? ahead : 0.0),
        [&](std::size_t i) { return plan_.tasks[i].leg.mean_j; }, d);
  }
}

BeliefQuery Supervisor::belief_query(const SupervisorInput& in, double ahead_j) const {
  BeliefQuery q;
  // Going home, the belief's route is the one leg home (belief_goes_home).
  q.leg = mode_ == SupervisorMode::kReturningHome ? 0 : current_;
  q.leg_fraction =
      in.trajectory_length_m > 0.0
          ? std::clamp(1.0 - in.distance_remaining_m / in.trajectory_length_m, 0.0, 1.0)
          : 1.0;
  q.leg_energy_j = in.task_energy_j + ahead_j;
  // The battery's usable energy left; without an estimate, the plan's H_b less what was used.
  q.usable_j = std::isfinite(in.usable_j) ? in.usable_j : plan_.battery.mean - in.battery_energy_j;
  q.usable_j -= ahead_j;
  q.usable_std_j = std::isfinite(in.usable_std_j) ? in.usable_std_j : plan_.battery.std;
  q.home_extra_j = in.home_weather_extra_j;
  if (in.leg_weather_extra_j.size() == belief_.route().legs.size()) {
    q.leg_extra_j = in.leg_weather_extra_j;
  }
  return q;
}

void Supervisor::update_belief(const SupervisorInput& in) {
  if (in.mean_wind_mps) belief_.observe_wind(*in.mean_wind_mps);
  if (belief_summary_ && in.time_s < next_belief_s_) return;
  next_belief_s_ = in.time_s + options_.belief_period_s;
  const BeliefQuery q = belief_query(in, 0.0);
  belief_summary_ = belief_.evaluate(q);
  // S_t on the same cadence: a mixture per tick was most of a flight's cost.
  belief_s_t_ = on_home_leg() ? kNaN : belief_.leg_survival(q, in.task_energy_j);
}

void Supervisor::belief_checks(const SupervisorInput& in, SupervisorDecision& d) {
  const BeliefSummary& b = *belief_summary_;
  const BeliefQuery q = belief_query(in, 0.0);
  d.s_b = b.p_home;
  d.s_p = b.p_fit;
  d.s_t = belief_s_t_;
  const bool forecast = std::isfinite(in.forecast_energy_j);
  const double ahead_j = forecast ? std::max(0.0, in.forecast_energy_j) : 0.0;
  if (forecast) {
    const BeliefSummary ahead = belief_.evaluate(belief_query(in, ahead_j));
    d.s_b_forecast = ahead.p_home;
    d.s_p_forecast = ahead.p_fit;
    if (!on_home_leg()) d.s_t_forecast = belief_.leg_survival(q, in.task_energy_j + ahead_j);
  }
  const auto fires = [&](double measured, double forecast_value, double delta,
                         double forecast_delta) {
    if (below(measured, delta)) return true;
    if (forecast && below(forecast_value, forecast_delta)) {
      d.forecast_triggered = true;
      return true;
    }
    return false;
  };
  // 2. The point of safe return.
  if (fires(b.p_home, d.s_b_forecast, options_.delta_r,
            options_.forecast_delta_b.value_or(options_.delta_r))) {
    belief_goes_home();
    decide(d, SupervisorMode::kReturningHome, Recourse::kReturnHome);
    d.return_reason = ReturnReason::kSafeReturn;
    return;
  }
  if (on_home_leg() || operator_hold_) return;
  // 3. The plan: does the rest of the route fit the usable energy, and the budget? Asked at a
  // task boundary, where a leg's whole energy is known and the shore has the task's row; on the
  // way only when it is urgent (a replan made on half a leg's news takes more than it needs to).
  const bool boundary = std::exchange(at_boundary_, false);
  const double delta_p = boundary           ? options_.delta_p
                         : in.weather_known ? std::min(options_.delta_p, options_.delta_p_en_route)
                                            : -1.0;
  if (fires(b.p_fit, d.s_p_forecast, delta_p,
            std::min(delta_p, options_.forecast_delta_p.value_or(delta_p)))) {
    decide(d, SupervisorMode::kHoldingForReplan, Recourse::kReplan);
    d.replan_reason = ReplanReason::kUsable;
    return;
  }
  if (boundary && options_.delta_p >= 0.0 && std::isfinite(plan_.budget_j) &&
      in.plan_energy_j + b.remaining_mean_j > (1.0 + options_.budget_tolerance) * plan_.budget_j) {
    decide(d, SupervisorMode::kHoldingForReplan, Recourse::kReplan);
    d.replan_reason = ReplanReason::kBudget;
    return;
  }
  // 3b. Energy to spare, once per task boundary.
  if (boundary && in.shore_in_range && spare(in, b)) {
    decide(d, SupervisorMode::kHoldingForReplan, Recourse::kReplan);
    d.replan_reason = ReplanReason::kSpare;
    return;
  }
  // 4. The task, on the belief's leg: Alg. 1 decides, on the energy the check fired on.
  if (fires(d.s_t, d.s_t_forecast, options_.delta_t, options_.forecast_delta_t.value_or(-1.0))) {
    run_task_skip(
        in, in.task_energy_j + (d.forecast_triggered ? ahead_j : 0.0),
        [&](std::size_t i) { return belief_.expected_leg_j(q, static_cast<int>(i)); }, d);
  }
}

bool Supervisor::spare(const SupervisorInput& in, const BeliefSummary& b) const {
  // Off with the plan check (delta_p < 0: no replans at all).
  if (options_.delta_p < 0.0 || options_.delta_spare < 0.0 || b.p_fit < options_.delta_spare) {
    return false;
  }
  const int legs = static_cast<int>(plan_.tasks.size()) + 1;
  double mean_leg = plan_.home_leg.mean_j;
  for (const SupervisedTask& t : plan_.tasks) mean_leg += t.leg.mean_j;
  mean_leg /= legs;
  const double usable =
      std::isfinite(in.usable_j) ? in.usable_j : plan_.battery.mean - in.battery_energy_j;
  double left = usable - b.remaining_p95_j;
  if (std::isfinite(plan_.budget_j)) {
    left = std::min(left, plan_.budget_j - in.plan_energy_j - b.remaining_mean_j);
  }
  return left > options_.spare_legs * mean_leg;
}

void Supervisor::belief_goes_home() {
  if (!last_input_) return;
  const BeliefQuery q = belief_query(*last_input_, 0.0);
  if (q.leg >= static_cast<int>(belief_.route().legs.size())) return;
  BeliefRoute home;
  home.worlds = belief_.route().worlds;
  home.wind = belief_.route().wind;
  const std::vector<double> from_here = belief_.home_from_here(q);
  home.legs.push_back({from_here,
                       from_here,
                       belief_.route().legs[static_cast<std::size_t>(q.leg)].relative_std,
                       {}});
  belief_.set_route(std::move(home));
  belief_summary_.reset();
  leg_started_s_.reset();
  next_belief_s_ = -std::numeric_limits<double>::infinity();
}

Supervisor::ShortenedRoute Supervisor::shorten_route() {
  ShortenedRoute out;
  std::vector<std::string>& dropped = out.dropped;
  if (!belief_checks() || !last_input_ || on_home_leg()) return out;
  const BeliefQuery q = belief_query(*last_input_, 0.0);
  const int legs = static_cast<int>(plan_.tasks.size()) + 1;
  // The last task after which going home still fits (home from the start of the leg after it).
  int keep = 0;
  for (int home_after = legs - 2; home_after > current_; --home_after) {
    out.p_fit = belief_.p_fit_home_after(q, home_after);
    if (out.p_fit >= options_.delta_p) {
      keep = home_after;
      break;
    }
  }
  if (keep == 0) return out;
  for (int k = keep; k < legs - 1; ++k)
    dropped.push_back(plan_.tasks[static_cast<std::size_t>(k)].id);
  // The leg home now leaves from the last task kept.
  protocol::RouteWorlds& w = plan_.worlds;
  const std::size_t k = static_cast<std::size_t>(keep);
  plan_.tasks.resize(k);
  if (!w.empty()) {
    const std::vector<double> home = w.home_j[k];
    w.leg_j.resize(k + 1);
    w.leg_s.resize(k + 1);
    w.home_j.resize(k + 1);
    w.leg_j[k] = home;
    w.home_j[k] = home;
    w.leg_s[k].assign(home.size(), 0.0);  // not known
    plan_.home_leg.mean_j = mean_of(home);
  }
  plan_.home_leg.scenarios_j.clear();
  for (SupervisedTask& t : plan_.tasks) t.leg.scenarios_j.clear();
  scenarios_ = false;
  BeliefRoute shortened = belief_.route();
  const BeliefLeg home_leg{
      shortened.legs[k].home_j, shortened.legs[k].home_j, shortened.legs[k].relative_std, {}};
  shortened.legs.resize(k);
  shortened.legs.push_back(home_leg);
  belief_.set_route(std::move(shortened));
  mode_ = SupervisorMode::kFollowingPlan;
  next_belief_s_ = -std::numeric_limits<double>::infinity();
  return out;
}

std::optional<protocol::VehicleBelief> Supervisor::belief_report() const {
  if (!belief_checks() || !last_input_) return std::nullopt;
  return belief_.report(belief_query(*last_input_, 0.0));
}

std::vector<EnergyAhead> Supervisor::belief_energy_ahead(const std::vector<double>& h) const {
  if (!belief_checks() || !last_input_) return {};
  BeliefQuery q = belief_query(*last_input_, 0.0);
  q.leg_seconds = last_input_->time_s - leg_started_s_.value_or(last_input_->time_s);
  return belief_.energy_ahead(q, h);
}

std::vector<double> Supervisor::belief_quantiles(const std::vector<double>& p) const {
  if (!belief_checks() || !last_input_) return {};
  return belief_.quantiles(belief_query(*last_input_, 0.0), p);
}

void Supervisor::leg_completed(double task_energy_j) {
  if (mode_ == SupervisorMode::kEmergency || mode_ == SupervisorMode::kDone) return;
  if (mode_ == SupervisorMode::kReturningHome || on_home_leg()) {
    mode_ = SupervisorMode::kDone;
    return;
  }
  if (belief_checks() && leg_as_planned_ && !operator_hold_) {
    // Measured against the whole leg in the weather the vehicle found (none within the worlds').
    double extra = 0.0;
    if (last_input_) {
      const std::vector<double>& whole = last_input_->whole_leg_weather_extra_j;
      const auto leg = static_cast<std::size_t>(current_);
      if (whole.size() == belief_.route().legs.size() && leg < whole.size()) extra = whole[leg];
    }
    belief_.leg_completed(current_, task_energy_j, extra);
  }
  record_.completed.push_back(plan_.tasks[current_].id);
  record_.completed_energy_j.push_back(task_energy_j);
  ++current_;
  leg_as_planned_ = true;
  at_boundary_ = !on_home_leg();
  leg_started_s_.reset();
  next_belief_s_ = -std::numeric_limits<double>::infinity();
}

void Supervisor::replan_received(SupervisorPlan plan) {
  if (mode_ == SupervisorMode::kEmergency || mode_ == SupervisorMode::kDone) return;
  load(std::move(plan));
  mode_ = SupervisorMode::kFollowingPlan;
}

void Supervisor::replan_failed() {
  if (mode_ != SupervisorMode::kHoldingForReplan) return;
  if (belief_checks()) belief_goes_home();
  mode_ = SupervisorMode::kReturningHome;
}

void Supervisor::replan_declined() {
  if (mode_ == SupervisorMode::kHoldingForReplan) mode_ = SupervisorMode::kFollowingPlan;
}

void Supervisor::return_home() {
  if (mode_ == SupervisorMode::kFollowingPlan || mode_ == SupervisorMode::kHoldingForReplan) {
    if (belief_checks()) belief_goes_home();
    mode_ = SupervisorMode::kReturningHome;
  }
  operator_hold_ = false;
}

}  // namespace waverley::agent
