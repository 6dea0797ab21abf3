// The onboard agent (SPEC §3, §5): one tick of the guidance, navigation and control loop with
// the energy monitor and the supervisor, against a VehicleIo (hardware driver or simulated plant)
// and a ShoreLink (HTTP or in-process). No I/O of its own besides the optional log, no clock:
// the caller says what time it is (see agent_runner.hpp), so the same code runs in the water,
// paced in real time, and in simulation as fast as the CPU allows.
//
// Each tick: read the sensors -> EKF (IMU predict + heading, yaw rate; GPS position) -> energy
// monitor (trapezoid on V I) -> operator commands (operator_commands.hpp) -> supervisor (V_lim,
// V_low, delta_b, delta_p, delta_t in that order) -> the replan client while holding for a replan
// (replan_client.hpp) -> advance (arrivals, the end of a hold or of a go-to's hold) -> the command
// for the activity (guidance, control, allocation -> duty cycles) -> log row and telemetry
// (agent_telemetry.hpp). What the vehicle does is one state machine (activity.hpp): the
// supervisor's mode and the agent's phase.
// Activities: transit (LOS + autopilot, AP azimuths) to the current task or home; holding at a
// station-keeping task, for a replan, or for the operator (DP, DP azimuths); done; emergency.
//
// Replan: hold position, send the request (request id, plan version, completed with measured
// energies, skipped, location, energy since the start); retry with exponential back-off in agent
// time; beyond the shore range, on a refusal or past the timeout return home instead.
#pragma once

#include "waverley/agent/activity.hpp"
#include "waverley/agent/agent_log.hpp"
#include "waverley/agent/agent_telemetry.hpp"
#include "waverley/agent/allocation.hpp"
#include "waverley/agent/battery_estimator.hpp"
#include "waverley/agent/belief_calibration.hpp"
#include "waverley/agent/ekf.hpp"
#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/agent/energy_monitor.hpp"
#include "waverley/agent/forecast_band.hpp"
#include "waverley/agent/los_guidance.hpp"
#include "waverley/agent/navigator.hpp"
#include "waverley/agent/onboard_plan.hpp"
#include "waverley/agent/pilot.hpp"
#include "waverley/agent/replan_client.hpp"
#include "waverley/agent/shore_link.hpp"
#include "waverley/agent/supervisor.hpp"
#include "waverley/agent/vehicle_io.hpp"
#include "waverley/agent/weather_correction.hpp"
#include "waverley/protocol/command.hpp"
#include "waverley/protocol/events.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

struct AgentOptions {
  double rate_hz = 0.0;             // control rate; 0: the vessel's control.rate_hz (20 Hz)
  double telemetry_period_s = 1.0;  // one sample to the shore per period
  double log_period_s = 0.0;        // timeseries.csv row period; 0: every tick
  // Wi-Fi range from the shore station (the trials: 50-60 m); a replan is not even asked
  // beyond it. <= 0: unlimited.
  double shore_range_m = 55.0;
  Eigen::Vector2d shore_station_m = Eigen::Vector2d::Zero();  // local metres (default: home)
  // A replan that has no answer this long after it was asked is given up: return home.
  double replan_timeout_s = 30.0;
  double replan_backoff_initial_s = 1.0;  // first retry delay; doubles up to the max
  double replan_backoff_max_s = 8.0;
  // Overrides of the plan's supervisor settings (the plan's values when empty).
  std::optional<protocol::SupervisorChecks> checks;
  std::optional<double> delta_b, delta_p, delta_t, delta_r, limit_voltage_v;
  // The low-voltage failsafe (SupervisorOptions::low_voltage_v, low_voltage_timer_s). The plan
  // document carries no low level: empty means disabled, and the default 10 s timer.
  std::optional<double> low_voltage_v, low_voltage_timer_s;
  // SupervisorOptions::use_scenarios (empty: true). false keeps the Gaussian survivals even when
  // the plan's legs carry scenario samples (the paper's policy).
  std::optional<bool> use_scenarios;
  // Forecast-triggered recourse (with a forecaster, set_forecaster): every forecast_period_s the
  // forecaster flies a copy of the pilot forecast_horizon_s ahead (to the leg's end when
  // sooner), and the supervisor checks the survivals at the energies that far ahead, with these
  // thresholds (empty: SupervisorOptions' defaults, the measured delta_b and delta_p and the
  // task check off).
  double forecast_horizon_s = 30.0;  // > 0
  double forecast_period_s = 1.0;    // > 0
  std::optional<double> forecast_delta_b, forecast_delta_p, forecast_delta_t;
  LosLaw los_law = LosLaw::kPurePursuit;
  // Added to the telemetry t (seconds) so that samples of separate runs stay distinct on the
  // server, which deduplicates on (mission, vehicle, t): the wall clock at start, typically.
  double telemetry_epoch_s = 0.0;

  bool IsValid(std::string* error) const;
};

struct AgentSummary {
  std::vector<std::string> tasks_completed, tasks_skipped;
  double reward = 0.0;            // of the completed tasks
  double energy_planned_j = 0.0;  // mu_Hp of the first plan
  double energy_used_j = 0.0;     // E_b at the end
  int replans = 0;                // new plans received
  bool returned_home = false;
  bool stranded = false;  // emergency power save, or the run ended away from home
  std::map<std::string, int> events;
  double duration_s = 0.0;
  double final_voltage_v = 0.0;
  std::size_t telemetry_samples = 0;  // queued for the shore
  std::size_t telemetry_backlog = 0;  // of those, not acknowledged by the shore at the end
  // With a forecaster: the forecasts whose horizon passed, and the share of those issued with a
  // band whose measured energy fell inside it (forecast_band.hpp; NaN, written null: none).
  std::size_t forecasts_resolved = 0;
  double forecast_band_hit_rate = std::numeric_limits<double>::quiet_NaN();
  // Belief checks: the belief's predictions of the remaining route from each task boundary,
  // scored against what the vehicle then spent (belief_calibration.hpp).
  BeliefScore belief;
  nlohmann::json to_json() const;
};

class Agent {
 public:
  using EventSink = AgentReporter::EventSink;

  // `plan_document` is the server's plan for this vehicle. Throws waverley::Error for a plan
  // that is not one, std::invalid_argument for invalid options.
  Agent(const protocol::Vessel& vessel, const nlohmann::json& plan_document, VehicleIo& io,
        ShoreLink& link, AgentOptions options = {}, AgentLog* log = nullptr);

  // One control tick at time t_s (seconds since the start, increasing by 1 / rate_hz).
  void tick(double t_s);
  // False once the vehicle is home (done) or in emergency power save.
  bool running() const;
  // Ends the run at t_s (time limit, shutdown): an event, and a stranded summary unless home.
  void stop(double t_s, const std::string& reason);

  AgentSummary summary() const;
  double rate_hz() const { return rate_hz_; }
  // Derived from the supervisor's mode and the agent's phase (activity.hpp).
  Activity activity() const { return activity_of(supervisor_.mode(), phase_); }
  const OnboardPlan& plan() const { return plan_; }
  const Supervisor& supervisor() const { return supervisor_; }
  const EnergyMonitor& energy() const { return monitor_; }
  const BatteryEstimator& battery() const { return battery_; }
  const Ekf& navigation() const { return navigator_.ekf(); }
  // Every event is also handed to this sink as it happens (e.g. printed by the binary).
  void set_event_sink(EventSink sink) { reporter_.set_sink(std::move(sink)); }
  // The energy forecaster the supervisor's forecast checks use (not owned; null: none, the
  // default). It observes the vehicle at its own step from the next tick on.
  void set_forecaster(EnergyForecaster* forecaster);

 private:
  // The tick's steps, in order.
  void start(double t_s);
  void apply_commands(double t_s);
  void supervise(double t_s);
  void poll_replan(double t_s);
  // Arrivals, the end of a hold and the end of a go-to's hold: what the vehicle does next. True
  // when it starts a new leg this tick, which is flown from the next tick.
  bool advance(double t_s);
  // The controllers' command for what the vehicle does now: no events, no change of activity.
  ThrustCommand command(bool new_leg);
  void report(double t_s, const ThrustCommand& command);
  // The forecaster's observation when one is due, and a new forecast every period (NaN
  // otherwise kept from the last one).
  void forecast(double t_s);
  // An event's fields, with what the forecast saw when it was the forecast that fired.
  nlohmann::json with_forecast(const SupervisorDecision& d, nlohmann::json fields,
                               const char* survival_key, double survival) const;

  void request_replan(double t_s, ReplanReason reason);
  // Belief checks, a replan out of the shore's range: fly on with the tasks that still fit.
  // False when none do (the caller goes home).
  bool shorten_route(double t_s);
  void plan_received(const nlohmann::json& document, double t_s);
  // The supervisor could not get a plan: report why and go home.
  void fail_replan(double t_s, nlohmann::json fields, const std::string& home_reason);
  // Pause and go-to: the plan checks wait, and what the vehicle did is resumed after.
  void operator_takes_over();
  void pause();
  void go_to(const protocol::Command& command);
  void resume_plan();  // after an operator pause or go-to
  void arrived(double t_s);
  void complete_leg(double t_s);
  void go_home(double t_s, const std::string& reason);
  // The supervisor's current leg (a task, or home) from where the vehicle is.
  void start_leg() { start_transit(Phase::kOnLeg); }
  // The supervisor now returns home: the leg home from where the vehicle is.
  void start_leg_home();
  void start_transit(Phase phase);
  // DP where the vehicle is (at its heading), or at `at` when given.
  void hold_here(Phase phase, const std::optional<Eigen::Vector2d>& at = std::nullopt);
  void emit(double t_s, protocol::EventKind kind,
            nlohmann::json fields = nlohmann::json::object()) {
    reporter_.emit(t_s, kind, std::move(fields));
  }
  AgentStatus status(double t_s) const;
  Eigen::Vector2d position() const { return navigator_.eta().head<2>(); }
  Eigen::Vector2d target() const;
  std::string current_task_id() const;

  protocol::Vessel vessel_;
  AgentOptions options_;
  VehicleIo& io_;
  ShoreLink& link_;
  double rate_hz_;
  double dt_;

  OnboardPlan plan_;
  double energy_planned_j_ = 0.0;
  double completed_reward_ = 0.0;
  Supervisor supervisor_;
  EnergyMonitor monitor_;
  BatteryEstimator battery_;
  // The anemometer's wind since launch, integrated over time (and its speed and the speed's
  // square): the belief's mean wind, and what a replan request reports of it.
  Eigen::Vector2d wind_sum_ = Eigen::Vector2d::Zero();
  double wind_speed_sum_ = 0.0, wind_speed2_sum_ = 0.0;
  double wind_seconds_ = 0.0;
  std::optional<protocol::MeasuredWind> measured_wind() const;
  // Belief checks: the measured wind's effect on the legs ahead and the way home.
  WeatherCorrection weather_;
  void correct_for_weather(double t_s);
  Navigator navigator_;
  Pilot pilot_;
  ReplanClient replan_;
  AgentReporter reporter_;

  Phase phase_ = Phase::kStarting;
  Phase resume_phase_ = Phase::kOnLeg;  // after an operator pause or go-to
  Eigen::Vector2d leg_from_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d goto_m_ = Eigen::Vector2d::Zero();
  double hold_until_s_ = 0.0;  // end of a hold task's station keeping
  double goto_hold_s_ = 0.0;
  double goto_until_s_ = std::numeric_limits<double>::infinity();  // a go-to's hold ends

  EnergyForecaster* forecaster_ = nullptr;
  ThrustCommand last_command_;  // in force since the last tick: what the forecaster observes
  double next_observation_s_ = 0.0, next_forecast_s_ = 0.0;
  double forecast_energy_j_ = std::numeric_limits<double>::quiet_NaN();
  EnergyForecast forecast_;
  // One band per kind of manoeuvre (forecast_band.hpp): transits, holds.
  ForecastBand transit_band_, hold_band_;
  Activity banded_activity_ = Activity::kStarting;  // of the last forecast
  std::optional<BandedForecast> banded_forecast_;   // the last, while the plan is flown
  SupervisorDecision last_decision_;
  int replans_received_ = 0;
  ReplanReason replan_reason_ = ReplanReason::kNone;  // of the replan last asked
  BeliefCalibration calibration_;
  bool boundary_due_ = false;  // a task boundary whose belief is still to be kept
  bool stopped_ = false;
  double t_ = 0.0;
};

}  // namespace waverley::agent
