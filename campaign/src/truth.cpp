#include "waverley/campaign/truth.hpp"

#include "waverley/energy_model/known_world.hpp"
#include "waverley/energy_model/random.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/invalid.hpp"

#include <cmath>

namespace waverley::campaign {
namespace {

// The weather draw's stream of the run's seed: apart from the plant's streams (0x5157 << 32 ..)
// and from the planner's sample indices.
constexpr std::uint64_t kWeatherStream = 0x5745'4154'0000ULL;

}  // namespace

bool WeatherCase::IsValid(std::string* error) const {
  if (!(std::isfinite(drift_wind_mps) && std::isfinite(drift_turn_deg))) {
    return invalid(error, "drift_wind_mps and drift_turn_deg must be finite");
  }
  if (kind == WeatherKind::kFile && !environment) {
    return invalid(error, "a weather file needs its environment");
  }
  return true;
}

RunTruth draw_truth(const protocol::Mission& mission, const WeatherCase& weather,
                    std::uint64_t seed, std::uint64_t run) {
  RunTruth truth;
  std::uint64_t state = seed ^ (run * 0x9e3779b97f4a7c15ULL);
  truth.plant_seed = energy::splitmix64(state);
  protocol::Environment mean = mission.environment;
  if (weather.kind == WeatherKind::kDrift) {
    mean.wind_speed_mps += weather.drift_wind_mps;
    mean.wind_from_deg += weather.drift_turn_deg;
  } else if (weather.kind == WeatherKind::kFile) {
    mean = *weather.environment;
  }
  truth.weather = energy::known_environment(
      energy::drawn_environment(mean, energy::draw_scenario(truth.plant_seed, kWeatherStream)));
  for (double* deg : {&truth.weather.wind_from_deg, &truth.weather.current_to_deg}) {
    *deg = std::fmod(std::fmod(*deg, 360.0) + 360.0, 360.0);
  }
  return truth;
}

std::uint64_t vehicle_seed(const RunTruth& truth, std::size_t vehicle) {
  if (vehicle == 0) return truth.plant_seed;
  std::uint64_t state = truth.plant_seed + vehicle;
  return energy::splitmix64(state);
}

}  // namespace waverley::campaign
