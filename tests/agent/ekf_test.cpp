#include "waverley/agent/ekf.hpp"
#include "waverley/agent/angles.hpp"

#include "agent_test_support.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <cmath>
#include <string>

namespace waverley::agent {
namespace {

TEST(EkfOptions, Validity) {
  std::string why;
  EXPECT_TRUE(EkfOptions{}.IsValid(&why)) << why;
  EkfOptions bad;
  bad.gps_std_m = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
}

// Truth: a steady turn, u = 0.7 m/s, v = 0, r = 0.05 rad/s, starting just below psi = pi so
// that the heading crosses the +-pi seam after 6 s (and the whole circle takes 126 s). The IMU
// sees a_x = u' - r v = 0 and a_y = v' + r u = 0.035 m/s^2 (centripetal), plus noise; GPS at
// 5 Hz with 1.5 m noise, heading at 30 Hz with 0.035 rad, gyro with 0.01 rad/s. The filter
// starts 5 m and 0.4 rad off and at rest.
TEST(Ekf, ConvergesOnANoisyTurnAcrossThePiSeam) {
  const double u = 0.7, r = 0.05, psi0 = kPi - 0.3, dt = 1.0 / 30.0;
  const double gps_sigma = 1.5, heading_sigma = 0.035, gyro_sigma = 0.01, accel_sigma = 0.05;
  auto truth = [&](double t) {
    const double psi = psi0 + r * t;
    return Eigen::Vector3d((u / r) * (std::sin(psi) - std::sin(psi0)),
                           -(u / r) * (std::cos(psi) - std::cos(psi0)), wrap_angle(psi));
  };
  test::Normal noise(42);
  Ekf ekf;
  ekf.initialize({4.0, -3.0, wrap_angle(psi0 + 0.4)});

  double pos_sq = 0.0, gps_sq = 0.0, head_sq = 0.0, speed_sq = 0.0, worst_heading = 0.0;
  int late = 0, gps_late = 0;
  bool crossed = false;
  const int steps = 120 * 30;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    ekf.predict(dt, {noise(accel_sigma), r * u + noise(accel_sigma)});
    const Eigen::Vector3d eta = truth(t);
    ekf.update_heading(wrap_angle(eta.z() + noise(heading_sigma)));
    ekf.update_yaw_rate(r + noise(gyro_sigma));
    if (k % 6 == 0) {
      const Eigen::Vector2d gps =
          eta.head<2>() + Eigen::Vector2d(noise(gps_sigma), noise(gps_sigma));
      ekf.update_position(gps);
      if (t > 60.0) {
        gps_sq += (gps - eta.head<2>()).squaredNorm();
        ++gps_late;
      }
    }
    const double psi_hat = ekf.state()(2);
    EXPECT_GT(psi_hat, -kPi);
    EXPECT_LE(psi_hat, kPi);
    if (eta.z() < 0.0 && t < 30.0) crossed = true;
    if (t > 60.0) {
      pos_sq += (ekf.state().head<2>() - eta.head<2>()).squaredNorm();
      const double he = wrap_angle(psi_hat - eta.z());
      head_sq += he * he;
      worst_heading = std::max(worst_heading, std::abs(he));
      speed_sq += (ekf.state()(3) - u) * (ekf.state()(3) - u) + ekf.state()(4) * ekf.state()(4);
      ++late;
    }
  }
  ASSERT_TRUE(crossed);
  const double pos_rms = std::sqrt(pos_sq / late);
  const double gps_rms = std::sqrt(gps_sq / gps_late);
  // Measured: position RMS 0.51 m (GPS 2.1 m RMS in 2-D), heading RMS 0.004 rad, worst 0.013.
  EXPECT_LT(pos_rms, 0.5 * gps_sigma);
  EXPECT_LT(pos_rms, 0.4 * gps_rms);
  EXPECT_LT(std::sqrt(head_sq / late), 0.5 * heading_sigma);
  EXPECT_LT(worst_heading, heading_sigma);  // no 2 pi slips at the seam
  // Velocity is seen only through 1.5 m GPS fixes: the filter's own sigma_u is about 0.11 m/s
  // (measured RMS of u and v together 0.09 m/s).
  EXPECT_LT(std::sqrt(speed_sq / late), 0.12);

  // The covariance stays symmetric positive definite and reflects the information gathered.
  const EkfCovariance& P = ekf.covariance();
  EXPECT_LT((P - P.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<EkfCovariance>(P).eigenvalues().minCoeff(), 0.0);
  EXPECT_LT(std::sqrt(P(0, 0)), gps_sigma);
}

// A heading fix just across the seam pulls the estimate across it, not back round through 0.
TEST(Ekf, HeadingInnovationIsWrapped) {
  Ekf ekf;
  ekf.initialize({0.0, 0.0, kPi - 0.02});
  ekf.update_heading(-kPi + 0.02, 0.01);
  const double psi = ekf.state()(2);
  EXPECT_LT(std::abs(wrap_angle(psi - kPi)), 0.02);
  EXPECT_GT(std::abs(psi), 3.0);
  // The filter moved most of the way to the fix (its prior sigma is 0.5 rad, the fix's 0.01).
  EXPECT_LT(std::abs(wrap_angle(psi - (-kPi + 0.02))), 0.001);
}

TEST(Ekf, PredictionFollowsTheKinematics) {
  EkfOptions o;
  Ekf ekf(o);
  ekf.initialize({1.0, 2.0, kPi / 2}, {0.5, 0.1, 0.0});
  for (int k = 0; k < 10; ++k) ekf.predict(0.1);
  // Facing north at u = 0.5, v = 0.1 (to port = west): 1 s later 0.5 m north, 0.1 m west.
  EXPECT_NEAR(ekf.state()(0), 1.0 - 0.1, 1e-9);
  EXPECT_NEAR(ekf.state()(1), 2.0 + 0.5, 1e-9);
  // Uncertainty grows without measurements.
  EXPECT_GT(ekf.covariance()(0, 0), 25.0);
}

// A full covariance with correlations, and a state turning while it slips sideways.
EkfCovariance correlated_covariance() {
  Eigen::Matrix<double, 6, 6> A;
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) A(i, j) = std::sin(1.0 + 3.0 * i + 7.0 * j);
  }
  return A * A.transpose() + 0.1 * EkfCovariance::Identity();
}
EkfState turning_state() {
  EkfState s;
  s << 3.0, -2.0, 0.7, 0.9, -0.1, 0.2;
  return s;
}

TEST(Ekf, PredictionPropagatesTheCovarianceAsTheTextbookJacobianDoes) {
  Ekf ekf;
  const EkfState s0 = turning_state();
  const EkfCovariance P0 = correlated_covariance();
  ekf.set(s0, P0);
  const double dt = 0.05;
  ekf.predict(dt, {0.1, -0.05});
  const double psi = s0(2), u = s0(3), v = s0(4), r = s0(5);
  const double c = std::cos(psi), s = std::sin(psi);
  EkfCovariance F = EkfCovariance::Identity();
  F(0, 2) = (-u * s - v * c) * dt, F(0, 3) = c * dt, F(0, 4) = -s * dt;
  F(1, 2) = (u * c - v * s) * dt, F(1, 3) = s * dt, F(1, 4) = c * dt;
  F(2, 5) = dt, F(3, 4) = r * dt, F(3, 5) = v * dt, F(4, 3) = -r * dt, F(4, 5) = -u * dt;
  const EkfOptions o;
  EkfState q;
  q << o.position_noise_m * o.position_noise_m, o.position_noise_m * o.position_noise_m,
      o.heading_noise_rad * o.heading_noise_rad, o.accel_noise_mps2 * o.accel_noise_mps2,
      o.accel_noise_mps2 * o.accel_noise_mps2, o.yaw_accel_noise_rps2 * o.yaw_accel_noise_rps2;
  EkfCovariance expected = F * P0 * F.transpose();
  expected.diagonal() += q * dt;
  EXPECT_LT((ekf.covariance() - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Ekf, UpdatesAreTheJosephForm) {
  const EkfState s0 = turning_state();
  const EkfCovariance P0 = correlated_covariance();
  const auto joseph = [&](const Eigen::MatrixXd& H, const Eigen::MatrixXd& R) {
    const Eigen::MatrixXd S = H * P0 * H.transpose() + R;
    const Eigen::MatrixXd K = P0 * H.transpose() * S.inverse();
    const Eigen::MatrixXd I_KH = Eigen::MatrixXd::Identity(6, 6) - K * H;
    return Eigen::MatrixXd(I_KH * P0 * I_KH.transpose() + K * R * K.transpose());
  };
  Ekf ekf;
  ekf.set(s0, P0);
  ekf.update_position({4.0, -1.0}, 1.5);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(2, 6);
  H(0, 0) = H(1, 1) = 1.0;
  EXPECT_LT(
      (ekf.covariance() - joseph(H, 2.25 * Eigen::MatrixXd::Identity(2, 2))).cwiseAbs().maxCoeff(),
      1e-12);
  ekf.set(s0, P0);
  ekf.update_heading(0.8, 0.035);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(1, 6);
  h(0, 2) = 1.0;
  EXPECT_LT((ekf.covariance() - joseph(h, Eigen::MatrixXd::Constant(1, 1, 0.035 * 0.035)))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

}  // namespace
}  // namespace waverley::agent
