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
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/vessel.hpp"
#include "waverley/simulation/battery.hpp"
#include "waverley/simulation/sensors.hpp"
#include "waverley/simulation/thrusters.hpp"
#include "waverley/simulation/vessel_physics.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace waverley::simulation {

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

// The plant's truth for `options` (its seed, draw_true_model and battery.draw_capacity): the
// hull, power scale and hotel load, and the battery's usable capacity. What a planner told the
// truth would plan with (campaigns' hindsight policy).
energy::SampleModel true_model(const protocol::Vessel& vessel, const PlantOptions& options);
double true_capacity_j(const protocol::Vessel& vessel, const PlantOptions& options);

class SimulatedPlant final : public agent::VehicleIo {
 public:
  // Throws std::invalid_argument on invalid options, and what ThrusterSet throws for a vessel
  // whose allocation configurations are invalid.
  explicit SimulatedPlant(const protocol::Vessel& vessel, PlantOptions options = {});

  agent::SensorFrame read(double t_s) override;
  // Holds from the next internal step on. power_save latches: all thrust 0 for good.
  void write(const agent::ActuatorCommand& command) override;

  // Truth, for tests and logs.
  double time_s() const { return static_cast<double>(step_) * physics_.step_s(); }
  const energy::VesselState& state() const { return physics_.state(); }
  const Eigen::Vector3d& eta() const { return physics_.state().eta; }
  const Eigen::Vector3d& nu() const { return physics_.state().nu; }
  // Air velocity (east, north) over ground now, m/s, and its speed.
  Eigen::Vector2d wind_velocity() const { return physics_.wind_velocity(); }
  double wind_speed_mps() const { return physics_.wind_speed_mps(); }
  Eigen::Vector2d current_velocity() const { return physics_.current_velocity(); }
  // Electrical power at the battery terminals over the last step (thrusters + hotel), W.
  double power_w() const { return physics_.power_w(); }
  const ThrusterBank& thrusters() const { return physics_.thrusters(); }
  const Battery& battery() const { return physics_.battery(); }
  // The true vessel: hull coefficients, thruster power scale and hotel load.
  const energy::HullModel& true_hull() const { return physics_.hull(); }
  double true_power_scale() const { return physics_.power_scale(); }
  double true_hotel_w() const { return physics_.hotel_w(); }
  // The agent commanded the emergency power save (motors off for good, hotel load on).
  bool power_save() const { return power_save_; }
  const PlantOptions& options() const { return options_; }

 private:
  void advance_one_step(agent::SensorFrame* frame);

  PlantOptions options_;
  VesselPhysics physics_;
  std::int64_t step_ = 0;
  bool power_save_ = false;
  SensorSuite sensors_;
};

}  // namespace waverley::simulation
