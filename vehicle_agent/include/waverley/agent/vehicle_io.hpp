// The vehicle as the onboard loop sees it: sensor samples in, thruster commands out. A hardware
// driver (ESCs, GPS, IMU, power sensor) and the simulated plant implement the same interface, so
// that the loop, the supervisor and the logs are the same code in the water and in simulation.
//
// Frames and units are the agent's: local ENU metres about the mission home (x east, y north),
// heading psi in radians from east, counter-clockwise; body frame Forward-Port-Up. A driver
// converts from the sensors' own (lat/lon, compass degrees) before handing samples over.
#pragma once

#include "waverley/energy_model/thruster_set.hpp"

#include <Eigen/Core>

#include <vector>

namespace waverley::agent {

struct GpsFix {
  double t_s = 0.0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // x east, y north
};

struct ImuSample {
  double t_s = 0.0;
  double heading_rad = 0.0;   // psi, ENU
  double yaw_rate_rps = 0.0;  // r
  // Body-frame specific force in the horizontal plane (gravity removed): a_x = u' - r v,
  // a_y = v' + r u.
  Eigen::Vector2d accel_mps2 = Eigen::Vector2d::Zero();
};

struct PowerSample {
  double t_s = 0.0;
  double voltage_v = 0.0;  // battery terminal voltage
  double current_a = 0.0;  // battery current, positive discharging
};

// A weather station's true wind (a compensated anemometer: its own GNSS and compass take the
// vessel's motion out, as marine ultrasonic stations report it): the air's velocity over ground.
struct WindSample {
  double t_s = 0.0;
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // east, north: where the air moves to
};

// What the sensors produced since the previous read, each list in time order. A vehicle without
// an anemometer produces no wind samples.
struct SensorFrame {
  std::vector<GpsFix> gps;
  std::vector<ImuSample> imu;
  std::vector<PowerSample> power;
  std::vector<WindSample> wind;
};

struct ActuatorCommand {
  // The azimuth configuration the thrusters are turned to (autopilot or DP angles).
  energy::AllocationMode mode = energy::AllocationMode::kAutopilot;
  std::vector<double> duty;  // per thruster, [-1, 1]; empty = all 0
  bool power_save = false;   // emergency: motors off for good, beacon and telemetry only
};

class VehicleIo {
 public:
  virtual ~VehicleIo() = default;
  // The samples produced up to time t_s (seconds since the agent started; non-decreasing across
  // calls). A simulated plant advances its physics to t_s under the last command.
  virtual SensorFrame read(double t_s) = 0;
  // Holds until the next write.
  virtual void write(const ActuatorCommand& command) = 0;
};

}  // namespace waverley::agent
