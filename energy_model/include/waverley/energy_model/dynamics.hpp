// 3-DOF manoeuvring model (Fossen 2011, ch. 6 and 10) in the relative-velocity form that is exact
// for an irrotational, constant current:
//   M nu_r_dot + C(nu_r) nu_r + D(nu_r) nu_r = tau + tau_wind,   nu_r = nu - nu_c
// with M = M_RB + M_A, C = C_RB + C_A (C_RB in its linear-velocity-independent form, so that the
// relative form holds with x_g != 0), D = linear + quadratic damping. nu = [u, v, r] over ground
// in the body frame (Forward-Port-Up), eta = [x east, y north, psi from east, counter-clockwise].
#pragma once

#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

namespace waverley::energy {

using Vector3 = Eigen::Vector3d;

// The hull's coefficients as plain numbers (one Monte Carlo sample scales these).
struct HullModel {
  double m = 0, xg = 0, iz = 0;
  double xudot = 0, yvdot = 0, yrdot = 0, nvdot = 0, nrdot = 0;
  double xu = 0, yv = 0, yr = 0, nv = 0, nr = 0;
  double xuu = 0, yvv = 0, nrr = 0;

  static HullModel from(const protocol::Hull& hull);

  Eigen::Matrix3d mass_matrix() const;
  // M a, without forming M.
  Vector3 inertia_force(const Vector3& accel) const;
  // C(nu_r) nu_r, rigid body plus added mass (Munk moment included).
  Vector3 coriolis_force(const Vector3& nu_r) const;
  // D(nu_r) nu_r, linear plus quadratic.
  Vector3 damping_force(const Vector3& nu_r) const;
};

// Body-frame current [u_c, v_c, 0] for a current velocity (east, north) at heading psi.
Vector3 current_in_body(double current_east, double current_north, double psi);

// Inverse dynamics: the body force the thrusters must supply to follow (nu, nu_dot) over ground
// with the given current (east, north) and wind load tau_wind.
Vector3 required_force(const HullModel& hull, const Vector3& nu, const Vector3& nu_dot, double psi,
                       double current_east, double current_north, const Vector3& tau_wind);

// The same with the current already in the body frame (nu_c = current_in_body(...)).
Vector3 required_force_body_current(const HullModel& hull, const Vector3& nu, const Vector3& nu_dot,
                                    const Vector3& nu_c);

struct VesselState {
  Vector3 eta = Vector3::Zero();  // x east (m), y north (m), psi (rad, from east, CCW)
  Vector3 nu = Vector3::Zero();   // u, v (m/s), r (rad/s) over ground, body frame
};

// Forward dynamics: d/dt of (eta, nu) under thruster force tau, wind load tau_wind (held
// constant over the step) and a constant current.
struct StateDerivative {
  Vector3 eta_dot;
  Vector3 nu_dot;
};
StateDerivative state_derivative(const HullModel& hull, const Eigen::Matrix3d& mass_inverse,
                                 const VesselState& state, const Vector3& tau,
                                 const Vector3& tau_wind, double current_east,
                                 double current_north);

// One classical Runge-Kutta step of length dt (s).
VesselState rk4_step(const HullModel& hull, const Eigen::Matrix3d& mass_inverse,
                     const VesselState& state, const Vector3& tau, const Vector3& tau_wind,
                     double current_east, double current_north, double dt);

double wrap_angle(double angle);  // to (-pi, pi]

}  // namespace waverley::energy
