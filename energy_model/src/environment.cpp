#include "waverley/energy_model/environment.hpp"

#include <cmath>
#include <numbers>

namespace waverley::energy {

double compass_to_enu(double compass_deg) {
  return std::numbers::pi / 2.0 - compass_deg * std::numbers::pi / 180.0;
}

double enu_to_compass(double enu_rad) {
  double deg = 90.0 - enu_rad * 180.0 / std::numbers::pi;
  deg = std::fmod(deg, 360.0);
  return deg < 0.0 ? deg + 360.0 : deg;
}

double EnvironmentState::wind_speed() const { return std::hypot(wind_east, wind_north); }

EnvironmentState EnvironmentState::nominal(const protocol::Environment& env) {
  EnvironmentState s;
  // Wind is given as where it comes FROM: the air moves the opposite way.
  const double wind_to = compass_to_enu(env.wind_from_deg + 180.0);
  s.wind_east = env.wind_speed_mps * std::cos(wind_to);
  s.wind_north = env.wind_speed_mps * std::sin(wind_to);
  const double current_to = compass_to_enu(env.current_to_deg);
  s.current_east = env.current_speed_mps * std::cos(current_to);
  s.current_north = env.current_speed_mps * std::sin(current_to);
  s.gust_std = env.gust_mps;
  return s;
}

EnvironmentState EnvironmentState::with_wind_speed(double speed) const {
  EnvironmentState s = *this;
  const double v = wind_speed();
  if (v > 0.0) {
    s.wind_east *= speed / v;
    s.wind_north *= speed / v;
  }
  return s;
}

Vector3 wind_load(const protocol::Hull& hull, const EnvironmentState& env, double psi,
                  const Vector3& nu, const WindCoefficients& c) {
  const double cs = std::cos(psi), sn = std::sin(psi);
  return wind_load_body(hull, cs * env.wind_east + sn * env.wind_north,
                        -sn * env.wind_east + cs * env.wind_north, nu, c);
}

Vector3 wind_load_body(const protocol::Hull& hull, double air_x, double air_y, const Vector3& nu,
                       const WindCoefficients& c) {
  // Relative air velocity in the body frame.
  const double wx = air_x - nu[0];
  const double wy = air_y - nu[1];
  const double speed2 = wx * wx + wy * wy;
  if (speed2 == 0.0) return Vector3::Zero();
  const double speed = std::sqrt(speed2);
  const double q = 0.5 * kAirDensity;
  // Drag along the flow on each projected area: q |w| w_x A_F, q |w| w_y A_L.
  const double x = q * c.cx * hull.frontal_area_m2 * speed * wx;
  const double y = q * c.cy * hull.lateral_area_m2 * speed * wy;
  // sin(2 gamma) = 2 w_x w_y / |w|^2; with this sign the bow turns into the wind.
  const double n = q * c.cn * hull.lateral_area_m2 * hull.length_m * 2.0 * wx * wy;
  return {x, y, n};
}

int gust_quadrature(double mean_speed, double gust_std, GustNode nodes[3]) {
  if (gust_std <= 0.0 || mean_speed <= 0.0) {
    nodes[0] = {mean_speed, 1.0};
    return 1;
  }
  const double offset = std::sqrt(3.0) * gust_std;
  nodes[0] = {std::max(0.0, mean_speed - offset), 1.0 / 6.0};
  nodes[1] = {mean_speed, 2.0 / 3.0};
  nodes[2] = {mean_speed + offset, 1.0 / 6.0};
  return 3;
}

}  // namespace waverley::energy
