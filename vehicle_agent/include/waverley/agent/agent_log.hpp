// The agent's logs in a directory: timeseries.csv (one row per logged tick, with a header),
// events.jsonl (one JSON object per line, as they happen), plans.jsonl (each plan flown, with
// the time it started) and summary.json (at the end).
// Written as the mission runs, flushed at each event, so that a log survives a crash of the
// agent up to its last event.
#pragma once

#include <nlohmann/json.hpp>

#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace waverley::agent {

// One row of timeseries.csv.
struct LogRow {
  double t_s = 0.0;
  double x = 0.0, y = 0.0, psi = 0.0, u = 0.0, v = 0.0, r = 0.0;           // the EKF's estimate
  double tau_x = 0.0, tau_y = 0.0, tau_n = 0.0;                            // achieved body force
  std::vector<double> duty;                                                // per thruster
  double voltage_v = 0.0, current_a = 0.0, power_w = 0.0, energy_j = 0.0;  // E_b
  double s_b = 0.0, s_p = 0.0, s_t = 0.0;                                  // NaN written as empty
  // The pilot's manoeuvre: a transit's segment (from -> target) or a hold's pose (target and
  // heading); NaN where it has none. A forecaster evaluated on the log flies copies of the
  // controllers towards it.
  static constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  double from_x = kNone, from_y = kNone, target_x = kNone, target_y = kNone, target_psi = kNone;
  // The anemometer's true wind (the navigator's low-pass; east, north, m/s); NaN without one.
  double wind_x = kNone, wind_y = kNone;
  std::string mode;
  std::string task;
};

class AgentLog {
 public:
  // Creates the directory; throws waverley::Error (kInvalidField, field "--log") when it cannot be
  // written.
  AgentLog(const std::string& directory, int thrusters);

  void row(const LogRow& row);
  void event(const nlohmann::json& event);
  // One line of plans.jsonl: {"t": t_s, "plan": the plan document} (the legs' energy beliefs
  // that an evaluation of the log compares forecasts with).
  void plan(double t_s, const nlohmann::json& document);
  void summary(const nlohmann::json& summary);
  const std::string& directory() const { return directory_; }

 private:
  std::string directory_;
  int thrusters_;
  std::ofstream csv_;
  std::ofstream plans_;
  std::ofstream events_;
};

}  // namespace waverley::agent
