// The vessel's sensors, sampling the true state with white Gaussian noise at fixed rates:
// GPS position (u-blox LEA-6H, 5 Hz), IMU heading, yaw rate and body accelerations (UM7, 30 Hz),
// battery voltage and current (10 Hz), and a compensated anemometer's true wind (2 Hz, an
// ultrasonic marine weather station's rate; 0 = no anemometer). Rates and power-sensor sigmas are
// the trial vehicle's (VESSELS.md §1); the GPS, heading, yaw-rate and accelerometer sigmas are
// assumptions, the same numbers as the onboard EKF's defaults; the wind sigma is an assumption of
// the class of a small ultrasonic station on a moving hull (its datasheets quote about 0.5 m/s or 5
// %). The anemometer's noise is drawn from a stream of its own, so that adding it leaves every
// other sensor's samples as they were. Sample k of a sensor is at exactly k / rate seconds.
// Heading-bias fault: from heading_bias_start_s on the IMU heading reads heading_bias_rad high
// (the magnetic interference seen in the trials); 0 = no fault.
#pragma once

#include "waverley/agent/vehicle_io.hpp"
#include "waverley/energy_model/random.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <string>

namespace waverley::simulation {

struct SensorOptions {
  int gps_rate_hz = 5;
  int imu_rate_hz = 30;
  int power_rate_hz = 10;
  int wind_rate_hz = 2;            // 0: no anemometer
  double gps_std_m = 1.5;          // per axis (assumed; LEA-6H CEP 2.5 m)
  double heading_std_rad = 0.035;  // ~2 deg (assumed, UM7 class)
  double yaw_rate_std_rps = 0.01;  // (assumed)
  double accel_std_mps2 = 0.05;    // per axis (assumed)
  double voltage_std_v = 0.01;     // measured (trial power sensor)
  double current_std_a = 0.008;    // measured (trial power sensor)
  double wind_std_mps = 0.4;       // per axis (assumed)
  // Multiplies every sigma: 0 = noiseless (tests), 1 = the numbers above.
  double noise_scale = 1.0;
  double heading_bias_rad = 0.0;      // fault: added to the IMU heading; 0 = no fault
  double heading_bias_start_s = 0.0;  // from this time on

  bool IsValid(std::string* error) const;
};

// What the sensors look at, at one instant.
struct SensorTruth {
  Eigen::Vector3d eta = Eigen::Vector3d::Zero();
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();
  Eigen::Vector3d nu_dot = Eigen::Vector3d::Zero();
  double voltage_v = 0.0;
  double current_a = 0.0;
  Eigen::Vector2d wind_mps = Eigen::Vector2d::Zero();  // air velocity over ground (east, north)
};

class SensorSuite {
 public:
  // `steps_per_second`: the plant's internal rate, a multiple of every sensor rate.
  SensorSuite(const SensorOptions& options, int steps_per_second, std::uint64_t seed,
              std::uint64_t stream);

  // Which sensors sample at internal step `step` (time step / steps_per_second).
  bool gps_due(std::int64_t step) const { return step % gps_every_ == 0; }
  bool imu_due(std::int64_t step) const { return step % imu_every_ == 0; }
  bool power_due(std::int64_t step) const { return step % power_every_ == 0; }
  bool wind_due(std::int64_t step) const { return wind_every_ > 0 && step % wind_every_ == 0; }
  // Internal steps between two samples of each sensor.
  std::int64_t gps_every() const { return gps_every_; }
  std::int64_t imu_every() const { return imu_every_; }
  std::int64_t power_every() const { return power_every_; }
  std::int64_t wind_every() const { return wind_every_; }  // 0: no anemometer

  // The samples at step `step` (call only when due; noise is drawn in this order).
  agent::GpsFix gps(std::int64_t step, const SensorTruth& truth);
  agent::ImuSample imu(std::int64_t step, const SensorTruth& truth);
  agent::PowerSample power(std::int64_t step, const SensorTruth& truth);
  agent::WindSample wind(std::int64_t step, const SensorTruth& truth);

  const SensorOptions& options() const { return options_; }

 private:
  double noise(double sigma) { return sigma == 0.0 ? 0.0 : sigma * rng_.normal(); }

  SensorOptions options_;
  double scale_;
  std::int64_t gps_every_, imu_every_, power_every_, wind_every_;
  energy::Rng rng_, wind_rng_;
};

}  // namespace waverley::simulation
