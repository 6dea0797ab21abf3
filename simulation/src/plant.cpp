#include "waverley/simulation/plant.hpp"

#include "waverley/energy_model/random.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/invalid.hpp"

#include <Eigen/LU>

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

protocol::Environment as_environment(const WeatherOptions& w) {
  protocol::Environment env;
  env.wind_speed_mps = w.wind_speed_mps;
  env.wind_from_deg = w.wind_from_deg;
  env.gust_mps = w.gust_std_mps;
  env.current_speed_mps = w.current_speed_mps;
  env.current_to_deg = w.current_to_deg;
  return env;
}

}  // namespace

WeatherOptions WeatherOptions::from(const protocol::Environment& env) {
  WeatherOptions w;
  w.wind_speed_mps = env.wind_speed_mps;
  w.wind_from_deg = env.wind_from_deg;
  w.gust_std_mps = env.gust_mps;
  w.current_speed_mps = env.current_speed_mps;
  w.current_to_deg = env.current_to_deg;
  return w;
}

bool WeatherOptions::IsValid(std::string* error) const {
  const std::pair<const char*, double> nonnegative[] = {
      {"weather.wind_speed_mps", wind_speed_mps},
      {"weather.gust_std_mps", gust_std_mps},
      {"weather.current_speed_mps", current_speed_mps}};
  for (const auto& [name, value] : nonnegative) {
    if (!(std::isfinite(value) && value >= 0.0)) {
      return invalid(error, std::string(name) + " must be finite and >= 0");
    }
  }
  if (!std::isfinite(wind_from_deg)) return invalid(error, "weather.wind_from_deg must be finite");
  if (!std::isfinite(current_to_deg))
    return invalid(error, "weather.current_to_deg must be finite");
  if (!(std::isfinite(gust_time_constant_s) && gust_time_constant_s > 0.0)) {
    return invalid(error, "weather.gust_time_constant_s must be finite and > 0");
  }
  return true;
}

bool PlantOptions::IsValid(std::string* error) const {
  if (!(std::isfinite(initial_x_m) && std::isfinite(initial_y_m))) {
    return invalid(error, "initial_x_m and initial_y_m must be finite");
  }
  if (!std::isfinite(initial_psi_rad)) return invalid(error, "initial_psi_rad must be finite");
  if (steps_per_second <= 0) return invalid(error, "steps_per_second must be > 0");
  if (!weather.IsValid(error) || !battery.IsValid(error) || !sensors.IsValid(error)) return false;
  for (int rate : {sensors.gps_rate_hz, sensors.imu_rate_hz, sensors.power_rate_hz}) {
    if (steps_per_second % rate != 0) {
      return invalid(error, "steps_per_second must be a multiple of every sensor rate (" +
                                std::to_string(rate) + " Hz)");
    }
  }
  return true;
}

SimulatedPlant::SimulatedPlant(const protocol::Vessel& vessel, PlantOptions options)
    : options_(validated(options)),
      hull_geometry_(vessel.hull),
      step_s_(1.0 / options_.steps_per_second),
      gust_(options_.weather.wind_speed_mps, options_.weather.gust_std_mps,
            options_.weather.gust_time_constant_s, step_s_, options_.seed, kGustStream),
      thrusters_(vessel, step_s_),
      battery_(true_capacity_j(vessel, options_), vessel.battery.nominal_voltage_v,
               options_.battery),
      sensors_(options_.sensors, options_.steps_per_second, options_.seed, kSensorStream) {
  const energy::SampleModel model = true_model(vessel, options_);
  hull_ = model.hull;
  power_scale_ = model.power_scale;
  hotel_w_ = model.hotel_w;
  mass_inverse_ = hull_.mass_matrix().inverse();

  environment_ = energy::EnvironmentState::nominal(as_environment(options_.weather));
  const double wind_to = energy::compass_to_enu(options_.weather.wind_from_deg + 180.0);
  wind_to_east_ = std::cos(wind_to);
  wind_to_north_ = std::sin(wind_to);
  environment_.wind_east = gust_.speed_mps() * wind_to_east_;
  environment_.wind_north = gust_.speed_mps() * wind_to_north_;
  current_east_ = environment_.current_east;
  current_north_ = environment_.current_north;

  state_.eta = {options_.initial_x_m, options_.initial_y_m,
                energy::wrap_angle(options_.initial_psi_rad)};
  state_.nu.setZero();
}

Eigen::Vector2d SimulatedPlant::wind_velocity() const {
  return {environment_.wind_east, environment_.wind_north};
}

Eigen::Vector2d SimulatedPlant::current_velocity() const { return {current_east_, current_north_}; }

void SimulatedPlant::write(const agent::ActuatorCommand& command) {
  if (command.power_save) {
    power_save_ = true;
    thrusters_.power_off();
    return;
  }
  thrusters_.command(command.mode, command.duty);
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
  while (step_ < last) advance_one_step(&frame);
  return frame;
}

void SimulatedPlant::advance_one_step(agent::SensorFrame* frame) {
  // Thrust (mean over the step, after the lag) and wind, held over the step.
  thrusters_.step();
  // The ESCs' current limit: no more thrust than the battery delivers above its supply floor.
  if (!battery_.depleted() && battery_.supply_floor_v() > 0.0) {
    const double available = battery_.power_at_voltage_w(battery_.supply_floor_v()) - hotel_w_;
    thrusters_.limit_power(std::max(0.0, available), power_scale_);
  }
  tau_ = thrusters_.body_force();
  const double wind = gust_.step();
  environment_.wind_east = wind * wind_to_east_;
  environment_.wind_north = wind * wind_to_north_;
  tau_wind_ = energy::wind_load(hull_geometry_, environment_, state_.eta[2], state_.nu);
  state_ = energy::rk4_step(hull_, mass_inverse_, state_, tau_, tau_wind_, current_east_,
                            current_north_, step_s_);

  // Electrical power at the terminals; a battery that cannot deliver browns the vessel out.
  power_w_ = 0.0;
  if (!battery_.depleted()) {
    const double demand = thrusters_.electrical_power_w(power_scale_) + hotel_w_;
    if (battery_.draw(demand, step_s_)) power_w_ = demand;
    if (battery_.depleted()) thrusters_.power_off();
  }
  ++step_;

  const bool gps = sensors_.gps_due(step_), imu = sensors_.imu_due(step_),
             power = sensors_.power_due(step_);
  if (!(gps || imu || power)) return;
  SensorTruth truth;
  truth.eta = state_.eta;
  truth.nu = state_.nu;
  truth.voltage_v = battery_.terminal_voltage_v();
  truth.current_a = battery_.current_a();
  if (gps) frame->gps.push_back(sensors_.gps(step_, truth));
  if (imu) {
    truth.nu_dot = energy::state_derivative(hull_, mass_inverse_, state_, tau_, tau_wind_,
                                            current_east_, current_north_)
                       .nu_dot;
    frame->imu.push_back(sensors_.imu(step_, truth));
  }
  if (power) frame->power.push_back(sensors_.power(step_, truth));
}

}  // namespace waverley::simulation
