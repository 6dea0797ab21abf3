#include "waverley/energy_model/dynamics.hpp"

#include <Eigen/LU>

#include <cmath>
#include <numbers>

namespace waverley::energy {

HullModel HullModel::from(const protocol::Hull& h) {
  HullModel m;
  m.m = h.mass_kg;
  m.xg = h.x_g_m;
  m.iz = h.inertia_z_kgm2;
  m.xudot = h.x_udot;
  m.yvdot = h.y_vdot;
  m.yrdot = h.y_rdot;
  m.nvdot = h.n_vdot;
  m.nrdot = h.n_rdot;
  m.xu = h.x_u;
  m.yv = h.y_v;
  m.yr = h.y_r;
  m.nv = h.n_v;
  m.nr = h.n_r;
  m.xuu = h.x_uu;
  m.yvv = h.y_vv;
  m.nrr = h.n_rr;
  return m;
}

Eigen::Matrix3d HullModel::mass_matrix() const {
  Eigen::Matrix3d mass;
  mass << m - xudot, 0.0, 0.0,         //
      0.0, m - yvdot, m * xg - yrdot,  //
      0.0, m * xg - nvdot, iz - nrdot;
  return mass;
}

Vector3 HullModel::inertia_force(const Vector3& a) const {
  return {(m - xudot) * a[0], (m - yvdot) * a[1] + (m * xg - yrdot) * a[2],
          (m * xg - nvdot) * a[1] + (iz - nrdot) * a[2]};
}

Vector3 HullModel::coriolis_force(const Vector3& nu) const {
  const double u = nu[0], v = nu[1], r = nu[2];
  // Rigid body, linear-velocity-independent form: C_RB nu = [-m(v r + xg r^2), m u r, m xg u r].
  const Vector3 rigid{-m * (v * r + xg * r * r), m * u * r, m * xg * u * r};
  // Added mass (Fossen eq. 6.55 reduced to 3 DOF, symmetric cross term).
  const double yr_sym = 0.5 * (yrdot + nvdot);
  const Vector3 added{(yvdot * v + yr_sym * r) * r, -xudot * u * r,
                      -(yvdot * v + yr_sym * r) * u + xudot * u * v};
  return rigid + added;
}

Vector3 HullModel::damping_force(const Vector3& nu) const {
  const double u = nu[0], v = nu[1], r = nu[2];
  return {-(xu * u + xuu * std::abs(u) * u), -(yv * v + yr * r + yvv * std::abs(v) * v),
          -(nv * v + nr * r + nrr * std::abs(r) * r)};
}

namespace {
// The earth-frame current in the body frame at heading (cos psi, sin psi).
Vector3 rotate_current(double current_east, double current_north, double c, double s) {
  return {c * current_east + s * current_north, -s * current_east + c * current_north, 0.0};
}
}  // namespace

Vector3 current_in_body(double current_east, double current_north, double psi) {
  return rotate_current(current_east, current_north, std::cos(psi), std::sin(psi));
}

namespace {
// d/dt of the body-frame current at yaw rate r (the current is constant in the earth frame).
Vector3 current_rate(const Vector3& nu_c, double r) { return {nu_c[1] * r, -nu_c[0] * r, 0.0}; }
}  // namespace

Vector3 required_force(const HullModel& hull, const Vector3& nu, const Vector3& nu_dot, double psi,
                       double current_east, double current_north, const Vector3& tau_wind) {
  return required_force_body_current(hull, nu, nu_dot,
                                     current_in_body(current_east, current_north, psi)) -
         tau_wind;
}

Vector3 required_force_body_current(const HullModel& hull, const Vector3& nu, const Vector3& nu_dot,
                                    const Vector3& nu_c) {
  const Vector3 nu_r = nu - nu_c;
  const Vector3 nu_r_dot = nu_dot - current_rate(nu_c, nu[2]);
  return hull.inertia_force(nu_r_dot) + hull.coriolis_force(nu_r) + hull.damping_force(nu_r);
}

namespace {

struct Heading {
  double c, s;  // cos psi, sin psi
};

// The heading psi from psi0's: within an RK4 step psi moves by r dt / 2 or r dt (below 0.01 rad
// at the plant's step for any yaw rate a hull reaches), where the angle-addition formula with
// Taylor series of the increment is exact to double precision and several times cheaper than a
// sincos call (the physics' largest cost).
Heading heading_at(const Heading& h0, double psi0, double psi) {
  constexpr double kSeriesMaxRad = 0.05;  // next terms below 1e-17 relative
  const double d = psi - psi0;
  if (std::abs(d) > kSeriesMaxRad) return {std::cos(psi), std::sin(psi)};
  const double d2 = d * d;
  const double sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0)));
  const double cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
  return {h0.c * cd - h0.s * sd, h0.s * cd + h0.c * sd};
}

StateDerivative derivative_at(const HullModel& hull, const Eigen::Matrix3d& mass_inverse,
                              const VesselState& state, const Heading& h, const Vector3& tau,
                              const Vector3& tau_wind, double current_east, double current_north) {
  const Vector3 nu_c = rotate_current(current_east, current_north, h.c, h.s);
  const Vector3 nu_r = state.nu - nu_c;
  const Vector3 nu_r_dot =
      mass_inverse * (tau + tau_wind - hull.coriolis_force(nu_r) - hull.damping_force(nu_r));
  StateDerivative d;
  d.eta_dot = {h.c * state.nu[0] - h.s * state.nu[1], h.s * state.nu[0] + h.c * state.nu[1],
               state.nu[2]};
  d.nu_dot = nu_r_dot + current_rate(nu_c, state.nu[2]);
  return d;
}

}  // namespace

StateDerivative state_derivative(const HullModel& hull, const Eigen::Matrix3d& mass_inverse,
                                 const VesselState& state, const Vector3& tau,
                                 const Vector3& tau_wind, double current_east,
                                 double current_north) {
  const Heading h{std::cos(state.eta[2]), std::sin(state.eta[2])};
  return derivative_at(hull, mass_inverse, state, h, tau, tau_wind, current_east, current_north);
}

VesselState rk4_step(const HullModel& hull, const Eigen::Matrix3d& mass_inverse,
                     const VesselState& s0, const Vector3& tau, const Vector3& tau_wind,
                     double current_east, double current_north, double dt) {
  const double psi0 = s0.eta[2];
  const Heading h0{std::cos(psi0), std::sin(psi0)};
  auto f = [&](const VesselState& s) {
    return derivative_at(hull, mass_inverse, s, heading_at(h0, psi0, s.eta[2]), tau, tau_wind,
                         current_east, current_north);
  };
  auto advance = [](const VesselState& s, const StateDerivative& d, double h) {
    return VesselState{s.eta + h * d.eta_dot, s.nu + h * d.nu_dot};
  };
  const StateDerivative k1 = f(s0);
  const StateDerivative k2 = f(advance(s0, k1, 0.5 * dt));
  const StateDerivative k3 = f(advance(s0, k2, 0.5 * dt));
  const StateDerivative k4 = f(advance(s0, k3, dt));
  VesselState s1;
  s1.eta = s0.eta + dt / 6.0 * (k1.eta_dot + 2.0 * k2.eta_dot + 2.0 * k3.eta_dot + k4.eta_dot);
  s1.nu = s0.nu + dt / 6.0 * (k1.nu_dot + 2.0 * k2.nu_dot + 2.0 * k3.nu_dot + k4.nu_dot);
  s1.eta[2] = wrap_angle(s1.eta[2]);
  return s1;
}

double wrap_angle(double angle) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

}  // namespace waverley::energy
