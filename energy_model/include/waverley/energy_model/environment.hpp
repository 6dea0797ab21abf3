// Environmental loads on the hull: wind (Isherwood-style coefficients on projected areas) and
// a constant current (which enters the dynamics through the relative velocity). A concrete
// EnvironmentState is what one Monte Carlo scenario, or the simulator at one instant, sees.
#pragma once

#include "waverley/energy_model/dynamics.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

namespace waverley::energy {

inline constexpr double kAirDensity = 1.225;  // kg/m^3, ISA sea level

// Dimensionless wind-load coefficients (typical small craft; Fossen 2011 §8.1 quotes
// c_x 0.50-0.90, c_y 0.70-0.95, c_n 0.05-0.20).
struct WindCoefficients {
  double cx = 0.7;
  double cy = 0.8;
  double cn = 0.1;
};

struct EnvironmentState {
  double wind_east = 0.0, wind_north = 0.0;        // air velocity (where it blows to), m/s
  double current_east = 0.0, current_north = 0.0;  // water velocity, m/s
  double gust_std = 0.0;  // standard deviation of the wind speed about its mean, m/s

  double wind_speed() const;
  // The mean of a mission's environment, no uncertainty drawn.
  static EnvironmentState nominal(const protocol::Environment& env);
  // The same direction with another wind speed (gust quadrature).
  EnvironmentState with_wind_speed(double speed) const;
};

// Wind load in the body frame for a vessel at heading psi moving with nu over ground. The
// relative wind is the air velocity minus the vessel velocity; the force follows the relative
// flow; the yaw moment (sin 2 gamma law) turns the bow into the relative wind, as for a hull whose
// windage centre lies aft of midships.
Vector3 wind_load(const protocol::Hull& hull, const EnvironmentState& env, double psi,
                  const Vector3& nu, const WindCoefficients& c = {});
// The same from the air velocity already in the body frame (wx, wy over ground): the Monte
// Carlo loop rotates the wind once per state and scales it per gust node.
Vector3 wind_load_body(const protocol::Hull& hull, double air_x, double air_y, const Vector3& nu,
                       const WindCoefficients& c = {});

// Gauss-Hermite nodes for E[f(V + g)], g ~ N(0, s^2): speeds V + s*{-sqrt3, 0, sqrt3} with
// weights {1/6, 2/3, 1/6}; exact for polynomials up to degree 5, so the mean of the quadratic
// wind load over gusts is exact. Speeds are clipped at 0.
struct GustNode {
  double speed;
  double weight;
};
int gust_quadrature(double mean_speed, double gust_std, GustNode nodes[3]);

// Compass (degrees clockwise from north) <-> ENU angle (radians from east, counter-clockwise).
double compass_to_enu(double compass_deg);
double enu_to_compass(double enu_rad);

}  // namespace waverley::energy
