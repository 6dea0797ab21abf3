// What one campaign run is flown in: a true vessel and a true weather, drawn once per run and
// flown by every policy (common random numbers). The vessel (hull, power scale, hotel load,
// battery capacity), the gusts and the sensor noise come from the plant's seed
// (simulation/plant.hpp); the weather's means from the campaign's weather case.
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/protocol/mission.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace waverley::campaign {

enum class WeatherKind {
  kForecast,  // one draw of the mission's forecast uncertainty: the forecast was right
  kDrift,     // outside it: the wind drift_wind_mps stronger and drift_turn_deg veered, then drawn
  kFile,      // the means and uncertainty of `environment` (a weather file), then drawn
};
inline constexpr core::EnumName<WeatherKind> kWeatherKindNames[] = {
    {WeatherKind::kForecast, "forecast"},
    {WeatherKind::kDrift, "drift"},
    {WeatherKind::kFile, "file"}};
constexpr const auto& enum_names(WeatherKind) { return kWeatherKindNames; }

struct WeatherCase {
  WeatherKind kind = WeatherKind::kForecast;
  // Drift: how far outside the forecast the real wind is (the calibration benchmark's drift).
  double drift_wind_mps = 2.0;
  double drift_turn_deg = 45.0;
  std::optional<protocol::Environment> environment;  // kFile only
  std::string file;                                  // kFile: where it came from (reports)

  bool IsValid(std::string* error) const;
};

struct RunTruth {
  std::uint64_t plant_seed = 1;   // the vessel, battery, gusts and sensor noise
  protocol::Environment weather;  // the real means (gust level included); no forecast error
};

// The truth of run `run` of a campaign seeded `seed`, for `mission`: a function of these alone,
// so that any process (thread, MPI rank) flying that run flies the same world.
RunTruth draw_truth(const protocol::Mission& mission, const WeatherCase& weather,
                    std::uint64_t seed, std::uint64_t run);

// The plant seed of the mission's vehicle `vehicle` in that run (each vehicle its own vessel
// draw, gusts and noise; vehicle 0 the run's own seed).
std::uint64_t vehicle_seed(const RunTruth& truth, std::size_t vehicle);

}  // namespace waverley::campaign
