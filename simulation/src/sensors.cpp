#include "waverley/simulation/sensors.hpp"

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace waverley::simulation {
namespace {
// The anemometer's stream, apart from the other sensors' (see the header).
constexpr std::uint64_t kWindStreamOffset = 0x57494e44;  // "WIND"
}  // namespace

bool SensorOptions::IsValid(std::string* error) const {
  const std::pair<const char*, int> rates[] = {{"sensors.gps_rate_hz", gps_rate_hz},
                                               {"sensors.imu_rate_hz", imu_rate_hz},
                                               {"sensors.power_rate_hz", power_rate_hz}};
  for (const auto& [name, rate] : rates) {
    if (rate <= 0) return invalid(error, std::string(name) + " must be > 0");
  }
  if (wind_rate_hz < 0) return invalid(error, "sensors.wind_rate_hz must be >= 0 (0: none)");
  const std::pair<const char*, double> sigmas[] = {{"sensors.gps_std_m", gps_std_m},
                                                   {"sensors.heading_std_rad", heading_std_rad},
                                                   {"sensors.yaw_rate_std_rps", yaw_rate_std_rps},
                                                   {"sensors.accel_std_mps2", accel_std_mps2},
                                                   {"sensors.voltage_std_v", voltage_std_v},
                                                   {"sensors.current_std_a", current_std_a},
                                                   {"sensors.wind_std_mps", wind_std_mps},
                                                   {"sensors.noise_scale", noise_scale}};
  for (const auto& [name, sigma] : sigmas) {
    if (!(std::isfinite(sigma) && sigma >= 0.0)) {
      return invalid(error, std::string(name) + " must be finite and >= 0");
    }
  }
  if (!std::isfinite(heading_bias_rad))
    return invalid(error, "sensors.heading_bias_rad must be finite");
  if (std::isnan(heading_bias_start_s))
    return invalid(error, "sensors.heading_bias_start_s is NaN");
  return true;
}

SensorSuite::SensorSuite(const SensorOptions& options, int steps_per_second, std::uint64_t seed,
                         std::uint64_t stream)
    : options_(options),
      scale_(options.noise_scale),
      rng_(seed, stream),
      wind_rng_(seed, stream + kWindStreamOffset) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("SensorSuite: " + why);
  for (int rate : {options.gps_rate_hz, options.imu_rate_hz, options.power_rate_hz,
                   std::max(options.wind_rate_hz, 1)}) {
    if (steps_per_second <= 0 || steps_per_second % rate != 0) {
      throw std::invalid_argument("SensorSuite: steps_per_second must be a multiple of every rate");
    }
  }
  gps_every_ = steps_per_second / options.gps_rate_hz;
  imu_every_ = steps_per_second / options.imu_rate_hz;
  power_every_ = steps_per_second / options.power_rate_hz;
  wind_every_ = options.wind_rate_hz > 0 ? steps_per_second / options.wind_rate_hz : 0;
}

agent::GpsFix SensorSuite::gps(std::int64_t step, const SensorTruth& truth) {
  agent::GpsFix fix;
  fix.t_s = static_cast<double>(step / gps_every_) / options_.gps_rate_hz;
  const double sigma = scale_ * options_.gps_std_m;
  fix.position_m = {truth.eta[0] + noise(sigma), truth.eta[1] + noise(sigma)};
  return fix;
}

agent::ImuSample SensorSuite::imu(std::int64_t step, const SensorTruth& truth) {
  agent::ImuSample s;
  s.t_s = static_cast<double>(step / imu_every_) / options_.imu_rate_hz;
  const double bias = s.t_s >= options_.heading_bias_start_s ? options_.heading_bias_rad : 0.0;
  s.heading_rad =
      energy::wrap_angle(truth.eta[2] + bias + noise(scale_ * options_.heading_std_rad));
  s.yaw_rate_rps = truth.nu[2] + noise(scale_ * options_.yaw_rate_std_rps);
  // Specific force in the body frame: the rate of the body velocity plus the transport term.
  const double u = truth.nu[0], v = truth.nu[1], r = truth.nu[2];
  const double sigma = scale_ * options_.accel_std_mps2;
  const double ax = truth.nu_dot[0] - r * v + noise(sigma);
  const double ay = truth.nu_dot[1] + r * u + noise(sigma);
  s.accel_mps2 = {ax, ay};
  return s;
}

agent::PowerSample SensorSuite::power(std::int64_t step, const SensorTruth& truth) {
  agent::PowerSample s;
  s.t_s = static_cast<double>(step / power_every_) / options_.power_rate_hz;
  s.voltage_v = truth.voltage_v + noise(scale_ * options_.voltage_std_v);
  s.current_a = truth.current_a + noise(scale_ * options_.current_std_a);
  return s;
}

agent::WindSample SensorSuite::wind(std::int64_t step, const SensorTruth& truth) {
  agent::WindSample s;
  s.t_s = static_cast<double>(step / wind_every_) / options_.wind_rate_hz;
  const double sigma = scale_ * options_.wind_std_mps;
  const auto draw = [&] { return sigma == 0.0 ? 0.0 : sigma * wind_rng_.normal(); };
  const double east = truth.wind_mps.x() + draw();
  s.velocity_mps = {east, truth.wind_mps.y() + draw()};
  return s;
}

}  // namespace waverley::simulation
