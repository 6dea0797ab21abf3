#include "waverley/energy_model/vehicle_log.hpp"

#include "waverley/protocol/csv.hpp"
#include "waverley/protocol/error.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>

namespace waverley::energy {
namespace {

// The whole field as a finite number; nothing for an empty field.
std::optional<double> parse_number(const std::string& field, bool* bad) {
  *bad = false;
  if (field.empty()) return std::nullopt;
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc() || ptr != end || !std::isfinite(value)) {
    *bad = true;
    return std::nullopt;
  }
  return value;
}

}  // namespace

bool allocation_mode_of(const std::string& activity, AllocationMode* mode) {
  static const std::map<std::string, AllocationMode, std::less<>> modes = {
      {"starting", AllocationMode::kAutopilot},
      {"transit", AllocationMode::kAutopilot},
      {"returning_home", AllocationMode::kAutopilot},
      {"goto", AllocationMode::kAutopilot},
      {"done", AllocationMode::kAutopilot},
      {"emergency", AllocationMode::kAutopilot},
      {"holding_task", AllocationMode::kDynamicPositioning},
      {"holding_for_replan", AllocationMode::kDynamicPositioning},
      {"paused", AllocationMode::kDynamicPositioning}};
  const auto it = modes.find(activity);
  if (it == modes.end()) return false;
  *mode = it->second;
  return true;
}

VehicleLog read_vehicle_log(const std::string& directory, std::size_t thrusters) {
  VehicleLog log;
  log.path = (std::filesystem::path(directory) / "timeseries.csv").string();
  std::ifstream in(log.path);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open " + log.path);
  std::string line;
  if (!std::getline(in, line)) {
    throw Error(ErrorCode::kParseError, log.path + " is empty: expected a header line");
  }
  const std::vector<std::string> header = protocol::split_csv_line(line);
  std::map<std::string, std::size_t, std::less<>> column;
  for (std::size_t i = 0; i < header.size(); ++i) column.emplace(header[i], i);
  const auto need = [&](const std::string& name) {
    const auto it = column.find(name);
    if (it == column.end()) {
      throw Error(ErrorCode::kInvalidField, log.path + ": the header has no column \"" + name +
                                                "\" (expected the agent's timeseries.csv columns)");
    }
    return it->second;
  };
  const std::size_t t = need("t"), u = need("u"), v = need("v"), r = need("r");
  const std::size_t p = need("P"), voltage = need("V"), mode = need("mode");
  // Older logs and other vehicles' may lack these two: the battery fit can do without.
  const auto optional_column = [&](const std::string& name) -> std::optional<std::size_t> {
    const auto it = column.find(name);
    if (it == column.end()) return std::nullopt;
    return it->second;
  };
  const std::optional<std::size_t> current = optional_column("I"), energy = optional_column("E");
  std::vector<std::size_t> duty;
  for (std::size_t i = 0; i < thrusters; ++i) duty.push_back(need("duty_" + std::to_string(i)));
  if (column.count("duty_" + std::to_string(thrusters)) > 0) {
    throw Error(ErrorCode::kInvalidField, log.path + ": more duty columns than the vessel's " +
                                              std::to_string(thrusters) + " thrusters");
  }

  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line == "\r") continue;
    const std::vector<std::string> fields = protocol::split_csv_line(line);
    const auto where = [&](const std::string& name) {
      return log.path + " line " + std::to_string(number) + ", column \"" + name + "\"";
    };
    if (fields.size() != header.size()) {
      throw Error(ErrorCode::kParseError, log.path + " line " + std::to_string(number) + ": " +
                                              std::to_string(fields.size()) +
                                              " fields, the header has " +
                                              std::to_string(header.size()));
    }
    const auto number_at = [&](std::size_t index, bool required) -> std::optional<double> {
      bool bad = false;
      const auto value = parse_number(fields[index], &bad);
      if (bad || (required && !value)) {
        throw Error(ErrorCode::kParseError, where(header[index]) + ": expected a finite number");
      }
      return value;
    };
    const double time = *number_at(t, true);
    const auto uu = number_at(u, false), vv = number_at(v, false), rr = number_at(r, false);
    if (!uu || !vv || !rr) continue;  // no velocity estimate yet
    if (!log.t_s.empty() && !(time > log.t_s.back())) {
      throw Error(ErrorCode::kParseError, where("t") + ": time does not increase");
    }
    AllocationMode m = AllocationMode::kAutopilot;
    if (!allocation_mode_of(fields[mode], &m)) {
      throw Error(ErrorCode::kParseError,
                  where("mode") + ": unknown mode \"" + fields[mode] +
                      "\" (expected an agent activity: transit, holding_task, ...)");
    }
    std::vector<double> duties;
    for (std::size_t i = 0; i < thrusters; ++i) {
      duties.push_back(number_at(duty[i], false).value_or(0.0));
    }
    log.t_s.push_back(time);
    log.u.push_back(*uu);
    log.v.push_back(*vv);
    log.r.push_back(*rr);
    log.duty.push_back(std::move(duties));
    log.power_w.push_back(number_at(p, false).value_or(std::numeric_limits<double>::quiet_NaN()));
    log.voltage_v.push_back(
        number_at(voltage, false).value_or(std::numeric_limits<double>::quiet_NaN()));
    const double none = std::numeric_limits<double>::quiet_NaN();
    if (current) log.current_a.push_back(number_at(*current, false).value_or(none));
    if (energy) log.energy_j.push_back(number_at(*energy, false).value_or(none));
    log.mode.push_back(m);
  }
  return log;
}

}  // namespace waverley::energy
