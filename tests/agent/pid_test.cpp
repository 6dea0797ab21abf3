#include "waverley/agent/pid.hpp"
#include "waverley/agent/angles.hpp"
#include "waverley/agent/autopilot.hpp"
#include "waverley/agent/dp_controller.hpp"

#include "agent_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace waverley::agent {
namespace {

TEST(PidOptions, Validity) {
  std::string why;
  EXPECT_TRUE(PidOptions{}.IsValid(&why)) << why;
  PidOptions bad;
  bad.kp = -1.0;
  EXPECT_FALSE(bad.IsValid(&why));
  bad = {};
  bad.output_limit = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  const PidOptions yaw = PidOptions::FromGains(test::preset("waverley-asv").control.yaw, true);
  EXPECT_DOUBLE_EQ(yaw.kp, 50.0);
  EXPECT_DOUBLE_EQ(yaw.ki, 10.0);
  EXPECT_DOUBLE_EQ(yaw.kd, 30.0);
  EXPECT_DOUBLE_EQ(yaw.output_limit, 40.0);
  EXPECT_TRUE(yaw.angle_error);
}

TEST(Pid, ProportionalIntegralAndSaturation) {
  PidOptions o;
  o.kp = 2.0;
  o.ki = 1.0;
  o.output_limit = 10.0;
  Pid pid(o);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.1), 2.0 + 0.1);  // P 2, I 1 * 1 * 0.1
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.1), 2.0 + 0.2);
  EXPECT_DOUBLE_EQ(pid.update(100.0, 0.0, 0.1), 10.0);
  EXPECT_TRUE(pid.terms().saturated);
  EXPECT_DOUBLE_EQ(pid.update(-100.0, 0.0, 0.1), -10.0);
  pid.reset();
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
}

// Derivative on measurement: a set-point step gives no derivative kick, a moving measurement
// does (with the measured rate when one is given).
TEST(Pid, DerivativeOnMeasurement) {
  PidOptions o;
  o.kd = 3.0;
  Pid pid(o);
  EXPECT_DOUBLE_EQ(pid.update(0.0, 1.0, 0.1), 0.0);           // first step: no rate yet
  EXPECT_DOUBLE_EQ(pid.update(5.0, 1.0, 0.1), 0.0);           // set-point step: no kick
  EXPECT_NEAR(pid.update(5.0, 1.2, 0.1), -3.0 * 2.0, 1e-12);  // rate 2 /s
  EXPECT_DOUBLE_EQ(pid.update(5.0, 1.2, 0.1, 0.5), -1.5);     // measured rate wins
}

TEST(Pid, AngleErrorAndRateWrapAcrossPi) {
  PidOptions o;
  o.kp = 1.0;
  o.kd = 1.0;
  o.angle_error = true;
  Pid pid(o);
  // Set-point just below +pi, heading just above -pi: 0.1 rad apart, not 2 pi - 0.1.
  EXPECT_NEAR(pid.update(kPi - 0.05, -kPi + 0.05, 0.1), -0.1, 1e-12);
  // Heading moves from pi - 0.01 to -pi + 0.01 in 0.1 s: a rate of +0.2 rad/s.
  Pid rate(o);
  rate.update(0.0, kPi - 0.01, 0.1);
  rate.update(0.0, -kPi + 0.01, 0.1);
  EXPECT_NEAR(rate.terms().d, -0.2, 1e-9);
}

// Constant error far beyond what the output limit can correct: with anti-windup the integrator
// stops once the output saturates; without it, it grows without bound.
TEST(Pid, IntegratorStopsGrowingInSaturation) {
  for (AntiWindup mode : {AntiWindup::kClamping, AntiWindup::kBackCalculation}) {
    PidOptions o;
    o.kp = 1.0;
    o.ki = 2.0;
    o.output_limit = 5.0;
    o.anti_windup = mode;
    Pid pid(o);
    for (int k = 0; k < 200; ++k) pid.update(3.0, 0.0, 0.05);  // P = 3 alone is unsaturated
    const double held = pid.integral();
    // Clamping stops with the output exactly at its limit (I = 5 - 3); back-calculation settles
    // where Ki e + Kt (sat(u) - u) = 0, i.e. u - 5 = (Ki / Kt) e = 3 (Kt = Ki / Kp = 2), I = 5,
    // which the integral bound (the output limit) also caps.
    const double expected = mode == AntiWindup::kClamping ? 2.0 : 5.0;
    EXPECT_NEAR(held, expected, 1e-6) << static_cast<int>(mode);
    for (int k = 0; k < 2000; ++k) pid.update(3.0, 0.0, 0.05);
    EXPECT_NEAR(pid.integral(), held, 1e-6) << static_cast<int>(mode);
    EXPECT_DOUBLE_EQ(pid.terms().output, 5.0);
    // Once the error reverses the output leaves saturation at once (no wound-up integrator).
    pid.update(-1.0, 0.0, 0.05);
    EXPECT_LT(pid.terms().output, 5.0) << static_cast<int>(mode);
  }
  PidOptions plain;
  plain.kp = 1.0;
  plain.ki = 2.0;
  plain.output_limit = 5.0;
  plain.anti_windup = AntiWindup::kNone;
  Pid windup(plain);
  for (int k = 0; k < 2200; ++k) windup.update(3.0, 0.0, 0.05);
  EXPECT_GT(windup.integral(), 100.0);
  windup.update(-1.0, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(windup.terms().output, 5.0);  // still saturated: wound up
}

// Speed control of a damped mass, m v' = u - d v, after a large set-point step that saturates
// the actuator for seconds: anti-windup recovers with little overshoot, plain integration
// overshoots far more.
double step_overshoot(AntiWindup mode) {
  PidOptions o;
  o.kp = 30.0;
  o.ki = 40.0;
  o.output_limit = 12.0;
  o.anti_windup = mode;
  Pid pid(o);
  const double m = 10.0, d = 10.0, dt = 0.01, target = 1.0;  // steady state needs u = 10 of 12
  double v = 0.0, peak = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double u = pid.update(target, v, dt);
    v += (u - d * v) / m * dt;
    peak = std::max(peak, v);
  }
  EXPECT_NEAR(v, target, 1e-3);
  return (peak - target) / target;
}

TEST(Pid, RecoversFromSaturationWithoutLargeOvershoot) {
  const double clamp = step_overshoot(AntiWindup::kClamping);
  const double back = step_overshoot(AntiWindup::kBackCalculation);
  const double none = step_overshoot(AntiWindup::kNone);
  // Measured: clamping 0 %, back-calculation 1.5 %, plain integration 17 %.
  EXPECT_LT(clamp, 0.03);
  EXPECT_LT(back, 0.03);
  EXPECT_GT(none, 0.10);
}

TEST(Autopilot, SurgeAndYawOnlyWithWrappedHeadingError) {
  Autopilot ap(AutopilotOptions::FromVessel(test::preset("waverley-asv")));
  // Heading just above -pi, wanted just below +pi: turn clockwise (negative N) by 0.1 rad.
  const Eigen::Vector3d tau = ap.update(0.7, 0.2, kPi - 0.05, -kPi + 0.05, 0.0, 0.05);
  EXPECT_GT(tau.x(), 0.0);
  EXPECT_DOUBLE_EQ(tau.y(), 0.0);  // sway is not regulated
  EXPECT_LT(tau.z(), 0.0);
  EXPECT_NEAR(tau.z(), 50.0 * -0.1 + 10.0 * -0.1 * 0.05, 1e-9);
  EXPECT_LE(std::abs(tau.x()), 40.0);
  // Large errors saturate at the vessel's limits.
  const Eigen::Vector3d big = ap.update(5.0, 0.0, 2.0, 0.0, 0.0, 0.05);
  EXPECT_DOUBLE_EQ(big.x(), 40.0);
  EXPECT_DOUBLE_EQ(big.z(), 40.0);
}

TEST(DpController, BodyFrameErrorsAndForces) {
  // Facing north (psi = pi/2): a target 10 m north is 10 m ahead; one 10 m west is 10 m to port.
  EXPECT_TRUE(body_frame_error({0.0, 10.0, kPi / 2}, {0.0, 0.0, kPi / 2})
                  .isApprox(Eigen::Vector3d(10.0, 0.0, 0.0), 1e-12));
  EXPECT_TRUE(body_frame_error({-10.0, 0.0, kPi / 2}, {0.0, 0.0, kPi / 2})
                  .isApprox(Eigen::Vector3d(0.0, 10.0, 0.0), 1e-12));
  const Eigen::Vector3d wrapped = body_frame_error({0.0, 0.0, -kPi + 0.1}, {0.0, 0.0, kPi - 0.1});
  EXPECT_NEAR(wrapped.z(), 0.2, 1e-12);

  DpController dp(DpOptions::FromVessel(test::preset("waverley-asv")));
  // 0.5 m astern and 0.2 m to starboard of the hold point, heading 0.1 rad left of it.
  const Eigen::Vector3d tau =
      dp.update({0.0, 0.0, 0.0}, {0.5, 0.2, 0.1}, Eigen::Vector3d::Zero(), 0.05);
  const Eigen::Vector3d e = body_frame_error({0.0, 0.0, 0.0}, {0.5, 0.2, 0.1});
  EXPECT_LT(e.x(), 0.0);
  EXPECT_LT(e.y(), 0.0);
  EXPECT_NEAR(tau.x(), 20.0 * e.x() + 1.0 * e.x() * 0.05, 1e-9);
  EXPECT_NEAR(tau.y(), 5.0 * e.y() + 1.0 * e.y() * 0.05, 1e-9);
  EXPECT_NEAR(tau.z(), std::max(-20.0, 50.0 * -0.1 + 10.0 * -0.1 * 0.05), 1e-9);
  // Moving towards the point damps the demand (derivative on the measured body velocity).
  DpController moving(DpOptions::FromVessel(test::preset("waverley-asv")));
  const Eigen::Vector3d damped =
      moving.update({0.0, 0.0, 0.0}, {0.5, 0.2, 0.1}, Eigen::Vector3d(-0.3, 0.0, 0.0), 0.05);
  EXPECT_NEAR(damped.x() - tau.x(), -5.0 * -0.3, 1e-9);
}

}  // namespace
}  // namespace waverley::agent
