#include "waverley/agent/agent.hpp"

#include "waverley/agent/angles.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <random>
#include <sstream>
#include <stdexcept>

namespace waverley::agent {
namespace {

using energy::AllocationMode;

SupervisorOptions supervisor_options(const OnboardPlan& plan, const AgentOptions& o) {
  SupervisorOptions s;
  s.delta_b = o.delta_b.value_or(plan.delta_b);
  s.delta_p = o.delta_p.value_or(plan.delta_p);
  s.delta_t = o.delta_t.value_or(plan.delta_t);
  s.limit_voltage_v = o.limit_voltage_v.value_or(plan.limit_voltage_v);
  return s;
}

nlohmann::json survival_json(double s) {
  return std::isfinite(s) ? nlohmann::json(s) : nlohmann::json(nullptr);
}

// Request ids must not repeat across runs of the agent for one vehicle: the server would answer
// a new request with an old run's stored plan.
std::string random_prefix() {
  std::random_device device;
  std::ostringstream out;
  out << std::hex << std::setw(8) << std::setfill('0') << device() << std::setw(8) << device();
  return out.str();
}

constexpr double kNever = std::numeric_limits<double>::infinity();

bool is_holding(Activity a) {
  return a == Activity::kHoldingTask || a == Activity::kHoldingForReplan ||
         a == Activity::kPaused || a == Activity::kDone || a == Activity::kStarting;
}

// The vessel flown at the speed the plan was made for.
protocol::Vessel at_plan_speed(protocol::Vessel vessel, const OnboardPlan& plan) {
  if (plan.cruise_speed_mps > 0.0) vessel.control.cruise_speed_mps = plan.cruise_speed_mps;
  return vessel;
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
  for (const auto& d : {delta_b, delta_p, delta_t}) {
    if (d && !(std::isfinite(*d) && *d <= 1.0)) {
      return invalid(error, "delta_b, delta_p, delta_t must be <= 1 (< 0 disables the check)");
    }
  }
  if (limit_voltage_v && !std::isfinite(*limit_voltage_v)) {
    return invalid(error, "limit_voltage_v must be finite");
  }
  if (!std::isfinite(telemetry_epoch_s)) return invalid(error, "telemetry_epoch_s must be finite");
  return true;
}

const char* to_string(Activity activity) {
  switch (activity) {
    case Activity::kStarting:
      return "starting";
    case Activity::kTransit:
      return "transit";
    case Activity::kHoldingTask:
      return "holding_task";
    case Activity::kHoldingForReplan:
      return "holding_for_replan";
    case Activity::kReturningHome:
      return "returning_home";
    case Activity::kPaused:
      return "paused";
    case Activity::kGoto:
      return "goto";
    case Activity::kDone:
      return "done";
    case Activity::kEmergency:
      return "emergency";
  }
  return "unknown";
}

nlohmann::json AgentSummary::to_json() const {
  return {{"tasks_completed", tasks_completed},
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
          {"telemetry_backlog", telemetry_backlog}};
}

Agent::Agent(const protocol::Vessel& vessel, const nlohmann::json& plan_document, VehicleIo& io,
             ShoreLink& link, AgentOptions options, AgentLog* log)
    : vessel_(vessel),
      options_(std::move(options)),
      io_(io),
      link_(link),
      log_(log),
      rate_hz_(options_.rate_hz > 0.0 ? options_.rate_hz : vessel.control.rate_hz),
      dt_(1.0 / rate_hz_),
      plan_(parse_onboard_plan(plan_document)),
      frame_(plan_.home_geo),
      energy_planned_j_(plan_.energy_mean_j),
      supervisor_(to_supervisor_plan(plan_), supervisor_options(plan_, options_)),
      pilot_(at_plan_speed(vessel, plan_), options_.los_law),
      request_prefix_(random_prefix()) {
  std::string error;
  if (!options_.IsValid(&error)) throw std::invalid_argument("agent options: " + error);
}

bool Agent::running() const {
  return !stopped_ && activity_ != Activity::kDone && activity_ != Activity::kEmergency;
}

Eigen::Vector2d Agent::target() const {
  if (activity_ == Activity::kGoto) return goto_m_;
  const SupervisedTask* task = supervisor_.current_task();
  if (activity_ == Activity::kReturningHome || task == nullptr) return plan_.home_m;
  return plan_.tasks[static_cast<std::size_t>(supervisor_.current_index())].position_m;
}

std::string Agent::current_task_id() const {
  const SupervisedTask* task = supervisor_.current_task();
  return task && supervisor_.mode() != SupervisorMode::kReturningHome ? task->id : "";
}

void Agent::emit(double t_s, nlohmann::json event) {
  const std::string kind = event.value("kind", "event");
  ++event_counts_[kind];
  pending_events_.push_back(event);  // without t: the telemetry sample carries it
  event["t"] = t_s;
  if (log_) log_->event(event);
  if (sink_) sink_(event);
}

void Agent::tick(double t_s) {
  if (!running()) return;
  t_ = t_s;
  const SensorFrame frame = io_.read(t_s);
  for (const PowerSample& p : frame.power) monitor_.add_sample(p.t_s, p.voltage_v, p.current_a);
  navigator_.update(frame, t_s);
  if (activity_ == Activity::kStarting) {
    if (navigator_.initialized()) {
      std::vector<std::string> ids;
      for (const OnboardTask& t : plan_.tasks) ids.push_back(t.id);
      emit(t_s, {{"kind", "plan_started"}, {"plan_version", plan_.plan_version}, {"tasks", ids}});
      monitor_.mark_plan_start();
      start_leg();
    }
  } else {
    link_.set_position(position());
    apply_commands(t_s);
    supervise(t_s);
    if (activity_ == Activity::kHoldingForReplan) poll_replan(t_s);
  }
  ThrustCommand command;
  if (activity_ == Activity::kEmergency) {
    io_.write({AllocationMode::kAutopilot, {}, true});
  } else {
    command = control(dt_);
    ActuatorCommand out;
    out.mode = command.mode;
    out.duty.assign(command.duty.data(), command.duty.data() + command.duty.size());
    if (activity_ == Activity::kStarting || activity_ == Activity::kDone) {
      out.duty.assign(static_cast<std::size_t>(pilot_.thrusters()), 0.0);
    }
    io_.write(out);
  }
  log_row(t_s, command);
  telemetry(t_s);
}

void Agent::hold_here(Activity activity, const std::optional<Eigen::Vector2d>& at) {
  Eigen::Vector3d pose = navigator_.eta();
  if (at) pose.head<2>() = *at;
  pilot_.hold(pose);
  activity_ = activity;
}

void Agent::start_leg() {
  leg_from_ = position();
  if (supervisor_.mode() == SupervisorMode::kReturningHome) {
    activity_ = Activity::kReturningHome;
  } else {
    activity_ = Activity::kTransit;
  }
  pilot_.transit(leg_from_, target());
}

void Agent::go_home(double t_s, const std::string& reason) {
  supervisor_.return_home();
  emit(t_s, {{"kind", "return_home"}, {"reason", reason}});
  activity_ = Activity::kReturningHome;
  leg_from_ = position();
  pilot_.transit(leg_from_, plan_.home_m);
}

void Agent::apply_commands(double t_s) {
  for (const nlohmann::json& c : link_.take_commands()) {
    const std::string what = c.value("command", "");
    nlohmann::json event = {{"kind", "command"}, {"command", what}, {"seq", c.value("seq", 0)}};
    const bool movable = activity_ == Activity::kTransit || activity_ == Activity::kHoldingTask ||
                         activity_ == Activity::kReturningHome;
    if (what == "pause" || what == "goto") {
      if (activity_ == Activity::kHoldingForReplan) {
        event["ignored"] = "holding for a replan";
      } else {
        if (movable) resume_activity_ = activity_;
        supervisor_.set_operator_hold(true);
        if (what == "pause") {
          goto_until_s_ = kNever;  // a pause waits for resume, whatever a go-to said
          hold_here(Activity::kPaused);
        } else {
          goto_m_ = {c.value("x", 0.0), c.value("y", 0.0)};
          goto_hold_s_ = std::max(0.0, c.value("hold_s", 0.0));
          event["x"] = goto_m_.x();
          event["y"] = goto_m_.y();
          activity_ = Activity::kGoto;
          leg_from_ = position();
          pilot_.transit(leg_from_, goto_m_);
        }
      }
    } else if (what == "resume") {
      if (activity_ == Activity::kPaused || activity_ == Activity::kGoto) {
        resume_plan();
      } else {
        event["ignored"] = "not paused";
      }
    } else if (what == "return_home") {
      replan_in_flight_ = false;
      emit(t_s, event);
      go_home(t_s, "operator");
      continue;
    } else {
      event["ignored"] = "unknown command";
    }
    emit(t_s, event);
  }
}

void Agent::resume_plan() {
  supervisor_.set_operator_hold(false);
  goto_until_s_ = kNever;
  if (resume_activity_ == Activity::kHoldingTask) {
    // At the task, with the heading the vehicle held while paused.
    Eigen::Vector3d pose = pilot_.hold_pose();
    pose.head<2>() = target();
    pilot_.hold(pose);
    activity_ = Activity::kHoldingTask;
  } else {
    start_leg();
  }
}

void Agent::supervise(double t_s) {
  SupervisorInput in;
  in.voltage_v = monitor_.has_samples() ? monitor_.voltage_filtered_v() : 1e9;
  in.battery_energy_j = monitor_.battery_energy_j();
  in.plan_energy_j = monitor_.plan_energy_j();
  in.task_energy_j = monitor_.task_energy_j();
  in.distance_remaining_m = (target() - position()).norm();
  in.trajectory_length_m = (target() - leg_from_).norm();
  const SupervisorDecision d = supervisor_.tick(in);
  last_decision_ = d;
  switch (d.recourse) {
    case Recourse::kContinue:
      break;
    case Recourse::kEmergency:
      emit(t_s, {{"kind", "emergency"}, {"voltage_v", in.voltage_v}});
      activity_ = Activity::kEmergency;
      break;
    case Recourse::kReturnHome:
      emit(t_s, {{"kind", "return_home"}, {"reason", "battery"}, {"s_b", d.s_b}});
      activity_ = Activity::kReturningHome;
      leg_from_ = position();
      pilot_.transit(leg_from_, plan_.home_m);
      break;
    case Recourse::kReplan: {
      const double from_shore = (position() - options_.shore_station_m).norm();
      emit(t_s, {{"kind", "replan_requested"}, {"s_p", d.s_p}, {"from_shore_m", from_shore}});
      if (options_.shore_range_m > 0.0 && from_shore > options_.shore_range_m) {
        supervisor_.replan_failed();
        emit(t_s, {{"kind", "replan_failed"}, {"reason", "beyond shore range"}});
        go_home(t_s, "shore unreachable");
        break;
      }
      hold_here(Activity::kHoldingForReplan);
      request_replan(t_s);
      break;
    }
    case Recourse::kTaskSkip:
      emit(t_s, {{"kind", "task_skipped"},
                 {"task", d.skipped_task},
                 {"s_t", d.s_t},
                 {"energy_budget_j", d.skip->energy_budget_j},
                 {"reward_counted", d.skip->reward_counted}});
      monitor_.mark_task_start();
      start_leg();
      break;
  }
}

void Agent::request_replan(double t_s) {
  const RecourseRecord& r = supervisor_.record();
  nlohmann::json energies = nlohmann::json::object();
  for (std::size_t i = 0; i < r.completed.size(); ++i) {
    energies[r.completed[i]] = r.completed_energy_j[i];
  }
  ++replan_count_;
  replan_request_ = {
      {"request_id", plan_.vehicle + "-" + request_prefix_ + "-" + std::to_string(replan_count_)},
      {"plan_version", plan_.plan_version},
      {"completed", r.completed},
      {"skipped", r.skipped},
      {"task_energies", energies},
      {"location", {{"x", position().x()}, {"y", position().y()}}},
      {"energy_consumed_j", monitor_.battery_energy_j()}};
  replan_asked_s_ = t_s;
  replan_backoff_s_ = options_.replan_backoff_initial_s;
  link_.start_replan(replan_request_);
  replan_in_flight_ = true;
}

void Agent::poll_replan(double t_s) {
  if (!replan_in_flight_) {
    if (t_s - replan_asked_s_ > options_.replan_timeout_s) {
      supervisor_.replan_failed();
      emit(t_s, {{"kind", "replan_failed"}, {"reason", "no answer within the timeout"}});
      go_home(t_s, "shore unreachable");
    } else if (t_s >= replan_next_try_s_) {
      emit(t_s, {{"kind", "replan_retry"}, {"request_id", replan_request_["request_id"]}});
      link_.start_replan(replan_request_);
      replan_in_flight_ = true;
    }
    return;
  }
  const std::optional<LinkReply> reply = link_.poll_replan();
  if (!reply) return;
  replan_in_flight_ = false;
  if (reply->status == LinkStatus::kOk) {
    try {
      plan_received(reply->body, t_s);
      return;
    } catch (const std::exception& e) {
      supervisor_.replan_failed();
      emit(t_s, {{"kind", "replan_failed"}, {"reason", std::string("bad plan: ") + e.what()}});
      go_home(t_s, "bad plan");
      return;
    }
  }
  if (reply->status == LinkStatus::kRejected) {
    supervisor_.replan_failed();
    emit(t_s, {{"kind", "replan_failed"},
               {"reason", "refused by the shore"},
               {"http_status", reply->http_status},
               {"error", reply->error}});
    go_home(t_s, "replan refused");
    return;
  }
  // Unreachable or a server error: try again after the back-off, until the timeout.
  replan_next_try_s_ = t_s + replan_backoff_s_;
  replan_backoff_s_ = std::min(2.0 * replan_backoff_s_, options_.replan_backoff_max_s);
  emit(t_s, {{"kind", "replan_unanswered"},
             {"status", to_string(reply->status)},
             {"error", reply->error},
             {"retry_in_s", replan_next_try_s_ - t_s}});
}

void Agent::plan_received(const nlohmann::json& document, double t_s) {
  OnboardPlan next = parse_onboard_plan(document);
  supervisor_.replan_received(to_supervisor_plan(next));
  plan_ = std::move(next);
  ++replans_received_;
  monitor_.mark_plan_start();
  monitor_.mark_task_start();
  std::vector<std::string> ids;
  for (const OnboardTask& t : plan_.tasks) ids.push_back(t.id);
  emit(t_s, {{"kind", "replan_received"},
             {"plan_version", plan_.plan_version},
             {"tasks", ids},
             {"energy_mean_j", plan_.energy_mean_j},
             {"return_home", plan_.return_home},
             {"held_s", t_s - replan_asked_s_}});
  start_leg();
}

void Agent::arrived(double t_s) {
  if (activity_ == Activity::kGoto) {
    emit(t_s, {{"kind", "goto_reached"}, {"x", goto_m_.x()}, {"y", goto_m_.y()}});
    hold_here(Activity::kPaused);
    // With a hold time the plan resumes after it; without, the vehicle waits for `resume`.
    goto_until_s_ = goto_hold_s_ > 0.0 ? t_s + goto_hold_s_ : kNever;
    return;
  }
  const SupervisedTask* task = supervisor_.current_task();
  if (activity_ == Activity::kTransit && task != nullptr) {
    const OnboardTask& t = plan_.tasks[static_cast<std::size_t>(supervisor_.current_index())];
    if (t.hold && t.hold_s > 0.0) {
      hold_here(Activity::kHoldingTask, t.position_m);
      hold_until_s_ = t_s + t.hold_s;
      emit(t_s, {{"kind", "hold_started"}, {"task", t.id}, {"hold_s", t.hold_s}});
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
    emit(t_s, {{"kind", "task_done"},
               {"task", task->id},
               {"reward", task->reward},
               {"energy_j", e_t},
               {"predicted_j", task->leg.mean_j}});
    completed_reward_ += task->reward;
  }
  supervisor_.leg_completed(e_t);
  monitor_.mark_task_start();
  if (supervisor_.mode() == SupervisorMode::kDone) {
    emit(t_s, {{"kind", "home"}, {"energy_used_j", monitor_.battery_energy_j()}});
    activity_ = Activity::kDone;
    return;
  }
  start_leg();
}

ThrustCommand Agent::control(double dt) {
  const Eigen::Vector3d eta = navigator_.eta();
  const Eigen::Vector3d nu = navigator_.nu();
  if (activity_ == Activity::kTransit || activity_ == Activity::kReturningHome ||
      activity_ == Activity::kGoto) {
    const PilotStep s = pilot_.step(eta, nu, dt);
    if (!s.arrived) return s.command;
    arrived(t_);
    // A hold starts on the arrival tick; a next leg on the tick after.
    if (running() && is_holding(activity_)) return pilot_.step(eta, nu, dt).command;
    return pilot_.idle();
  }
  if (activity_ == Activity::kPaused && t_ >= goto_until_s_) {
    emit(t_, {{"kind", "resumed"}, {"reason", "goto hold time over"}});
    resume_plan();
    return pilot_.idle();
  }
  if (activity_ == Activity::kHoldingTask && t_ >= hold_until_s_) {
    complete_leg(t_);
    if (!running()) return pilot_.idle();
  }
  if (is_holding(activity_) && activity_ != Activity::kStarting && activity_ != Activity::kDone) {
    return pilot_.step(eta, nu, dt).command;
  }
  return pilot_.idle();
}

void Agent::telemetry(double t_s) {
  if (t_s + 1e-9 < next_telemetry_s_ && running()) return;
  next_telemetry_s_ = t_s + options_.telemetry_period_s;
  nlohmann::json sample = {{"t", options_.telemetry_epoch_s + t_s},
                           {"mode", to_string(activity_)},
                           {"energy_j", monitor_.battery_energy_j()},
                           {"power_w", monitor_.power_w()}};
  if (navigator_.initialized()) {
    const Eigen::Vector3d eta = navigator_.eta();
    const Eigen::Vector3d nu = navigator_.nu();
    const protocol::LatLon geo = frame_.to_latlon({eta.x(), eta.y()});
    sample["x"] = eta.x();
    sample["y"] = eta.y();
    sample["lat"] = geo.lat_deg;
    sample["lon"] = geo.lon_deg;
    double compass = std::fmod(90.0 - eta.z() * 180.0 / kPi, 360.0);
    if (compass < 0.0) compass += 360.0;
    sample["heading_deg"] = compass;
    sample["speed_mps"] = std::min(100.0, nu.head<2>().norm());
  }
  const std::string task = current_task_id();
  sample["task"] = task.empty() ? nlohmann::json(nullptr) : nlohmann::json(task);
  sample["survival"] = {
      {"b", survival_json(supervisor_.battery_survival(monitor_.battery_energy_j()))},
      {"p", survival_json(last_decision_.s_p)},
      {"t", survival_json(last_decision_.s_t)}};
  if (!pending_events_.empty()) {
    // The server takes at most 100 events per sample; the rest go with the next one.
    const std::size_t n = std::min<std::size_t>(pending_events_.size(), 100);
    sample["events"] = std::vector<nlohmann::json>(pending_events_.begin(),
                                                   pending_events_.begin() + static_cast<long>(n));
    pending_events_.erase(pending_events_.begin(), pending_events_.begin() + static_cast<long>(n));
  }
  link_.queue_telemetry(std::move(sample));
  ++telemetry_samples_;
}

void Agent::log_row(double t_s, const ThrustCommand& command) {
  if (!log_ || t_s + 1e-9 < next_log_s_) return;
  next_log_s_ = t_s + options_.log_period_s;
  LogRow row;
  row.t_s = t_s;
  const EkfState& s = navigator_.ekf().state();
  row.x = s(0);
  row.y = s(1);
  row.psi = s(2);
  row.u = s(3);
  row.v = s(4);
  row.r = s(5);
  row.tau_x = command.tau_achieved.x();
  row.tau_y = command.tau_achieved.y();
  row.tau_n = command.tau_achieved.z();
  row.duty.assign(command.duty.data(), command.duty.data() + command.duty.size());
  row.voltage_v = monitor_.voltage_v();
  row.power_w = monitor_.power_w();
  row.current_a = row.voltage_v > 0.0 ? row.power_w / row.voltage_v : 0.0;
  row.energy_j = monitor_.battery_energy_j();
  row.s_b = last_decision_.s_b;
  row.s_p = last_decision_.s_p;
  row.s_t = last_decision_.s_t;
  row.mode = to_string(activity_);
  row.task = current_task_id();
  log_->row(row);
}

void Agent::stop(double t_s, const std::string& reason) {
  if (!running()) return;
  emit(t_s, {{"kind", "stopped"}, {"reason", reason}});
  stopped_ = true;
  t_ = t_s;
  telemetry(t_s);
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
  s.returned_home = activity_ == Activity::kDone;
  s.stranded = !s.returned_home;
  s.events = event_counts_;
  s.duration_s = t_;
  s.final_voltage_v = monitor_.voltage_v();
  s.telemetry_samples = telemetry_samples_;
  s.telemetry_backlog = link_.telemetry_backlog();
  return s;
}

}  // namespace waverley::agent
