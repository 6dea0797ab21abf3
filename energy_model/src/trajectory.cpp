#include "waverley/energy_model/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::energy {

TrajectoryOptions TrajectoryOptions::from(const protocol::Vessel& vessel, double speed_mps,
                                          const protocol::PlannerOptions& planner) {
  TrajectoryOptions o;
  // Flight mode's legs are flown by flight_model/, which scales the energy model's paper legs
  // (their spread across scenarios) to its own: paper legs are what this model gives it.
  o.mode = planner.mode == protocol::TrajectoryMode::kFlight ? protocol::TrajectoryMode::kPaper
                                                             : planner.mode;
  o.speed_mps = speed_mps;
  o.max_accel_mps2 = vessel.control.max_accel_mps2;
  o.max_yaw_rate_rps = vessel.control.max_yaw_rate_rps;
  o.max_yaw_accel_rps2 = vessel.control.max_yaw_accel_rps2;
  o.arrival_radius_m = vessel.control.arrival_radius_m;
  o.expected_turn_rad = planner.expected_turn_rad;
  return o;
}

bool TrajectoryOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (!(speed_mps > 0.0)) return fail("speed_mps must be positive");
  if (!(time_step_s > 0.0)) return fail("time_step_s must be positive");
  if (mode == protocol::TrajectoryMode::kRealistic) {
    if (!(max_accel_mps2 > 0.0)) return fail("max_accel_mps2 must be positive");
    if (!(max_yaw_rate_rps > 0.0)) return fail("max_yaw_rate_rps must be positive");
    if (!(max_yaw_accel_rps2 > 0.0)) return fail("max_yaw_accel_rps2 must be positive");
    if (!(arrival_radius_m >= 0.0)) return fail("arrival_radius_m must be non-negative");
    if (!(expected_turn_rad >= 0.0 && expected_turn_rad <= 3.141592653589794)) {
      return fail("expected_turn_rad must be in [0, pi]");
    }
  }
  return true;
}

namespace {

// Appends one time step, merging it into the previous state when identical.
void push_step(Trajectory& t, const ReferenceState& s) {
  ++t.steps;
  t.duration_s += s.duration_s;
  if (!t.states.empty()) {
    ReferenceState& last = t.states.back();
    // Equal up to rounding (1e-9 of the values): steps computed from position differences
    // differ in the last bits, and the power is smooth in the state.
    const auto same = [](const Vector3& a, const Vector3& b) {
      return (a - b).cwiseAbs().maxCoeff() <= 1e-9 * (1.0 + a.cwiseAbs().maxCoeff());
    };
    if (same(last.nu, s.nu) && same(last.nu_dot, s.nu_dot) && std::abs(last.psi - s.psi) <= 1e-12 &&
        last.mode == s.mode) {
      last.duration_s += s.duration_s;
      return;
    }
  }
  t.states.push_back(s);
}

// A rest-to-rest move of length `distance` with rate limit v_max and acceleration limit a_max
// (trapezoidal, or triangular when too short to reach v_max).
struct Profile {
  double distance, v_peak, a, t_ramp, t_total;
  Profile(double d, double v_max, double a_max) : distance(d), a(a_max) {
    v_peak = std::min(v_max, std::sqrt(d * a_max));
    t_ramp = v_peak / a_max;
    const double cruise = v_peak > 0.0 ? (d - v_peak * t_ramp) / v_peak : 0.0;
    t_total = 2.0 * t_ramp + std::max(0.0, cruise);
  }
  double rate(double t) const {
    if (t <= t_ramp) return a * t;
    if (t >= t_total - t_ramp) return a * std::max(0.0, t_total - t);
    return v_peak;
  }
  double position(double t) const {
    if (t <= t_ramp) return 0.5 * a * t * t;
    if (t >= t_total - t_ramp) {
      const double left = std::max(0.0, t_total - t);
      return distance - 0.5 * a * left * left;
    }
    return 0.5 * a * t_ramp * t_ramp + v_peak * (t - t_ramp);
  }
};

// Each step carries the step's exact mean rate and acceleration, so that the steps add up to the
// exact distance (or angle) and end at rest whatever the step length. The ramp up is stepped from
// its start, the constant-rate part from the end of the ramp, and the ramp down is the ramp up
// mirrored (stepped from its end): every leg with the same peak rate then has bitwise the same
// ramp states, which the Monte Carlo heading tables rely on. Steps are shortened where a phase
// ends. `make(rate, accel, position_at_mid_step)`.
template <typename MakeState>
void sample_profile(Trajectory& t, const Profile& p, double dt, MakeState make) {
  auto emit = [&](double t0, double t1, double rate, double accel) {
    ReferenceState s = make(rate, accel, p.position(0.5 * (t0 + t1)));
    s.duration_s = t1 - t0;
    push_step(t, s);
  };
  auto steps = [&](double length) { return static_cast<int>(std::ceil(length / dt - 1e-9)); };
  const double up = p.t_ramp, down = p.t_total - p.t_ramp;
  const int ramp_steps = steps(up);
  for (int k = 0; k < ramp_steps; ++k) {
    const double t0 = k * dt, t1 = std::min(up, t0 + dt);
    emit(t0, t1, 0.5 * p.a * (t0 + t1), p.a);
  }
  const int cruise_steps = down > up ? steps(down - up) : 0;
  for (int k = 0; k < cruise_steps; ++k) {
    const double t0 = up + k * dt, t1 = std::min(down, t0 + dt);
    emit(t0, t1, p.v_peak, 0.0);
  }
  for (int k = ramp_steps - 1; k >= 0; --k) {
    const double t0 = k * dt, t1 = std::min(up, t0 + dt);
    emit(p.t_total - t1, p.t_total - t0, 0.5 * p.a * (t0 + t1), -p.a);
  }
}

}  // namespace

Trajectory leg_trajectory(protocol::LocalPoint from, protocol::LocalPoint to,
                          const TrajectoryOptions& o) {
  Trajectory t;
  const double dx = to.east_m - from.east_m, dy = to.north_m - from.north_m;
  const double length = std::hypot(dx, dy);
  if (length == 0.0) return t;
  const double psi = std::atan2(dy, dx);

  if (o.mode == protocol::TrajectoryMode::kPaper) {
    ReferenceState s;
    s.nu = {o.speed_mps, 0.0, 0.0};
    s.psi = psi;
    s.duration_s = length / o.speed_mps;
    push_step(t, s);
    t.length_m = length;
    return t;
  }

  // Turn in place onto the leg heading; the turn ends exactly on psi.
  if (o.expected_turn_rad > 0.0) {
    const Profile turn(o.expected_turn_rad, o.max_yaw_rate_rps, o.max_yaw_accel_rps2);
    sample_profile(t, turn, o.time_step_s, [&](double rate, double accel, double turned) {
      ReferenceState s;
      s.nu = {0.0, 0.0, rate};
      s.nu_dot = {0.0, 0.0, accel};
      // Heading at the step's mid-point: start heading plus the angle turned by then.
      s.psi = wrap_angle(psi - o.expected_turn_rad + turned);
      return s;
    });
  }

  // Surge from rest to rest, stopping on the radius of acceptance.
  const double distance = std::max(0.0, length - o.arrival_radius_m);
  if (distance > 0.0) {
    const Profile surge(distance, o.speed_mps, o.max_accel_mps2);
    sample_profile(t, surge, o.time_step_s, [&](double speed, double accel, double /*covered*/) {
      ReferenceState s;
      s.nu = {speed, 0.0, 0.0};
      s.nu_dot = {accel, 0.0, 0.0};
      s.psi = psi;
      return s;
    });
  }
  t.length_m = distance;
  return t;
}

Trajectory hold_trajectory(double psi, double duration_s) {
  Trajectory t;
  if (duration_s <= 0.0) return t;
  ReferenceState s;
  s.psi = psi;
  s.duration_s = duration_s;
  s.mode = AllocationMode::kDynamicPositioning;
  push_step(t, s);
  return t;
}

}  // namespace waverley::energy
