#include "waverley/simulation/vessel_physics.hpp"

#include "waverley/protocol/invalid.hpp"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace waverley::simulation {
namespace {

// The fields WeatherOptions shares with protocol::Environment, listed once for both directions:
// `pair(weather field, environment field)` for each.
template <typename Weather, typename Environment, typename Pair>
void weather_fields(Weather& w, Environment& e, Pair pair) {
  pair(w.wind_speed_mps, e.wind_speed_mps);
  pair(w.wind_from_deg, e.wind_from_deg);
  pair(w.gust_std_mps, e.gust_mps);
  pair(w.current_speed_mps, e.current_speed_mps);
  pair(w.current_to_deg, e.current_to_deg);
}

protocol::Environment as_environment(const WeatherOptions& w) {
  protocol::Environment env;
  weather_fields(w, env, [](const double& from, double& to) { to = from; });
  return env;
}

const WorldSpec& validated(const WorldSpec& world, double step_s) {
  std::string why;
  if (!world.weather.IsValid(&why)) throw std::invalid_argument("VesselPhysics: " + why);
  if (!(std::isfinite(step_s) && step_s > 0.0)) {
    throw std::invalid_argument("VesselPhysics: step_s must be finite and > 0");
  }
  return world;
}

// The vessel's battery with the world's capacity (the plant's truth, or the planner's).
energy::BatteryModel battery_with_capacity(const protocol::Vessel& vessel, double capacity_j) {
  energy::BatteryModel model = energy::battery_model(vessel.battery);
  model.capacity_j = capacity_j;
  return model;
}

}  // namespace

WeatherOptions WeatherOptions::from(const protocol::Environment& env) {
  WeatherOptions w;
  weather_fields(w, env, [](double& to, const double& from) { to = from; });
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
  if (!std::isfinite(current_to_deg)) {
    return invalid(error, "weather.current_to_deg must be finite");
  }
  if (!(std::isfinite(gust_time_constant_s) && gust_time_constant_s > 0.0)) {
    return invalid(error, "weather.gust_time_constant_s must be finite and > 0");
  }
  return true;
}

VesselPhysics::VesselPhysics(const protocol::Vessel& vessel, const WorldSpec& world, double step_s,
                             const energy::VesselState& initial)
    : hull_geometry_(vessel.hull),
      hull_(validated(world, step_s).vessel.hull),
      mass_inverse_(hull_.mass_matrix().inverse()),
      power_scale_(world.vessel.power_scale),
      hotel_w_(world.vessel.hotel_w),
      step_s_(step_s),
      state_(initial),
      gust_(world.weather.wind_speed_mps, world.weather.gust_std_mps,
            world.weather.gust_time_constant_s, step_s, world.gust_seed, world.gust_stream),
      thrusters_(vessel, step_s),
      battery_(battery_with_capacity(vessel, world.battery_capacity_j), world.battery) {
  environment_ = energy::EnvironmentState::nominal(as_environment(world.weather));
  const double wind_to = energy::compass_to_enu(world.weather.wind_from_deg + 180.0);
  wind_to_east_ = std::cos(wind_to);
  wind_to_north_ = std::sin(wind_to);
  environment_.wind_east = gust_.speed_mps() * wind_to_east_;
  environment_.wind_north = gust_.speed_mps() * wind_to_north_;
  current_east_ = environment_.current_east;
  current_north_ = environment_.current_north;
  state_.eta.z() = energy::wrap_angle(state_.eta.z());
}

void VesselPhysics::command(energy::AllocationMode mode, std::span<const double> duty) {
  thrusters_.command(mode, duty);
}

void VesselPhysics::power_off() { thrusters_.power_off(); }

void VesselPhysics::step() {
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
}

energy::StateDerivative VesselPhysics::derivative() const {
  return energy::state_derivative(hull_, mass_inverse_, state_, tau_, tau_wind_, current_east_,
                                  current_north_);
}

}  // namespace waverley::simulation
