// One possible world's vessel physics, without sensors: the hull (3-DOF, RK4), the thrusters
// (inverse command map, saturation, first-order lag), the ESCs' current limit at the battery's
// supply floor, the battery (open-circuit voltage, internal resistance, depletion), Gauss-Markov
// gusts on the wind speed and a constant current, advanced on a fixed step. The simulated plant
// puts noisy sensors on top of it (plant.hpp); the planner's flight model flies the agent's
// pilot on it with the coefficients of each Monte Carlo scenario (flight_model/), so that the
// plan and the simulated vehicle run the same physics.
#pragma once

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"
#include "waverley/simulation/battery.hpp"
#include "waverley/simulation/gust.hpp"
#include "waverley/simulation/thrusters.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string>

namespace waverley::simulation {

// The real weather (meteorological wind FROM, oceanographic current TO, compass degrees).
struct WeatherOptions {
  double wind_speed_mps = 0.0;  // mean, >= 0
  double wind_from_deg = 0.0;
  double gust_std_mps = 0.0;  // stationary std of the wind speed about its mean, >= 0
  // 8 s: the integral time scale of near-surface wind over a small lake, L/U with an integral
  // length of some tens of metres at 2-6 m/s (5-15 s). It is several times the trial hull's sway
  // and yaw time constants (about 1.5 s), so a gust loads the hull fully, and short against the
  // autopilot's integrators and a leg (minutes), so gusts do not average out within a task.
  double gust_time_constant_s = 8.0;  // > 0
  double current_speed_mps = 0.0;     // >= 0, constant
  double current_to_deg = 0.0;

  // The mean conditions of a mission's environment (its forecast taken as the truth).
  static WeatherOptions from(const protocol::Environment& env);
  bool IsValid(std::string* error) const;
};

// What the physics of one world are made of.
struct WorldSpec {
  energy::SampleModel vessel;  // hull, power-curve scale, hotel load (its environment unused)
  WeatherOptions weather;
  double battery_capacity_j = 0.0;  // > 0
  BatteryOptions battery;
  std::uint64_t gust_seed = 1, gust_stream = 0;  // the gust process's random stream
};

class VesselPhysics {
 public:
  // `step_s` is the fixed internal step. Throws std::invalid_argument for invalid weather,
  // battery options or step, and what ThrusterSet throws for invalid allocation configurations.
  VesselPhysics(const protocol::Vessel& vessel, const WorldSpec& world, double step_s,
                const energy::VesselState& initial);

  // A thruster command (azimuth configuration and per-thruster ESC duty; empty = all 0), held
  // from the next step on.
  void command(energy::AllocationMode mode, std::span<const double> duty);
  // All thrust 0 for good (the supervisor's emergency power save).
  void power_off();
  // Advances one step: thrust through the lag and the current limit, the gust, the wind load,
  // RK4 of the hull, and the battery delivering thrusters plus hotel load.
  void step();

  double step_s() const { return step_s_; }
  const energy::VesselState& state() const { return state_; }
  // Body force of the thrusters and wind load over the last step.
  const Eigen::Vector3d& tau() const { return tau_; }
  const Eigen::Vector3d& tau_wind() const { return tau_wind_; }
  // The state's derivative under the last step's loads (the IMU's accelerations).
  energy::StateDerivative derivative() const;
  // Air velocity (east, north) over ground now, m/s, and its speed.
  Eigen::Vector2d wind_velocity() const {
    return {environment_.wind_east, environment_.wind_north};
  }
  double wind_speed_mps() const { return gust_.speed_mps(); }
  Eigen::Vector2d current_velocity() const { return {current_east_, current_north_}; }
  // Electrical power at the battery terminals over the last step (thrusters + hotel), W.
  double power_w() const { return power_w_; }
  const ThrusterBank& thrusters() const { return thrusters_; }
  const Battery& battery() const { return battery_; }
  const energy::HullModel& hull() const { return hull_; }
  double power_scale() const { return power_scale_; }
  double hotel_w() const { return hotel_w_; }

 private:
  protocol::Hull hull_geometry_;  // windage areas for wind_load
  energy::HullModel hull_;
  Eigen::Matrix3d mass_inverse_;
  double power_scale_;
  double hotel_w_;
  double step_s_;
  energy::VesselState state_;
  Eigen::Vector3d tau_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_wind_ = Eigen::Vector3d::Zero();
  double wind_to_east_, wind_to_north_;  // unit vector the air moves along
  double current_east_, current_north_;
  energy::EnvironmentState environment_;
  double power_w_ = 0.0;
  GustProcess gust_;
  ThrusterBank thrusters_;
  Battery battery_;
};

}  // namespace waverley::simulation
