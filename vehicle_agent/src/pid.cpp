#include "waverley/agent/pid.hpp"

#include "waverley/agent/angles.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::agent {
namespace {

bool finite_nonnegative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

bool PidOptions::IsValid(std::string* error) const {
  if (!finite_nonnegative(kp) || !finite_nonnegative(ki) || !finite_nonnegative(kd)) {
    return invalid(error, "kp, ki and kd must be finite and >= 0");
  }
  if (!(output_limit > 0.0)) return invalid(error, "output_limit must be > 0 (or infinity)");
  if (!(integral_limit > 0.0)) return invalid(error, "integral_limit must be > 0 (or infinity)");
  if (!finite_nonnegative(tracking_gain)) return invalid(error, "tracking_gain must be >= 0");
  return true;
}

PidOptions PidOptions::FromGains(const protocol::Pid& gains, bool angle_error) {
  PidOptions o;
  o.kp = gains.kp;
  o.ki = gains.ki;
  o.kd = gains.kd;
  if (gains.output_limit > 0.0) o.output_limit = gains.output_limit;
  o.angle_error = angle_error;
  return o;
}

Pid::Pid(PidOptions options) : options_(options) {}

void Pid::reset() {
  integral_ = 0.0;
  has_last_ = false;
  last_measurement_ = 0.0;
  terms_ = {};
}

double Pid::update(double setpoint, double measurement, double dt,
                   std::optional<double> measurement_rate) {
  double error = setpoint - measurement;
  if (options_.angle_error) error = wrap_angle(error);
  double rate = 0.0;
  if (measurement_rate) {
    rate = *measurement_rate;
  } else if (has_last_ && dt > 0.0) {
    double change = measurement - last_measurement_;
    if (options_.angle_error) change = wrap_angle(change);
    rate = change / dt;
  }
  last_measurement_ = measurement;
  has_last_ = true;
  return step(error, rate, dt);
}

double Pid::update_error(double error, double measurement_rate, double dt) {
  if (options_.angle_error) error = wrap_angle(error);
  return step(error, measurement_rate, dt);
}

double Pid::step(double error, double rate, double dt) {
  const double limit = options_.output_limit;
  const double ilimit = std::min(options_.integral_limit, limit);
  const double p = options_.kp * error;
  const double d = -options_.kd * rate;
  if (!(dt > 0.0)) dt = 0.0;

  double next = integral_;
  switch (options_.anti_windup) {
    case AntiWindup::kNone:
      next = integral_ + options_.ki * error * dt;
      break;
    case AntiWindup::kClamping: {
      const double candidate = integral_ + options_.ki * error * dt;
      const double u = p + candidate + d;
      // Integrating would drive the output deeper into saturation: integrate only up to the
      // value that puts the output at its limit, and never back against the error. The
      // integrator may always move back towards the unsaturated range.
      if (std::abs(u) > limit && error * u > 0.0) {
        const double to_limit = std::copysign(limit, u) - p - d;
        next = u > 0.0 ? std::max(integral_, std::min(candidate, to_limit))
                       : std::min(integral_, std::max(candidate, to_limit));
      } else {
        next = candidate;
      }
      break;
    }
    case AntiWindup::kBackCalculation: {
      double kt = options_.tracking_gain;
      if (kt == 0.0) {
        if (options_.kd > 0.0 && options_.ki > 0.0) {
          kt = std::sqrt(options_.ki / options_.kd);
        } else if (options_.kp > 0.0 && options_.ki > 0.0) {
          kt = options_.ki / options_.kp;
        } else {
          kt = 1.0;
        }
      }
      const double u = p + integral_ + d;
      const double excess = std::clamp(u, -limit, limit) - u;
      next = integral_ + (options_.ki * error + kt * excess) * dt;
      break;
    }
  }
  if (options_.anti_windup != AntiWindup::kNone) next = std::clamp(next, -ilimit, ilimit);
  integral_ = next;

  terms_.p = p;
  terms_.i = integral_;
  terms_.d = d;
  terms_.unsaturated = p + integral_ + d;
  terms_.output = std::clamp(terms_.unsaturated, -limit, limit);
  terms_.saturated = std::abs(terms_.unsaturated) > limit;
  return terms_.output;
}

}  // namespace waverley::agent
