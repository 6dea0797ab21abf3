#include "waverley/flight_model/route_flight.hpp"

#include "route_follower.hpp"

#include "waverley/agent/pilot.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/invalid.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

namespace waverley::flight {
namespace {

// The gusts of scenario k come from stream kGustStreams + k of the planner's seed: far above the
// scenario draws' streams (0 .. samples - 1) and below the simulator's (0x5157 << 32).
constexpr std::uint64_t kGustStreams = 0x4755'0000'0000ULL;

}  // namespace

bool FlightOptions::IsValid(std::string* why) const {
  if (!(std::isfinite(control_rate_hz) && control_rate_hz >= 0.0 && control_rate_hz <= 1000.0)) {
    return invalid(why, "control_rate_hz must be in [0, 1000] (0: the vessel's rate)");
  }
  if (physics_steps_per_tick < 1 || physics_steps_per_tick > 100) {
    return invalid(why, "physics_steps_per_tick must be in [1, 100]");
  }
  if (!(std::isfinite(max_leg_s) && max_leg_s > 0.0)) {
    return invalid(why, "max_leg_s must be finite and > 0");
  }
  return true;
}

const char* to_string(FlightStatus status) { return core::name_of(status).data(); }

double FlightResult::energy_j() const {
  double sum = 0.0;
  for (const LegFlight& leg : legs) sum += leg.energy_j;
  return sum;
}

double FlightResult::duration_s() const {
  double sum = 0.0;
  for (const LegFlight& leg : legs) sum += leg.duration_s;
  return sum;
}

FlightResult fly_route(const protocol::Vessel& vessel, const simulation::WorldSpec& world,
                       const energy::VesselState& start, std::span<const RouteStop> stops,
                       const FlightOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("FlightOptions: " + why);
  const double rate =
      options.control_rate_hz > 0.0 ? options.control_rate_hz : vessel.control.rate_hz;
  if (!(rate > 0.0)) throw std::invalid_argument("fly_route: the vessel has no control rate");
  const double dt = 1.0 / rate;
  const int substeps = options.physics_steps_per_tick;
  const double h = dt / substeps;

  FlightResult result;
  if (stops.empty()) return result;
  simulation::VesselPhysics physics(vessel, world, h, start);
  agent::Pilot pilot(vessel, options.los_law);
  detail::RouteFollower follower(pilot, stops, start.eta.head<2>());
  std::optional<NavigationError> error;
  if (options.navigation_error != nullptr && !options.navigation_error->empty()) {
    error.emplace(*options.navigation_error, dt, options.navigation_seed, options.navigation_stream,
                  options.navigation_from_start);
  }

  LegFlight leg;
  std::int64_t tick = 0, leg_start_tick = 0;
  auto end_leg = [&](bool finished) {
    leg.duration_s = static_cast<double>(tick - leg_start_tick) * dt;
    leg.finished = finished;
    leg.end = physics.state();
    result.legs.push_back(leg);
    leg = {};
    leg_start_tick = tick;
  };
  for (;;) {
    Eigen::Vector3d eta = physics.state().eta, nu = physics.state().nu;
    if (error) {
      const auto& e = error->step();
      eta += Eigen::Vector3d(e[0], e[1], e[2]);
      eta.z() = energy::wrap_angle(eta.z());
      nu += Eigen::Vector3d(e[3], e[4], e[5]);
    }
    const detail::RouteFollower::Tick step =
        follower.tick(static_cast<double>(tick) * dt, eta, nu, dt);
    if (step.leg_done) {
      end_leg(true);
      if (follower.finished()) return result;
    } else if (static_cast<double>(tick - leg_start_tick) * dt > options.max_leg_s) {
      end_leg(false);
      result.status = FlightStatus::kLegTimedOut;
      return result;
    }
    const agent::ThrustCommand& command = step.command;
    physics.command(command.mode,
                    std::span<const double>(command.duty.data(),
                                            static_cast<std::size_t>(command.duty.size())));
    for (int i = 0; i < substeps; ++i) {
      physics.step();
      leg.energy_j += physics.power_w() * h;
    }
    ++tick;
    if (physics.battery().depleted()) {
      end_leg(false);
      result.status = FlightStatus::kBatteryDepleted;
      return result;
    }
  }
}

simulation::WorldSpec scenario_world(const protocol::Vessel& vessel,
                                     const protocol::Environment& environment, std::uint64_t seed,
                                     std::uint64_t index) {
  const energy::ScenarioDraw draw = energy::draw_scenario(seed, index);
  simulation::WorldSpec w;
  w.vessel = energy::make_sample_model(vessel, environment, draw);
  w.weather = simulation::WeatherOptions::from(energy::drawn_environment(environment, draw));
  w.battery_capacity_j = vessel.battery.capacity_j;
  w.battery.draw_capacity = false;
  w.gust_seed = seed;
  w.gust_stream = kGustStreams + index;
  return w;
}

simulation::WorldSpec nominal_world(const protocol::Vessel& vessel,
                                    const protocol::Environment& environment) {
  simulation::WorldSpec w;
  w.vessel = energy::nominal_sample_model(vessel, environment);
  w.weather = simulation::WeatherOptions::from(environment);
  w.weather.wind_speed_mps = std::hypot(environment.wind_speed_mps, environment.gust_mps);
  w.weather.gust_std_mps = 0.0;
  w.battery_capacity_j = vessel.battery.capacity_j;
  w.battery.draw_capacity = false;
  return w;
}

energy::VesselState at_rest_facing(const Eigen::Vector2d& position, const Eigen::Vector2d& toward) {
  energy::VesselState s;
  const Eigen::Vector2d d = toward - position;
  s.eta = {position.x(), position.y(), d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0};
  return s;
}

}  // namespace waverley::flight
