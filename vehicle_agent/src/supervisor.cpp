#include "waverley/agent/supervisor.hpp"

#include "waverley/protocol/invalid.hpp"

#include "waverley/core/enum_names.hpp"

#include <cmath>
#include <limits>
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
  return true;
}

bool SupervisorOptions::IsValid(std::string* error) const {
  for (double d : {delta_b, delta_p, delta_t, forecast_delta_b.value_or(0.0),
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
  return true;
}

constexpr const auto& enum_names(SupervisorMode) { return kSupervisorModeNames; }
const char* to_string(SupervisorMode mode) { return core::name_of(mode).data(); }

constexpr const auto& enum_names(Recourse) { return kRecourseNames; }
const char* to_string(Recourse recourse) { return core::name_of(recourse).data(); }

constexpr const auto& enum_names(ReturnReason) { return kReturnReasonNames; }
const char* to_string(ReturnReason reason) { return core::name_of(reason).data(); }

Supervisor::Supervisor(SupervisorPlan plan, SupervisorOptions options) : options_(options) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("supervisor options: " + error);
  load(std::move(plan));
}

void Supervisor::load(SupervisorPlan plan) {
  std::string error;
  if (!plan.IsValid(&error)) throw std::invalid_argument("supervisor plan: " + error);
  plan_ = std::move(plan);
  current_ = 0;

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

SupervisorDecision Supervisor::tick(const SupervisorInput& in) {
  SupervisorDecision d;
  // 1. Voltage: never paused, latched.
  if (mode_ == SupervisorMode::kEmergency) {
    d.mode = mode_;
    return d;
  }
  if (options_.limit_voltage_v > 0.0 && in.voltage_v < options_.limit_voltage_v) {
    mode_ = SupervisorMode::kEmergency;
    d.recourse = Recourse::kEmergency;
    d.mode = mode_;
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
    mode_ = SupervisorMode::kReturningHome;
    d.recourse = Recourse::kReturnHome;
    d.return_reason = ReturnReason::kLowVoltage;
    d.mode = mode_;
    return d;
  }
  if (mode_ != SupervisorMode::kFollowingPlan) {
    // Holding for a replan (checks paused), already going home, or done.
    d.mode = mode_;
    return d;
  }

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
  d.mode = mode_;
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
    mode_ = SupervisorMode::kReturningHome;
    d.recourse = Recourse::kReturnHome;
    d.return_reason = ReturnReason::kBattery;
    d.mode = mode_;
    return d;
  }
  // Nothing left to replan or skip on the leg home; nothing being flown under operator hold.
  if (on_home_leg() || operator_hold_) return d;
  // 3. Plan.
  if (fires(d.s_p, d.s_p_forecast, options_.delta_p,
            options_.forecast_delta_p.value_or(options_.delta_p))) {
    mode_ = SupervisorMode::kHoldingForReplan;
    d.recourse = Recourse::kReplan;
    d.mode = mode_;
    return d;
  }
  // 4. Task: Alg. 1 decides, on the energy the check fired on.
  if (fires(d.s_t, d.s_t_forecast, options_.delta_t, options_.forecast_delta_t.value_or(-1.0))) {
    TaskSkipInput skip;
    skip.task_energy_j = in.task_energy_j + (d.forecast_triggered ? ahead : 0.0);
    skip.distance_remaining_m = in.distance_remaining_m;
    skip.trajectory_length_m = in.trajectory_length_m;
    skip.current_reward = plan_.tasks[current_].reward;
    for (std::size_t i = current_ + 1; i < plan_.tasks.size(); ++i) {
      skip.remaining.push_back({plan_.tasks[i].leg.mean_j, plan_.tasks[i].reward});
    }
    d.skip = task_skip(skip);
    if (d.skip->skip) {
      d.recourse = Recourse::kTaskSkip;
      d.skipped_task = plan_.tasks[current_].id;
      record_.skipped.push_back(d.skipped_task);
      ++current_;
    }
  }
  // 5. Continue.
  return d;
}

void Supervisor::leg_completed(double task_energy_j) {
  if (mode_ == SupervisorMode::kEmergency || mode_ == SupervisorMode::kDone) return;
  if (mode_ == SupervisorMode::kReturningHome || on_home_leg()) {
    mode_ = SupervisorMode::kDone;
    return;
  }
  record_.completed.push_back(plan_.tasks[current_].id);
  record_.completed_energy_j.push_back(task_energy_j);
  ++current_;
}

void Supervisor::replan_received(SupervisorPlan plan) {
  if (mode_ == SupervisorMode::kEmergency || mode_ == SupervisorMode::kDone) return;
  load(std::move(plan));
  mode_ = SupervisorMode::kFollowingPlan;
}

void Supervisor::replan_failed() {
  if (mode_ == SupervisorMode::kHoldingForReplan) mode_ = SupervisorMode::kReturningHome;
}

void Supervisor::return_home() {
  if (mode_ == SupervisorMode::kFollowingPlan || mode_ == SupervisorMode::kHoldingForReplan) {
    mode_ = SupervisorMode::kReturningHome;
  }
  operator_hold_ = false;
}

}  // namespace waverley::agent
