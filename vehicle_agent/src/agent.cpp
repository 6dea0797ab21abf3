#include "waverley/agent/agent.hpp"

#include "waverley/agent/operator_commands.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace waverley::agent {
namespace {

using energy::AllocationMode;
using protocol::EventKind;

SupervisorOptions supervisor_options(const OnboardPlan& plan, const AgentOptions& o) {
  SupervisorOptions s;
  s.checks = o.checks.value_or(plan.checks);
  s.delta_b = o.delta_b.value_or(plan.delta_b);
  s.delta_p = o.delta_p.value_or(plan.delta_p);
  s.delta_t = o.delta_t.value_or(plan.delta_t);
  s.delta_r = o.delta_r.value_or(plan.delta_r);
  s.limit_voltage_v = o.limit_voltage_v.value_or(plan.limit_voltage_v);
  s.low_voltage_v = o.low_voltage_v.value_or(s.low_voltage_v);
  s.low_voltage_timer_s = o.low_voltage_timer_s.value_or(s.low_voltage_timer_s);
  s.use_scenarios = o.use_scenarios.value_or(s.use_scenarios);
  s.forecast_delta_b = o.forecast_delta_b;
  s.forecast_delta_p = o.forecast_delta_p;
  s.forecast_delta_t = o.forecast_delta_t;
  return s;
}

ReplanClientOptions replan_options(const AgentOptions& o) {
  return {o.replan_timeout_s, o.replan_backoff_initial_s, o.replan_backoff_max_s};
}

ReportOptions report_options(const AgentOptions& o) {
  return {o.telemetry_period_s, o.log_period_s, o.telemetry_epoch_s};
}

constexpr double kNever = std::numeric_limits<double>::infinity();

// The vessel flown at the speed the plan was made for.
std::vector<std::string> task_ids(const OnboardPlan& plan) {
  std::vector<std::string> ids;
  for (const OnboardTask& t : plan.tasks) ids.push_back(t.id);
  return ids;
}

}  // namespace

bool AgentOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(rate_hz) && rate_hz >= 0.0 && rate_hz <= 1000.0)) {
    return invalid(error, "rate_hz must be in [0, 1000] (0: the vessel's rate)");
  }
  if (!(std::isfinite(telemetry_period_s) && telemetry_period_s > 0.0)) {
    return invalid(error, "telemetry_period_s must be > 0");
  }
  if (!(std::isfinite(log_period_s) && log_period_s >= 0.0)) {
    return invalid(error, "log_period_s must be >= 0");
  }
  if (!std::isfinite(shore_range_m)) return invalid(error, "shore_range_m must be finite");
  if (!shore_station_m.allFinite()) return invalid(error, "shore_station_m must be finite");
  if (!(std::isfinite(replan_timeout_s) && replan_timeout_s > 0.0)) {
    return invalid(error, "replan_timeout_s must be > 0");
  }
  if (!(replan_backoff_initial_s > 0.0 && replan_backoff_max_s >= replan_backoff_initial_s &&
        std::isfinite(replan_backoff_max_s))) {
    return invalid(error, "replan back-off: 0 < replan_backoff_initial_s <= replan_backoff_max_s");
  }
  for (const auto& d : {delta_b, delta_p, delta_t, delta_r}) {
    if (d && !(std::isfinite(*d) && *d <= 1.0)) {
      return invalid(error,
                     "delta_b, delta_p, delta_t, delta_r must be <= 1 (< 0 disables the check)");
    }
  }
  for (const auto& d : {forecast_delta_b, forecast_delta_p, forecast_delta_t}) {
    if (d && !(std::isfinite(*d) && *d <= 1.0)) {
      return invalid(error, "forecast thresholds must be <= 1 (< 0 disables the check)");
    }
  }
  if (!(std::isfinite(forecast_horizon_s) && forecast_horizon_s > 0.0)) {
    return invalid(error, "forecast_horizon_s must be > 0");
  }
  if (!(std::isfinite(forecast_period_s) && forecast_period_s > 0.0)) {
    return invalid(error, "forecast_period_s must be > 0");
  }
  if (limit_voltage_v && !std::isfinite(*limit_voltage_v)) {
    return invalid(error, "limit_voltage_v must be finite");
  }
  if (low_voltage_v && !std::isfinite(*low_voltage_v)) {
    return invalid(error, "low_voltage_v must be finite (<= 0 disables)");
  }
  if (low_voltage_timer_s &&
      !(std::isfinite(*low_voltage_timer_s) && *low_voltage_timer_s >= 0.0)) {
    return invalid(error, "low_voltage_timer_s must be finite and >= 0");
  }
  if (!std::isfinite(telemetry_epoch_s)) return invalid(error, "telemetry_epoch_s must be finite");
  return true;
}

nlohmann::json AgentSummary::to_json() const {
  return {
      {"tasks_completed", tasks_completed},
      {"tasks_skipped", tasks_skipped},
      {"reward", reward},
      {"energy_planned_j", energy_planned_j},
      {"energy_used_j", energy_used_j},
      {"replans", replans},
      {"returned_home", returned_home},
      {"stranded", stranded},
      {"events", events},
      {"duration_s", duration_s},
      {"final_voltage_v", final_voltage_v},
      {"telemetry_samples", telemetry_samples},
      {"telemetry_backlog", telemetry_backlog},
      {"forecasts_resolved", forecasts_resolved},
      {"forecast_band_hit_rate", std::isfinite(forecast_band_hit_rate)
                                     ? nlohmann::json(forecast_band_hit_rate)
                                     : nlohmann::json(nullptr)},
      {"belief_calibration",
       {{"boundaries", belief.boundaries}, {"covered90", belief.covered90}, {"pit", belief.pit}}}};
}

Agent::Agent(const protocol::Vessel& vessel, const nlohmann::json& plan_document, VehicleIo& io,
             ShoreLink& link, AgentOptions options, AgentLog* log)
    : vessel_(vessel),
      options_(std::move(options)),
      io_(io),
      link_(link),
      rate_hz_(options_.rate_hz > 0.0 ? options_.rate_hz : vessel.control.rate_hz),
      dt_(1.0 / rate_hz_),
      plan_(parse_onboard_plan(plan_document)),
      energy_planned_j_(plan_.energy_mean_j),
      supervisor_(to_supervisor_plan(plan_), supervisor_options(plan_, options_)),
      battery_(energy::battery_model(vessel.battery), plan_.state_of_charge),
      weather_(at_plan_speed(vessel, plan_)),
      pilot_(at_plan_speed(vessel, plan_), options_.los_law),
      replan_(link, replan_options(options_), random_request_prefix()),
      reporter_(link, log, protocol::LocalFrame(plan_.home_geo), report_options(options_)) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("agent options: " + error);
  reporter_.log_plan(0.0, plan_document);
}

bool Agent::running() const {
  const Activity a = activity();
  return !stopped_ && a != Activity::kDone && a != Activity::kEmergency;
}

Eigen::Vector2d Agent::target() const {
  const Activity a = activity();
  if (a == Activity::kGoto) return goto_m_;
  const SupervisedTask* task = supervisor_.current_task();
  if (a == Activity::kReturningHome || task == nullptr) return plan_.home_m;
  return plan_.tasks[static_cast<std::size_t>(supervisor_.current_index())].position_m;
}

std::string Agent::current_task_id() const {
  const SupervisedTask* task = supervisor_.current_task();
  return task && supervisor_.mode() != SupervisorMode::kReturningHome ? task->id : "";
}

AgentStatus Agent::status(double t_s) const {
  return {t_s,
          activity(),
          current_task_id(),
          navigator_,
          monitor_,
          battery_,
          supervisor_,
          last_decision_,
          pilot_,
          banded_forecast_,
          battery_.usable_energy_j(vessel_.hotel.mean_w),
          battery_.usable_energy_std_j(vessel_.hotel.mean_w)};
}

void Agent::tick(double t_s) {
  if (!running()) return;
  t_ = t_s;
  const SensorFrame frame = io_.read(t_s);
  for (const PowerSample& p : frame.power) {
    monitor_.add_sample(p.t_s, p.voltage_v, p.current_a);
    battery_.add_sample(p.t_s, p.voltage_v, p.current_a);
  }
  navigator_.update(frame, t_s);
  if (const auto& wind = navigator_.wind(); wind && activity() != Activity::kStarting) {
    wind_sum_ += *wind * dt_;
    const double speed = wind->norm();
    wind_speed_sum_ += speed * dt_;
    wind_speed2_sum_ += speed * speed * dt_;
    wind_seconds_ += dt_;
  }
  if (activity() == Activity::kStarting) {
    if (navigator_.initialized()) start(t_s);
  } else {
    link_.set_position(position());
    apply_commands(t_s);
    if (forecaster_ != nullptr) forecast(t_s);
    supervise(t_s);
    if (activity() == Activity::kHoldingForReplan) poll_replan(t_s);
  }
  ThrustCommand thrust;
  if (activity() == Activity::kEmergency) {
    io_.write({AllocationMode::kAutopilot, {}, true});
  } else {
    thrust = command(advance(t_s));
    ActuatorCommand out;
    out.mode = thrust.mode;
    out.duty.assign(thrust.duty.data(), thrust.duty.data() + thrust.duty.size());
    const Activity a = activity();
    if (a == Activity::kStarting || a == Activity::kDone) {
      out.duty.assign(static_cast<std::size_t>(pilot_.thrusters()), 0.0);
    }
    io_.write(out);
  }
  last_command_ = thrust;
  report(t_s, thrust);
}

void Agent::set_forecaster(EnergyForecaster* forecaster) {
  forecaster_ = forecaster;
  if (forecaster_ != nullptr) forecaster_->reset();
  next_observation_s_ = next_forecast_s_ = t_;
  forecast_energy_j_ = std::numeric_limits<double>::quiet_NaN();
  transit_band_ = hold_band_ = ForecastBand();
  banded_forecast_.reset();
}

void Agent::forecast(double t_s) {
  constexpr double kSlack = 1e-9;  // float times
  if (t_s + kSlack >= next_observation_s_) {
    next_observation_s_ = t_s + forecaster_->step_s();
    ForecastObservation o;
    o.eta = navigator_.eta();
    o.nu = navigator_.nu();
    o.tau = last_command_.tau_achieved;
    o.duty =
        Eigen::Map<const Eigen::VectorXd>(last_command_.duty.data(), last_command_.duty.size());
    o.power_w = monitor_.power_w();
    o.curve_power_w = last_command_.power_w;
    o.wind = navigator_.wind();
    forecaster_->observe(o);
  }
  // Forecasts only where the plan is being flown: the checks they serve run only there.
  const Activity a = activity();
  const bool on_plan = a == Activity::kTransit || a == Activity::kHoldingTask;
  const double used_j = monitor_.battery_energy_j();
  transit_band_.resolve(t_s, used_j);
  hold_band_.resolve(t_s, used_j);
  if (a != banded_activity_) {  // the manoeuvre forecast last has ended
    (banded_activity_ == Activity::kHoldingTask ? hold_band_ : transit_band_).abandon(t_s);
    banded_activity_ = a;
  }
  if (!on_plan) {
    forecast_energy_j_ = std::numeric_limits<double>::quiet_NaN();
    banded_forecast_.reset();
    return;
  }
  if (t_s + kSlack < next_forecast_s_) return;
  next_forecast_s_ = t_s + options_.forecast_period_s;
  const int steps = std::max(
      1, static_cast<int>(std::lround(options_.forecast_horizon_s / forecaster_->step_s())));
  forecaster_->forecast(pilot_, steps, forecast_);
  if (forecast_.energy_j.empty()) {
    forecast_energy_j_ = std::numeric_limits<double>::quiet_NaN();
    banded_forecast_.reset();
    return;
  }
  forecast_energy_j_ = forecast_.energy_j.back();
  ForecastBand& band = a == Activity::kHoldingTask ? hold_band_ : transit_band_;
  banded_forecast_ = band.issue(t_s, used_j, forecast_.horizon_s(), forecast_energy_j_);
}

void Agent::start(double t_s) {
  emit(t_s, EventKind::kPlanStarted,
       {{"plan_version", plan_.plan_version}, {"tasks", task_ids(plan_)}});
  monitor_.mark_plan_start();
  boundary_due_ = true;
  start_leg();
}

void Agent::report(double t_s, const ThrustCommand& thrust) {
  if (reporter_.log_due(t_s)) reporter_.write_log(status(t_s), thrust);
  if (reporter_.telemetry_due(t_s, running())) reporter_.send_telemetry(status(t_s));
}

void Agent::hold_here(Phase phase, const std::optional<Eigen::Vector2d>& at) {
  Eigen::Vector3d pose = navigator_.eta();
  if (at) pose.head<2>() = *at;
  pilot_.hold(pose);
  phase_ = phase;
}

void Agent::start_transit(Phase phase) {
  phase_ = phase;
  leg_from_ = position();
  pilot_.transit(leg_from_, target());
}

void Agent::go_home(double t_s, const std::string& reason) {
  supervisor_.return_home();
  calibration_.route_changed();
  emit(t_s, EventKind::kReturnHome, {{"reason", reason}});
  start_leg_home();
}

void Agent::start_leg_home() {
  monitor_.mark_task_start();  // E_t counts the leg home from here (the belief's leg)
  start_leg();
}

void Agent::apply_commands(double t_s) {
  for (const nlohmann::json& stored : link_.take_commands()) {
    const CommandDecision d = decide_command(protocol::read_command(stored), activity());
    if (!d.apply) {
      emit(t_s, EventKind::kCommand, d.event);
      continue;
    }
    switch (d.apply->kind) {
      case protocol::CommandKind::kPause:
        pause();
        break;
      case protocol::CommandKind::kGoto:
        go_to(*d.apply);
        break;
      case protocol::CommandKind::kResume:
        resume_plan();
        break;
      case protocol::CommandKind::kReturnHome:
        replan_.cancel();
        emit(t_s, EventKind::kCommand, d.event);
        go_home(t_s, "operator");
        continue;
    }
    emit(t_s, EventKind::kCommand, d.event);
  }
}

void Agent::operator_takes_over() {
  const Activity a = activity();
  // A second pause or go-to keeps what the first one interrupted.
  if (a == Activity::kTransit || a == Activity::kHoldingTask || a == Activity::kReturningHome) {
    resume_phase_ = phase_;
  }
  supervisor_.set_operator_hold(true);
  calibration_.route_changed();
}

void Agent::pause() {
  operator_takes_over();
  goto_until_s_ = kNever;  // a pause waits for resume, whatever a go-to said
  hold_here(Phase::kPaused);
}

void Agent::go_to(const protocol::Command& c) {
  operator_takes_over();
  goto_m_ = {c.target_local.east_m, c.target_local.north_m};
  goto_hold_s_ = c.hold_s;
  start_transit(Phase::kGoto);
}

void Agent::resume_plan() {
  supervisor_.set_operator_hold(false);
  goto_until_s_ = kNever;
  if (resume_phase_ == Phase::kAtHoldTask) {
    // At the task, with the heading the vehicle held while paused.
    // (target() before the phase changes: from a go-to under way it is the go-to's waypoint.)
    Eigen::Vector3d pose = pilot_.hold_pose();
    pose.head<2>() = target();
    pilot_.hold(pose);
    phase_ = Phase::kAtHoldTask;
  } else {
    start_leg();
  }
}

nlohmann::json Agent::with_forecast(const SupervisorDecision& d, nlohmann::json fields,
                                    const char* survival_key, double survival) const {
  if (d.forecast_triggered) {
    fields["forecast"] = true;
    fields[survival_key] = survival;
    fields["forecast_energy_j"] = forecast_energy_j_;
    fields["forecast_horizon_s"] = forecast_.horizon_s();
  }
  return fields;
}

void Agent::supervise(double t_s) {
  SupervisorInput in;
  in.time_s = t_s;
  in.voltage_v = monitor_.has_samples() ? monitor_.voltage_filtered_v() : 1e9;
  in.battery_energy_j = monitor_.battery_energy_j();
  in.plan_energy_j = monitor_.plan_energy_j();
  in.task_energy_j = monitor_.task_energy_j();
  in.distance_remaining_m = (target() - position()).norm();
  in.trajectory_length_m = (target() - leg_from_).norm();
  in.forecast_energy_j =
      forecaster_ != nullptr ? forecast_energy_j_ : std::numeric_limits<double>::quiet_NaN();
  // The battery's usable energy down to its cut-off at the hotel load, as the plan counts it.
  in.usable_j = battery_.usable_energy_j(vessel_.hotel.mean_w);
  in.usable_std_j = battery_.usable_energy_std_j(vessel_.hotel.mean_w);
  if (wind_seconds_ > 0.0) in.mean_wind_mps = wind_sum_ / wind_seconds_;
  correct_for_weather(t_s);
  in.leg_weather_extra_j = weather_.leg_extra_j();
  in.whole_leg_weather_extra_j = weather_.whole_leg_extra_j();
  in.home_weather_extra_j = weather_.home_extra_j();
  in.weather_known = weather_.ready();
  in.shore_in_range = options_.shore_range_m <= 0.0 ||
                      (position() - options_.shore_station_m).norm() <= options_.shore_range_m;
  const SupervisorDecision d = supervisor_.tick(in);
  last_decision_ = d;
  if (d.recourse != Recourse::kContinue) {
    calibration_.route_changed();
  } else if (boundary_due_ && d.belief && supervisor_.mode() == SupervisorMode::kFollowingPlan) {
    calibration_.boundary(in.battery_energy_j,
                          supervisor_.belief_quantiles(BeliefCalibration::probabilities()));
    boundary_due_ = false;
  }
  switch (d.recourse) {
    case Recourse::kContinue:
      break;
    case Recourse::kEmergency:
      // The supervisor's mode is now emergency: motors off from this tick.
      emit(t_s, EventKind::kEmergency, {{"voltage_v", in.voltage_v}});
      break;
    case Recourse::kReturnHome:
      if (d.return_reason == ReturnReason::kLowVoltage) {
        // It may fire while holding for a replan: an answer arriving now is not wanted.
        replan_.cancel();
        emit(t_s, EventKind::kReturnHome,
             {{"reason", to_string(d.return_reason)},
              {"voltage_v", in.voltage_v},
              {"below_s", d.low_voltage_s}});
      } else if (d.return_reason == ReturnReason::kSafeReturn) {
        emit(t_s, EventKind::kReturnHome,
             with_forecast(d,
                           {{"reason", to_string(d.return_reason)},
                            {"p_home", d.s_b},
                            {"home_j", d.belief->home_mean_j},
                            {"usable_j", in.usable_j}},
                           "p_home_forecast", d.s_b_forecast));
      } else {
        emit(t_s, EventKind::kReturnHome,
             with_forecast(d, {{"reason", to_string(d.return_reason)}, {"s_b", d.s_b}},
                           "s_b_forecast", d.s_b_forecast));
      }
      start_leg_home();
      break;
    case Recourse::kReplan: {
      const double from_shore = (position() - options_.shore_station_m).norm();
      nlohmann::json fields = {{"s_p", d.s_p}, {"from_shore_m", from_shore}};
      if (d.belief) {
        fields["reason"] = to_string(d.replan_reason);
        fields["remaining_j"] = d.belief->remaining_mean_j;
        fields["usable_j"] = in.usable_j;
      }
      emit(t_s, EventKind::kReplanRequested,
           with_forecast(d, std::move(fields), "s_p_forecast", d.s_p_forecast));
      if (options_.shore_range_m > 0.0 && from_shore > options_.shore_range_m) {
        if (!shorten_route(t_s)) {
          fail_replan(t_s, {{"reason", "beyond shore range"}}, "shore unreachable");
        }
        break;
      }
      // The supervisor's mode says holding for a replan; what follows starts a leg.
      hold_here(Phase::kOnLeg);
      request_replan(t_s, d.replan_reason);
      break;
    }
    case Recourse::kTaskSkip:
      emit(t_s, EventKind::kTaskSkipped,
           with_forecast(d,
                         {{"task", d.skipped_task},
                          {"s_t", d.s_t},
                          {"energy_budget_j", d.skip->energy_budget_j},
                          {"reward_counted", d.skip->reward_counted}},
                         "s_t_forecast", d.s_t_forecast));
      monitor_.mark_task_start();
      start_leg();
      break;
  }
}

void Agent::request_replan(double t_s, ReplanReason reason) {
  const RecourseRecord& r = supervisor_.record();
  protocol::ReplanRequest request;
  request.plan_version = plan_.plan_version;
  request.completed = r.completed;
  request.skipped = r.skipped;
  for (std::size_t i = 0; i < r.completed.size(); ++i) {
    request.task_energies_j[r.completed[i]] = r.completed_energy_j[i];
  }
  request.location_local = {position().x(), position().y()};
  request.energy_consumed_j = monitor_.battery_energy_j();
  request.belief = supervisor_.belief_report();
  if (request.belief) request.belief->wind = measured_wind();
  request.reason = reason;
  replan_reason_ = reason;
  replan_.request(plan_.vehicle, std::move(request), t_s);
}

void Agent::correct_for_weather(double t_s) {
  if (supervisor_.options().checks != protocol::SupervisorChecks::kBelief) return;
  const Activity a = activity();
  if (!(a == Activity::kTransit || a == Activity::kHoldingTask || a == Activity::kReturningHome)) {
    return;
  }
  WeatherCorrectionInput in;
  in.t_s = t_s;
  in.worlds = &supervisor_.plan().worlds;
  in.returning_home = a == Activity::kReturningHome;
  if (in.returning_home) {
    in.stops = {leg_from_, plan_.home_m};
  } else {
    in.stops.push_back(plan_.start_m);
    for (const OnboardTask& t : plan_.tasks) in.stops.push_back(t.position_m);
    in.stops.push_back(plan_.home_m);
    in.leg = supervisor_.current_index();
  }
  in.eta = navigator_.eta();
  in.nu = navigator_.nu();
  in.pilot = &pilot_;
  in.wind = measured_wind();
  weather_.update(in);
}

std::optional<protocol::MeasuredWind> Agent::measured_wind() const {
  if (!(wind_seconds_ > 0.0)) return std::nullopt;
  const Eigen::Vector2d mean = wind_sum_ / wind_seconds_;
  const double speed = wind_speed_sum_ / wind_seconds_;
  const double gust = std::sqrt(std::max(0.0, wind_speed2_sum_ / wind_seconds_ - speed * speed));
  return protocol::MeasuredWind{mean.x(), mean.y(), gust, wind_seconds_};
}

bool Agent::shorten_route(double t_s) {
  const Supervisor::ShortenedRoute shortened = supervisor_.shorten_route();
  if (shortened.dropped.empty()) return false;
  // The supervisor keeps the tasks up to the last that fits; so does guidance.
  plan_.tasks.resize(supervisor_.plan().tasks.size());
  calibration_.route_changed();
  boundary_due_ = true;
  emit(t_s, EventKind::kRouteShortened,
       {{"dropped", shortened.dropped}, {"tasks", task_ids(plan_)}, {"p_fit", shortened.p_fit}});
  return true;
}

void Agent::fail_replan(double t_s, nlohmann::json fields, const std::string& home_reason) {
  emit(t_s, EventKind::kReplanFailed, std::move(fields));
  if (replan_reason_ == ReplanReason::kSpare) {
    // It asked for more, not for a way out: the plan it has still fits.
    supervisor_.replan_declined();
    start_leg();
    return;
  }
  supervisor_.replan_failed();
  go_home(t_s, home_reason);
}

void Agent::poll_replan(double t_s) {
  ReplanPoll p = replan_.poll(t_s);
  switch (p.kind) {
    case ReplanPoll::Kind::kWaiting:
      return;
    case ReplanPoll::Kind::kRetry:
      emit(t_s, EventKind::kReplanRetry, std::move(p.fields));
      return;
    case ReplanPoll::Kind::kUnanswered:
      emit(t_s, EventKind::kReplanUnanswered, std::move(p.fields));
      return;
    case ReplanPoll::Kind::kFailed:
      fail_replan(t_s, std::move(p.fields), p.home_reason);
      return;
    case ReplanPoll::Kind::kPlan:
      try {
        plan_received(p.plan, t_s);
      } catch (const std::exception& e) {
        fail_replan(t_s, {{"reason", std::string("bad plan: ") + e.what()}}, "bad plan");
      }
      return;
  }
}

void Agent::plan_received(const nlohmann::json& document, double t_s) {
  OnboardPlan next = parse_onboard_plan(document);
  const auto summary = document.find("replan");
  if (summary != document.end() && summary->value("kept_route", false)) {
    // Asked for more, and nothing carries more: the route stays, and so do the worlds it was
    // planned in and what the vehicle learned of them; only the version is the shore's new one.
    plan_.plan_version = next.plan_version;
    supervisor_.replan_declined();
    emit(t_s, EventKind::kReplanReceived,
         {{"plan_version", plan_.plan_version},
          {"tasks", task_ids(plan_)},
          {"kept_route", true},
          {"held_s", t_s - replan_.asked_s()}});
    start_leg();
    return;
  }
  supervisor_.replan_received(to_supervisor_plan(next));
  reporter_.log_plan(t_s, document);
  plan_ = std::move(next);
  ++replans_received_;
  calibration_.route_changed();
  boundary_due_ = true;
  monitor_.mark_plan_start();
  monitor_.mark_task_start();
  emit(t_s, EventKind::kReplanReceived,
       {{"plan_version", plan_.plan_version},
        {"tasks", task_ids(plan_)},
        {"energy_mean_j", plan_.energy_mean_j},
        {"return_home", plan_.return_home},
        {"held_s", t_s - replan_.asked_s()}});
  start_leg();
}

void Agent::arrived(double t_s) {
  if (activity() == Activity::kGoto) {
    emit(t_s, EventKind::kGotoReached, {{"x", goto_m_.x()}, {"y", goto_m_.y()}});
    hold_here(Phase::kPaused);
    // With a hold time the plan resumes after it; without, the vehicle waits for `resume`.
    goto_until_s_ = goto_hold_s_ > 0.0 ? t_s + goto_hold_s_ : kNever;
    return;
  }
  const SupervisedTask* task = supervisor_.current_task();
  if (activity() == Activity::kTransit && task != nullptr) {
    const OnboardTask& t = plan_.tasks[static_cast<std::size_t>(supervisor_.current_index())];
    if (t.hold && t.hold_s > 0.0) {
      hold_here(Phase::kAtHoldTask, t.position_m);
      hold_until_s_ = t_s + t.hold_s;
      emit(t_s, EventKind::kHoldStarted, {{"task", t.id}, {"hold_s", t.hold_s}});
      return;
    }
  }
  complete_leg(t_s);
}

void Agent::complete_leg(double t_s) {
  const SupervisedTask* task = supervisor_.current_task();
  const bool home_leg = task == nullptr || supervisor_.mode() == SupervisorMode::kReturningHome;
  const double e_t = monitor_.task_energy_j();
  if (!home_leg) {
    emit(t_s, EventKind::kTaskDone,
         {{"task", task->id},
          {"reward", task->reward},
          {"energy_j", e_t},
          {"predicted_j", task->leg.mean_j}});
    completed_reward_ += task->reward;
    boundary_due_ = true;
  }
  supervisor_.leg_completed(e_t);
  monitor_.mark_task_start();
  if (supervisor_.mode() == SupervisorMode::kDone) {
    emit(t_s, EventKind::kHome, {{"energy_used_j", monitor_.battery_energy_j()}});
    return;
  }
  start_leg();
}

bool Agent::advance(double t_s) {
  const Activity a = activity();
  if (is_moving(a)) {
    if (!pilot_.arriving(navigator_.eta())) return false;
    arrived(t_s);
    // A hold starts on the arrival tick; a next leg on the tick after.
    return !(running() && is_station_keeping(activity()));
  }
  if (a == Activity::kPaused && t_s >= goto_until_s_) {
    emit(t_s, EventKind::kResumed, {{"reason", "goto hold time over"}});
    resume_plan();
    return true;
  }
  if (a == Activity::kHoldingTask && t_s >= hold_until_s_) {
    complete_leg(t_s);
    return true;
  }
  return false;
}

ThrustCommand Agent::command(bool new_leg) {
  const Activity a = activity();
  if (new_leg || !(is_moving(a) || is_station_keeping(a))) return pilot_.idle();
  return pilot_.step(navigator_.eta(), navigator_.nu(), dt_).command;
}

void Agent::stop(double t_s, const std::string& reason) {
  if (!running()) return;
  emit(t_s, EventKind::kStopped, {{"reason", reason}});
  stopped_ = true;
  t_ = t_s;
  reporter_.send_telemetry(status(t_s));  // the last sample, whatever the period
}

AgentSummary Agent::summary() const {
  AgentSummary s;
  const RecourseRecord& r = supervisor_.record();
  s.tasks_completed = r.completed;
  s.tasks_skipped = r.skipped;
  s.reward = completed_reward_;
  s.energy_planned_j = energy_planned_j_;
  s.energy_used_j = monitor_.battery_energy_j();
  s.replans = replans_received_;
  s.returned_home = activity() == Activity::kDone;
  s.stranded = !s.returned_home;
  s.events = reporter_.event_counts();
  s.duration_s = t_;
  s.final_voltage_v = monitor_.voltage_v();
  s.telemetry_samples = reporter_.telemetry_samples();
  s.telemetry_backlog = link_.telemetry_backlog();
  s.belief = calibration_.score(s.energy_used_j, s.returned_home);
  s.forecasts_resolved = transit_band_.resolved() + hold_band_.resolved();
  const std::size_t banded = transit_band_.banded() + hold_band_.banded();
  if (banded > 0) {
    s.forecast_band_hit_rate =
        static_cast<double>(transit_band_.hits() + hold_band_.hits()) / static_cast<double>(banded);
  }
  return s;
}

}  // namespace waverley::agent
