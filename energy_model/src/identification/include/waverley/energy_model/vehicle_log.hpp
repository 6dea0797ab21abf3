// A logged mission as identification reads it: the columns of the agent's timeseries.csv
// (vehicle_agent/src/agent_log.cpp) that say what the vessel did (t, the EKF's u, v, r), what
// it was told (one duty per thruster, the activity in `mode`, which fixes the azimuths) and
// what it drew (the measured power P = V I, the terminal voltage V and, when the log has them, the
// current I and the terminal energy E counted since the agent started). A real vehicle's log in
// the same columns reads the same; other columns are ignored. Part of waverley_identification
// (shoreside).
#pragma once

#include "waverley/energy_model/thruster_set.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace waverley::energy {

struct VehicleLog {
  std::string path;                       // the timeseries.csv read
  std::vector<double> t_s;                // row time, increasing
  std::vector<double> u, v, r;            // body-frame velocity estimate (m/s, m/s, rad/s)
  std::vector<std::vector<double>> duty;  // [row][thruster], held until the next row
  std::vector<double> power_w;            // measured power; NaN where the row has none
  std::vector<double> voltage_v;          // measured terminal voltage; NaN where none
  // Measured current (A) and terminal energy (J, integral V I dt), NaN where the row has none;
  // empty when the log has no such column (the battery fit then uses P / V and integrates).
  std::vector<double> current_a, energy_j;
  std::vector<AllocationMode> mode;  // the configuration the row's duties were sent in
  std::size_t rows() const { return t_s.size(); }
};

// The allocation configuration of an agent activity ("transit", "holding_task", ...): DP for
// the holds and the operator's pause, the autopilot otherwise (the agent sends zero duties
// while starting, done or in emergency). False for a name the agent does not write.
bool allocation_mode_of(const std::string& activity, AllocationMode* mode);

// Reads DIRECTORY/timeseries.csv for a vessel with `thrusters` thrusters (duty_0 ... duty_{n-1}
// must all be there). Throws waverley::Error: kNotFound when the file cannot be opened,
// kParseError naming the file and line for a malformed row (a missing or non-numeric value in a
// column used, an unknown mode, a time that does not increase) and kInvalidField for a header
// without a needed column or with another number of duty columns. The columns I and E are
// optional. Rows with an empty u, v or r (the EKF not started) are skipped.
VehicleLog read_vehicle_log(const std::string& directory, std::size_t thrusters);

}  // namespace waverley::energy
