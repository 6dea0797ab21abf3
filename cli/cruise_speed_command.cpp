// `waverley cruise-speed`: the vessel's energy-optimal cruise speed in calm water (NLopt over the
// allowed speed range, minimising (P_propulsion(U) + P_hotel) / U), with a table of the energy
// per metre over that range so the operator sees how flat the optimum is.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "waverley/energy_model/cruise_speed.hpp"
#include "waverley/protocol/error.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <iostream>
#include <optional>
#include <string>

namespace waverley::cli {
namespace {

struct CruiseSpeedArguments {
  std::string vessel;
  std::optional<double> min_speed, max_speed;
  int points = 12;
};

void run_cruise_speed(const CruiseSpeedArguments& a) {
  const protocol::Vessel vessel = load_vessel(a.vessel);
  energy::CruiseSpeedOptions options;
  if (a.min_speed) {
    if (!(*a.min_speed > 0.0)) {
      throw Error(ErrorCode::kInvalidField, "expected a speed > 0", "--min-speed");
    }
    options.min_speed_mps = *a.min_speed;
  }
  if (a.max_speed) {
    const double lo = a.min_speed.value_or(0.0);
    if (!(*a.max_speed > lo)) {
      throw Error(ErrorCode::kInvalidField, "expected a speed above --min-speed and 0",
                  "--max-speed");
    }
    options.max_speed_mps = *a.max_speed;
  }
  const energy::CruiseSpeed best = energy::optimal_cruise_speed(vessel, options);

  // The range the optimiser searched (the same defaults as optimal_cruise_speed).
  const double lo = options.min_speed_mps > 0.0 ? options.min_speed_mps
                                                : std::max(vessel.control.min_speed_mps, 0.05);
  const double hi =
      options.max_speed_mps > 0.0 ? options.max_speed_mps : vessel.control.max_speed_mps;
  nlohmann::json table = nlohmann::json::array();
  for (int k = 0; k < a.points; ++k) {
    const double u = a.points == 1 ? lo : lo + (hi - lo) * k / (a.points - 1);
    const double j = energy::cruise_energy_per_m(vessel, u);
    table.push_back({{"speed_mps", u},
                     {"energy_per_m_j", j},
                     {"propulsion_w", j * u - best.hotel_w},
                     {"relative_to_optimum", j / best.energy_per_m_j}});
  }
  nlohmann::json out = {{"vessel", vessel.name},
                        {"speed_mps", best.speed_mps},
                        {"energy_per_m_j", best.energy_per_m_j},
                        {"propulsion_w", best.propulsion_w},
                        {"hotel_w", best.hotel_w},
                        {"total_w", best.propulsion_w + best.hotel_w},
                        {"at_bound", best.at_bound},
                        {"evaluations", best.evaluations},
                        {"range_mps", {lo, hi}},
                        {"table", table}};
  if (vessel.control.cruise_speed_mps > 0.0) {
    const double u = vessel.control.cruise_speed_mps;
    out["set_point"] = {{"speed_mps", u},
                        {"energy_per_m_j", energy::cruise_energy_per_m(vessel, u)}};
  }
  std::cout << out.dump(1) << "\n";
}

void add_cruise_speed_command(CLI::App& app) {
  const auto [c, args] = add_command<CruiseSpeedArguments>(
      app, "cruise-speed",
      "Energy-optimal cruise speed of a vessel in calm water: minimises (propulsion + hotel "
      "power) / speed over the vessel's allowed speeds; prints JSON with a J/m table",
      run_cruise_speed);
  c->add_option("--vessel", args->vessel, "Vessel preset (waverley-asv, otter) or JSON file")
      ->required();
  c->add_option("--min-speed", args->min_speed,
                "Lowest speed considered, m/s (default: the vessel's control.min_speed_mps)");
  c->add_option("--max-speed", args->max_speed,
                "Highest speed considered, m/s (default: the vessel's control.max_speed_mps)");
  c->add_option("--points", args->points, "Rows of the J/m table over the speed range")
      ->check(CLI::Range(1, 200))
      ->capture_default_str();
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("cruise-speed", add_cruise_speed_command);

}  // namespace waverley::cli
