// PID with anti-windup, output saturation and derivative on measurement.
//   u = sat(Kp e + I - Kd * d(measurement)/dt),  I' = Ki e (+ back-calculation term)
// The integrator stores the I term itself (not the integral of e), so that it is bounded in
// output units. Anti-windup:
//  - kClamping (conditional integration): the integrator does not move past the value that puts
//    the output at its limit while the error would push it further into saturation;
//  - kBackCalculation: I' = Ki e + Kt (sat(u) - u), which bleeds the integrator off in saturation;
//  - kNone: plain integration (for comparison).
// The derivative acts on the measurement (no kick on set-point steps); its rate is either given
// (a measured rate such as the gyro's r) or a finite difference of the measurement. With
// `angle_error` the error and the finite difference are wrapped to (-pi, pi] (yaw).
#pragma once

#include "waverley/protocol/vessel.hpp"

#include <limits>
#include <optional>
#include <string>

namespace waverley::agent {

enum class AntiWindup { kNone, kClamping, kBackCalculation };

struct PidOptions {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  // |output| bound (N or N·m); infinity leaves the output unsaturated.
  double output_limit = std::numeric_limits<double>::infinity();
  // |I term| bound; infinity: the output limit bounds it (clamping/back-calculation do the rest).
  double integral_limit = std::numeric_limits<double>::infinity();
  AntiWindup anti_windup = AntiWindup::kClamping;
  // Kt of back-calculation (1/s); 0 chooses sqrt(Ki/Kd) when Kd > 0, else Ki/Kp, else 1.
  double tracking_gain = 0.0;
  bool angle_error = false;

  bool IsValid(std::string* error) const;
  // The vessel's gains and output limit (protocol::Pid), clamping anti-windup.
  static PidOptions FromGains(const protocol::Pid& gains, bool angle_error = false);
  // The same options with angle_error on (a yaw loop).
  PidOptions with_angle_error() const {
    PidOptions o = *this;
    o.angle_error = true;
    return o;
  }
};

struct PidTerms {
  double p = 0.0, i = 0.0, d = 0.0;
  double unsaturated = 0.0;
  double output = 0.0;
  bool saturated = false;
};

class Pid {
 public:
  explicit Pid(PidOptions options = {});

  // One step of dt seconds. `measurement_rate`, when given, is d(measurement)/dt; otherwise it
  // is the finite difference of the measurement (0 on the first step after reset()).
  double update(double setpoint, double measurement, double dt,
                std::optional<double> measurement_rate = std::nullopt);
  // The same with the error given directly (e.g. a body-frame position error, whose rate is the
  // body velocity: d(e)/dt = -measurement_rate for a fixed set-point).
  double update_error(double error, double measurement_rate, double dt);

  void reset();
  double integral() const { return integral_; }
  const PidTerms& terms() const { return terms_; }
  const PidOptions& options() const { return options_; }

 private:
  double step(double error, double rate, double dt);

  PidOptions options_;
  double integral_ = 0.0;
  double last_measurement_ = 0.0;
  bool has_last_ = false;
  PidTerms terms_;
};

}  // namespace waverley::agent
