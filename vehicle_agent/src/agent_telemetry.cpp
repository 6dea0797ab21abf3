#include "waverley/agent/agent_telemetry.hpp"

#include "waverley/agent/angles.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace waverley::agent {
namespace {

// Telemetry's heading: compass degrees (clockwise from north) of the ENU yaw psi.
double compass_deg(double psi_rad) {
  const double compass = std::fmod(90.0 - psi_rad * 180.0 / kPi, 360.0);
  return compass < 0.0 ? compass + 360.0 : compass;
}

}  // namespace

protocol::TelemetrySample telemetry_sample(const AgentStatus& s, const protocol::LocalFrame& frame,
                                           double epoch_s) {
  protocol::TelemetrySample sample;
  sample.t = epoch_s + s.t_s;
  sample.mode = to_string(s.activity);
  sample.energy_j = s.energy.battery_energy_j();
  sample.power_w = s.energy.power_w();
  if (s.navigator.initialized()) {
    const Eigen::Vector3d eta = s.navigator.eta();
    const Eigen::Vector3d nu = s.navigator.nu();
    const protocol::LatLon geo = frame.to_latlon({eta.x(), eta.y()});
    sample.pose = protocol::TelemetrySample::Pose{eta.x(),
                                                  eta.y(),
                                                  geo.lat_deg,
                                                  geo.lon_deg,
                                                  compass_deg(eta.z()),
                                                  std::min(100.0, nu.head<2>().norm())};
  }
  sample.task = s.task;
  sample.survival_p = s.decision.s_p;
  sample.survival_t = s.decision.s_t;
  if (const auto& b = s.supervisor.belief()) {
    // Belief checks: b is the safe return's probability, whatever the vehicle is doing.
    sample.survival_b = b->p_home;
    sample.belief = protocol::TelemetrySample::Belief{b->remaining_mean_j,
                                                      b->remaining_p05_j,
                                                      b->remaining_p95_j,
                                                      b->home_mean_j,
                                                      b->p_home,
                                                      b->p_fit,
                                                      b->ess,
                                                      b->scale_mean,
                                                      s.usable_j,
                                                      s.usable_std_j,
                                                      s.battery.state_of_charge()};
  } else {
    sample.survival_b = s.supervisor.battery_survival(s.energy.battery_energy_j());
  }
  if (s.energy.has_samples()) sample.voltage_v = s.energy.voltage_v();
  if (s.forecast) {
    sample.forecast = protocol::TelemetrySample::Forecast{
        s.forecast->horizon_s, s.forecast->energy_j, s.forecast->low_j, s.forecast->high_j};
  }
  return sample;
}

LogRow log_row(const AgentStatus& s, const ThrustCommand& command) {
  LogRow row;
  row.t_s = s.t_s;
  const EkfState& x = s.navigator.ekf().state();
  row.x = x(0);
  row.y = x(1);
  row.psi = x(2);
  row.u = x(3);
  row.v = x(4);
  row.r = x(5);
  row.tau_x = command.tau_achieved.x();
  row.tau_y = command.tau_achieved.y();
  row.tau_n = command.tau_achieved.z();
  row.duty.assign(command.duty.data(), command.duty.data() + command.duty.size());
  row.voltage_v = s.energy.voltage_v();
  row.power_w = s.energy.power_w();
  row.current_a = row.voltage_v > 0.0 ? row.power_w / row.voltage_v : 0.0;
  row.energy_j = s.energy.battery_energy_j();
  row.s_b = s.decision.s_b;
  row.s_p = s.decision.s_p;
  row.s_t = s.decision.s_t;
  switch (s.pilot.manoeuvre()) {
    case Manoeuvre::kTransit: {
      const Eigen::Vector2d from = s.pilot.guidance().segment_start();
      const Eigen::Vector2d to = s.pilot.guidance().segment_end();
      row.from_x = from.x();
      row.from_y = from.y();
      row.target_x = to.x();
      row.target_y = to.y();
      break;
    }
    case Manoeuvre::kHold:
      row.target_x = s.pilot.hold_pose().x();
      row.target_y = s.pilot.hold_pose().y();
      row.target_psi = s.pilot.hold_pose().z();
      break;
    case Manoeuvre::kStopped:
      break;
  }
  if (const auto& wind = s.navigator.wind()) {
    row.wind_x = wind->x();
    row.wind_y = wind->y();
  }
  row.mode = to_string(s.activity);
  row.task = s.task;
  return row;
}

AgentReporter::AgentReporter(ShoreLink& link, AgentLog* log, protocol::LocalFrame frame,
                             ReportOptions options)
    : link_(link), log_(log), frame_(std::move(frame)), options_(options) {}

void AgentReporter::emit(double t_s, protocol::EventKind kind, nlohmann::json fields) {
  nlohmann::json event = protocol::event_json(kind, std::move(fields));
  ++event_counts_[std::string(protocol::event_name(kind))];
  pending_events_.push_back(event);
  event["t"] = t_s;
  if (log_) log_->event(event);
  if (sink_) sink_(event);
}

bool AgentReporter::telemetry_due(double t_s, bool running) const {
  return !(t_s + 1e-9 < next_telemetry_s_ && running);
}

void AgentReporter::send_telemetry(const AgentStatus& status) {
  next_telemetry_s_ = status.t_s + options_.telemetry_period_s;
  protocol::TelemetrySample sample = telemetry_sample(status, frame_, options_.telemetry_epoch_s);
  const auto n =
      static_cast<std::ptrdiff_t>(std::min(pending_events_.size(), protocol::kMaxEventsPerSample));
  sample.events.assign(pending_events_.begin(), pending_events_.begin() + n);
  pending_events_.erase(pending_events_.begin(), pending_events_.begin() + n);
  link_.queue_telemetry(protocol::to_json(sample));
  ++telemetry_samples_;
}

void AgentReporter::log_plan(double t_s, const nlohmann::json& document) {
  if (log_) log_->plan(t_s, document);
}

bool AgentReporter::log_due(double t_s) const {
  return log_ != nullptr && !(t_s + 1e-9 < next_log_s_);
}

void AgentReporter::write_log(const AgentStatus& status, const ThrustCommand& command) {
  next_log_s_ = status.t_s + options_.log_period_s;
  log_->row(log_row(status, command));
}

}  // namespace waverley::agent
