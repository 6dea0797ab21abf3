// Shared helpers for the simulation tests: the compiled-in vessel presets and a calm, noiseless,
// nominal plant configuration.
#pragma once

#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/vessel.hpp"
#include "waverley/simulation/plant.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace waverley::simulation::test {

// The plant's default internal step (120 steps per second).
inline constexpr double kStep = 1.0 / 120.0;

inline protocol::Vessel preset(const std::string& name) {
  return protocol::parse_vessel(protocol::default_vessel_resolver()(name), name);
}

// Nominal vessel, no weather, no noise, exact capacity.
inline PlantOptions ideal_options() {
  PlantOptions o;
  o.draw_true_model = false;
  o.battery.draw_capacity = false;
  o.sensors.noise_scale = 0.0;
  return o;
}

inline agent::ActuatorCommand command(
    std::vector<double> duty, energy::AllocationMode mode = energy::AllocationMode::kAutopilot) {
  agent::ActuatorCommand c;
  c.mode = mode;
  c.duty = std::move(duty);
  return c;
}

// Runs the plant at the 20 Hz control rate from its present time for `seconds`, with the same
// command every tick; returns every sample.
inline agent::SensorFrame run(SimulatedPlant& plant, const agent::ActuatorCommand& cmd,
                              double seconds) {
  agent::SensorFrame all;
  const long start = std::lround(plant.time_s() * 20.0);
  const long ticks = std::lround(seconds * 20.0);
  for (long k = 1; k <= ticks; ++k) {
    plant.write(cmd);
    agent::SensorFrame f = plant.read(static_cast<double>(start + k) * 0.05);
    all.gps.insert(all.gps.end(), f.gps.begin(), f.gps.end());
    all.imu.insert(all.imu.end(), f.imu.begin(), f.imu.end());
    all.power.insert(all.power.end(), f.power.begin(), f.power.end());
  }
  return all;
}

struct Stats {
  double mean = 0.0;
  double std = 0.0;
};
inline Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.std += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(x.size() - 1));
  return s;
}

}  // namespace waverley::simulation::test
