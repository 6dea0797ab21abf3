// The 3-DOF model of dynamics.hpp in calm water (no current, no wind), templated on the scalar
// so that Ceres can differentiate a simulated window through it (ceres::Jet). The same
// equations as HullModel::{inertia,coriolis,damping}_force and state_derivative; a test checks
// the two agree. Private to the identification target.
#pragma once

#include "waverley/energy_model/dynamics.hpp"

#include <cmath>

namespace waverley::energy::identification {

template <typename T>
struct HullCoefficients {
  T m, xg, iz;
  T xudot, yvdot, yrdot, nvdot, nrdot;
  T xu, yv, yr, nv, nr;
  T xuu, yvv, nrr;

  static HullCoefficients from(const HullModel& h) {
    return {T(h.m),  T(h.xg), T(h.iz), T(h.xudot), T(h.yvdot), T(h.yrdot), T(h.nvdot), T(h.nrdot),
            T(h.xu), T(h.yv), T(h.yr), T(h.nv),    T(h.nr),    T(h.xuu),   T(h.yvv),   T(h.nrr)};
  }
  // Back to a HullModel (T = double only): the fitted model.
  HullModel to_model() const {
    return {m, xg, iz, xudot, yvdot, yrdot, nvdot, nrdot, xu, yv, yr, nv, nr, xuu, yvv, nrr};
  }
};

// nu_dot = M^-1 (tau - C(nu) nu - D(nu) nu).
template <typename T>
void hull_acceleration(const HullCoefficients<T>& h, const T nu[3], const double tau[3], T out[3]) {
  using std::abs;
  const T& u = nu[0];
  const T& v = nu[1];
  const T& r = nu[2];
  const T yr_sym = T(0.5) * (h.yrdot + h.nvdot);
  const T coriolis_x = -h.m * (v * r + h.xg * r * r) + (h.yvdot * v + yr_sym * r) * r;
  const T coriolis_y = h.m * u * r - h.xudot * u * r;
  const T coriolis_n = h.m * h.xg * u * r - (h.yvdot * v + yr_sym * r) * u + h.xudot * u * v;
  const T damping_x = -(h.xu * u + h.xuu * abs(u) * u);
  const T damping_y = -(h.yv * v + h.yr * r + h.yvv * abs(v) * v);
  const T damping_n = -(h.nv * v + h.nr * r + h.nrr * abs(r) * r);
  const T fx = T(tau[0]) - coriolis_x - damping_x;
  const T fy = T(tau[1]) - coriolis_y - damping_y;
  const T fn = T(tau[2]) - coriolis_n - damping_n;
  // M = [m - Xu', 0, 0; 0, m - Yv', m xg - Yr'; 0, m xg - Nv', Iz - Nr'].
  const T a = h.m - h.yvdot, b = h.m * h.xg - h.yrdot;
  const T c = h.m * h.xg - h.nvdot, d = h.iz - h.nrdot;
  const T det = a * d - b * c;
  out[0] = fx / (h.m - h.xudot);
  out[1] = (d * fy - b * fn) / det;
  out[2] = (a * fn - c * fy) / det;
}

// One classical RK4 step of nu under a force held over dt (as rk4_step).
template <typename T>
void hull_rk4_step(const HullCoefficients<T>& h, T nu[3], const double tau[3], double dt) {
  T k1[3], k2[3], k3[3], k4[3], s[3];
  hull_acceleration(h, nu, tau, k1);
  for (int i = 0; i < 3; ++i) s[i] = nu[i] + T(0.5 * dt) * k1[i];
  hull_acceleration(h, s, tau, k2);
  for (int i = 0; i < 3; ++i) s[i] = nu[i] + T(0.5 * dt) * k2[i];
  hull_acceleration(h, s, tau, k3);
  for (int i = 0; i < 3; ++i) s[i] = nu[i] + T(dt) * k3[i];
  hull_acceleration(h, s, tau, k4);
  for (int i = 0; i < 3; ++i) {
    nu[i] = nu[i] + T(dt / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
  }
}

}  // namespace waverley::energy::identification
