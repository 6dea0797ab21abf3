// What the agent reports, and where it goes: its events (to the log, the event sink and the next
// telemetry sample), one telemetry sample to the shore per period (protocol::TelemetrySample) and
// one timeseries.csv row per log period. The formatting reads the agent's state (AgentStatus)
// and changes none of it.
#pragma once

#include "waverley/agent/activity.hpp"
#include "waverley/agent/agent_log.hpp"
#include "waverley/agent/allocation.hpp"
#include "waverley/agent/battery_estimator.hpp"
#include "waverley/agent/energy_monitor.hpp"
#include "waverley/agent/forecast_band.hpp"
#include "waverley/agent/navigator.hpp"
#include "waverley/agent/pilot.hpp"
#include "waverley/agent/shore_link.hpp"
#include "waverley/agent/supervisor.hpp"
#include "waverley/protocol/events.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/telemetry.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

// The agent at one tick, as the reports see it.
struct AgentStatus {
  double t_s = 0.0;
  Activity activity = Activity::kStarting;
  std::string task;  // the current task's id; empty: none (going home)
  const Navigator& navigator;
  const EnergyMonitor& energy;
  const BatteryEstimator& battery;
  const Supervisor& supervisor;
  const SupervisorDecision& decision;  // the last supervisor tick's
  const Pilot& pilot;
  const std::optional<BandedForecast>& forecast;  // the last forecast, while the plan is flown
  double usable_j = 0.0, usable_std_j = 0.0;      // the battery's usable energy left
};

// t is agent time plus epoch_s (see AgentOptions::telemetry_epoch_s); no events.
protocol::TelemetrySample telemetry_sample(const AgentStatus& status,
                                           const protocol::LocalFrame& frame, double epoch_s);
LogRow log_row(const AgentStatus& status, const ThrustCommand& command);

struct ReportOptions {
  double telemetry_period_s = 1.0;
  double log_period_s = 0.0;  // 0: every tick
  double telemetry_epoch_s = 0.0;
};

class AgentReporter {
 public:
  using EventSink = std::function<void(const nlohmann::json& event)>;

  AgentReporter(ShoreLink& link, AgentLog* log, protocol::LocalFrame frame, ReportOptions options);

  void set_sink(EventSink sink) { sink_ = std::move(sink); }
  // An event at agent time t_s: counted, logged and handed to the sink (with "t"), and queued
  // for the next telemetry sample (without: the sample carries it).
  void emit(double t_s, protocol::EventKind kind, nlohmann::json fields = nlohmann::json::object());

  // Whether a sample is due at t_s: one per period while running, and always once it is over.
  bool telemetry_due(double t_s, bool running) const;
  // Queues the sample on the link, with up to kMaxEventsPerSample of the pending events (the
  // rest go with the next one).
  void send_telemetry(const AgentStatus& status);
  // A plan the vehicle starts flying (the first, and each replan's), into the log's plans.jsonl.
  void log_plan(double t_s, const nlohmann::json& document);
  bool log_due(double t_s) const;
  void write_log(const AgentStatus& status, const ThrustCommand& command);

  const std::map<std::string, int>& event_counts() const { return event_counts_; }
  std::size_t telemetry_samples() const { return telemetry_samples_; }

 private:
  ShoreLink& link_;
  AgentLog* log_;
  protocol::LocalFrame frame_;  // local metres <-> lat/lon for telemetry
  ReportOptions options_;
  EventSink sink_;
  double next_telemetry_s_ = 0.0;
  double next_log_s_ = 0.0;
  std::vector<nlohmann::json> pending_events_;  // for the next telemetry sample
  std::map<std::string, int> event_counts_;
  std::size_t telemetry_samples_ = 0;
};

}  // namespace waverley::agent
