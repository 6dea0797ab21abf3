#include "waverley/simulation/plant.hpp"

#include "waverley/energy_model/random.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace waverley::simulation {
namespace {

// Streams of the plant's seed, one per random source, so that adding a source (or noise) does
// not change another's numbers.
constexpr std::uint64_t kCapacityStream = kTrueModelStream + 1;
constexpr std::uint64_t kGustStream = kTrueModelStream + 2;
constexpr std::uint64_t kSensorStream = kTrueModelStream + 3;

const PlantOptions& validated(const PlantOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SimulatedPlant: " + why);
  return options;
}

}  // namespace

energy::SampleModel true_model(const protocol::Vessel& vessel, const PlantOptions& options) {
  // The environment of the draw is discarded: the plant's weather is its own options.
  const protocol::Environment unused;
  if (!options.draw_true_model) return energy::nominal_sample_model(vessel, unused);
  return energy::make_sample_model(vessel, unused,
                                   energy::draw_scenario(options.seed, kTrueModelStream));
}

double true_capacity_j(const protocol::Vessel& vessel, const PlantOptions& options) {
  const protocol::Battery& b = vessel.battery;
  if (!options.battery.draw_capacity || !(b.capacity_std_j > 0.0)) return b.capacity_j;
  energy::Rng rng(options.seed, kCapacityStream);
  // Truncated far below any plausible draw, only to keep the capacity positive.
  return std::max(0.01 * b.capacity_j, b.capacity_j + b.capacity_std_j * rng.normal());
}

namespace {

WorldSpec true_world(const protocol::Vessel& vessel, const PlantOptions& options) {
  WorldSpec w;
  w.vessel = true_model(vessel, options);
  w.weather = options.weather;
  w.battery_capacity_j = true_capacity_j(vessel, options);
  w.battery = options.battery;
  w.gust_seed = options.seed;
  w.gust_stream = kGustStream;
  return w;
}

energy::VesselState initial_state(const PlantOptions& options) {
  energy::VesselState s;
  s.eta = {options.initial_x_m, options.initial_y_m, options.initial_psi_rad};
  return s;
}

}  // namespace

bool PlantOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(initial_x_m) && std::isfinite(initial_y_m))) {
    return invalid(error, "initial_x_m and initial_y_m must be finite");
  }
  if (!std::isfinite(initial_psi_rad)) return invalid(error, "initial_psi_rad must be finite");
  if (steps_per_second <= 0) return invalid(error, "steps_per_second must be > 0");
  if (!weather.IsValid(error) || !battery.IsValid(error) || !sensors.IsValid(error)) return false;
  for (int rate : {sensors.gps_rate_hz, sensors.imu_rate_hz, sensors.power_rate_hz,
                   std::max(sensors.wind_rate_hz, 1)}) {
    if (steps_per_second % rate != 0) {
      return invalid(error, "steps_per_second must be a multiple of every sensor rate (" +
                                std::to_string(rate) + " Hz)");
    }
  }
  return true;
}

SimulatedPlant::SimulatedPlant(const protocol::Vessel& vessel, PlantOptions options)
    : options_(validated(options)),
      physics_(vessel, true_world(vessel, options_), 1.0 / options_.steps_per_second,
               initial_state(options_)),
      sensors_(options_.sensors, options_.steps_per_second, options_.seed, kSensorStream) {}

void SimulatedPlant::write(const agent::ActuatorCommand& command) {
  if (command.power_save) {
    power_save_ = true;
    physics_.power_off();
    return;
  }
  physics_.command(command.mode, command.duty);
}

agent::SensorFrame SimulatedPlant::read(double t_s) {
  agent::SensorFrame frame;
  if (!std::isfinite(t_s)) throw std::invalid_argument("SimulatedPlant::read: non-finite time");
  // The last step at or before t (a tolerance for t computed as k * 0.05 landing an ulp short).
  const double target = std::floor(t_s * options_.steps_per_second + 1e-6);
  if (target > 9.0e15) throw std::invalid_argument("SimulatedPlant::read: time out of range");
  const auto last = static_cast<std::int64_t>(target);
  if (last <= step_) return frame;
  // One allocation per list and read, none per step.
  const std::int64_t steps = last - step_;
  frame.gps.reserve(static_cast<std::size_t>(steps / sensors_.gps_every() + 1));
  frame.imu.reserve(static_cast<std::size_t>(steps / sensors_.imu_every() + 1));
  frame.power.reserve(static_cast<std::size_t>(steps / sensors_.power_every() + 1));
  if (sensors_.wind_every() > 0) {
    frame.wind.reserve(static_cast<std::size_t>(steps / sensors_.wind_every() + 1));
  }
  while (step_ < last) advance_one_step(&frame);
  return frame;
}

void SimulatedPlant::advance_one_step(agent::SensorFrame* frame) {
  physics_.step();
  ++step_;

  const bool gps = sensors_.gps_due(step_), imu = sensors_.imu_due(step_),
             power = sensors_.power_due(step_), wind = sensors_.wind_due(step_);
  if (!(gps || imu || power || wind)) return;
  SensorTruth truth;
  truth.eta = physics_.state().eta;
  truth.nu = physics_.state().nu;
  truth.voltage_v = physics_.battery().terminal_voltage_v();
  truth.current_a = physics_.battery().current_a();
  if (gps) frame->gps.push_back(sensors_.gps(step_, truth));
  if (imu) {
    truth.nu_dot = physics_.derivative().nu_dot;
    frame->imu.push_back(sensors_.imu(step_, truth));
  }
  if (power) frame->power.push_back(sensors_.power(step_, truth));
  if (wind) {
    truth.wind_mps = physics_.wind_velocity();
    frame->wind.push_back(sensors_.wind(step_, truth));
  }
}

}  // namespace waverley::simulation
