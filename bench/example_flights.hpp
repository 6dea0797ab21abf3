// What the benchmarks that fly the example missions share: where an example is, how it is read
// (the presets resolved), and the truth's weather of a flight (the forecast's uncertainty drawn,
// optionally after a drift the planner was not told of).
#pragma once

#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cstdint>
#include <filesystem>
#include <string>

namespace waverley::bench {

// A mission file, or the example of that name (close, medium, long, rectangle).
inline std::string mission_path(const std::string& name) {
  if (std::filesystem::exists(name)) return name;
  return std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-" + name + ".geojson";
}

inline protocol::Mission read_example(const std::string& name) {
  protocol::MissionParseOptions parse;
  parse.resolve_vessel =
      protocol::default_vessel_resolver(WAVERLEY_SOURCE_DIR "/examples/missions");
  return protocol::parse_mission(protocol::read_json_file(mission_path(name)), parse);
}

struct WeatherCase {
  std::string name;
  double extra_wind_mps = 0.0, wind_turn_deg = 0.0;
};
// The calibration benchmark's drift: 2 m/s more wind from 45 degrees further round.
inline const WeatherCase kForecastWeather{"forecast", 0.0, 0.0};
inline const WeatherCase kDriftWeather{"drift", 2.0, 45.0};

// Flight `seed`'s real weather: the forecast (drifted by the case), its uncertainty drawn from a
// stream apart from the plant's (which draws the vessel from the same seed).
inline protocol::Environment true_weather(const protocol::Environment& forecast,
                                          const WeatherCase& c, std::uint64_t seed) {
  constexpr std::uint64_t kWeatherStream = 0x5745'4154'0000ULL;
  protocol::Environment truth = forecast;
  truth.wind_speed_mps += c.extra_wind_mps;
  truth.wind_from_deg += c.wind_turn_deg;
  return energy::drawn_environment(truth, energy::draw_scenario(seed, kWeatherStream));
}

}  // namespace waverley::bench
