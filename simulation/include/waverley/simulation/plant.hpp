// The simulated vessel behind the agent's VehicleIo: the "real world" the onboard loop drives in
// simulation. One plant is one possible world, fixed by its seed:
//  - the true hull, thruster power scale and hotel load are drawn once from the planner's own
//    uncertainty (draw_scenario on a stream the planner's samples never use, make_sample_model),
//    so the planner's model is wrong the way its Monte Carlo says it may be; the battery's usable
//    capacity is drawn from the vessel's capacity spread;
//  - the weather is the plant's options (the real weather), not a forecast draw: a mean wind with
//    Gauss-Markov gusts on its speed (GustProcess) and a constant current;
//  - the thrusters follow the commanded duties through the inverted command map, saturation and a
//    first-order lag (ThrusterBank); the battery sags under load (Battery); the sensors sample
//    with noise (SensorSuite).
// The physics advance on a fixed internal step (1/120 s by default, so that the 30, 10 and 5 Hz
// sensors land on steps) with energy_model's rk4_step; thrust and wind are held over a step.
// read(t) advances to the last step at or before t (the plant is at most one step behind t) and
// returns the samples produced on the way. Everything is deterministic for a seed.
#pragma once

#include "waverley/agent/vehicle_io.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"
#include "waverley/simulation/battery.hpp"
#include "waverley/simulation/gust.hpp"
#include "waverley/simulation/sensors.hpp"
#include "waverley/simulation/thrusters.hpp"

#include <Eigen/Core>

#include <cstdint>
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

struct PlantOptions {
  std::uint64_t seed = 1;
  // true: the hull, power scale and hotel load are one draw from the planner's uncertainty;
  // false: the nominal (identified) vessel.
  bool draw_true_model = true;
  // Initial pose in local ENU metres / radians from east (at rest).
  double initial_x_m = 0.0;
  double initial_y_m = 0.0;
  double initial_psi_rad = 0.0;
  // Internal steps per second: a multiple of every sensor rate (120 = lcm of 30, 10 and 5, and of
  // the 20 Hz control loop, so that commands also take effect on a step).
  int steps_per_second = 120;
  WeatherOptions weather;
  BatteryOptions battery;
  SensorOptions sensors;

  bool IsValid(std::string* error) const;
};

// The draw's stream: far above any planner sample index, so the true vessel is independent of
// the planner's scenarios for the same seed.
inline constexpr std::uint64_t kTrueModelStream = 0x5157'0000'0000ULL;

class SimulatedPlant final : public agent::VehicleIo {
 public:
  // Throws std::invalid_argument on invalid options, and what ThrusterSet throws for a vessel
  // whose allocation configurations are invalid.
  explicit SimulatedPlant(const protocol::Vessel& vessel, PlantOptions options = {});

  agent::SensorFrame read(double t_s) override;
  // Holds from the next internal step on. power_save latches: all thrust 0 for good.
  void write(const agent::ActuatorCommand& command) override;

  // Truth, for tests and logs.
  double time_s() const { return static_cast<double>(step_) * step_s_; }
  const energy::VesselState& state() const { return state_; }
  const Eigen::Vector3d& eta() const { return state_.eta; }
  const Eigen::Vector3d& nu() const { return state_.nu; }
  // Air velocity (east, north) over ground now, m/s, and its speed.
  Eigen::Vector2d wind_velocity() const;
  double wind_speed_mps() const { return gust_.speed_mps(); }
  Eigen::Vector2d current_velocity() const;
  // Electrical power at the battery terminals over the last step (thrusters + hotel), W.
  double power_w() const { return power_w_; }
  const ThrusterBank& thrusters() const { return thrusters_; }
  const Battery& battery() const { return battery_; }
  // The true vessel: hull coefficients, thruster power scale and hotel load.
  const energy::HullModel& true_hull() const { return hull_; }
  double true_power_scale() const { return power_scale_; }
  double true_hotel_w() const { return hotel_w_; }
  // The agent commanded the emergency power save (motors off for good, hotel load on).
  bool power_save() const { return power_save_; }
  const PlantOptions& options() const { return options_; }

 private:
  void advance_one_step(agent::SensorFrame* frame);

  PlantOptions options_;
  protocol::Hull hull_geometry_;  // windage areas for wind_load
  energy::HullModel hull_;
  Eigen::Matrix3d mass_inverse_;
  double power_scale_ = 1.0;
  double hotel_w_ = 0.0;
  double step_s_;
  std::int64_t step_ = 0;
  energy::VesselState state_;
  Eigen::Vector3d tau_ = Eigen::Vector3d::Zero();       // thrust over the last step
  Eigen::Vector3d tau_wind_ = Eigen::Vector3d::Zero();  // wind load over the last step
  double wind_to_east_, wind_to_north_;                 // unit vector the air moves along
  double current_east_, current_north_;
  energy::EnvironmentState environment_;
  double power_w_ = 0.0;
  bool power_save_ = false;
  GustProcess gust_;
  ThrusterBank thrusters_;
  Battery battery_;
  SensorSuite sensors_;
};

}  // namespace waverley::simulation
