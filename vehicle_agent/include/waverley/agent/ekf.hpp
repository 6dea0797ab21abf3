// Planar navigation EKF: state s = [x, y, psi, u, v, r] (eta in local ENU metres about home,
// heading from east; nu in the body frame, Forward-Port-Up). Prediction is the kinematic model
//   x' = u cos psi - v sin psi,  y' = u sin psi + v cos psi,  psi' = r,
//   u' = a_x + r v,  v' = a_y - r u,  r' = 0 (random walk)
// driven by the IMU's body-frame accelerations (a_x, a_y; zero when not given), Euler steps of dt.
// Updates: GPS position (5 Hz), IMU heading (30 Hz) and gyro yaw rate, each a linear measurement
// of the state; heading innovations are wrapped to (-pi, pi] and psi is kept wrapped. The
// covariance update is in Joseph form (stays symmetric positive semi-definite).
#pragma once

#include <Eigen/Core>

#include <string>

namespace waverley::agent {

using EkfState = Eigen::Matrix<double, 6, 1>;
using EkfCovariance = Eigen::Matrix<double, 6, 6>;

struct EkfOptions {
  // Measurement noise (1 sigma).
  double gps_std_m = 1.5;          // u-blox LEA-6H class receiver (assumed; CEP ~2.5 m)
  double heading_std_rad = 0.035;  // ~2 deg, UM7-class AHRS (assumed)
  double yaw_rate_std_rps = 0.01;
  // Process noise as white-noise spectral densities (sigma^2 per second).
  double accel_noise_mps2 = 0.05;  // on u', v': IMU noise and bias drift (the forces are measured)
  double yaw_accel_noise_rps2 = 0.1;  // on r'
  double position_noise_m = 0.01;     // small floor on x', y'
  double heading_noise_rad = 0.005;   // small floor on psi'
  // Initial 1-sigma of a state set with initialize().
  double initial_position_std_m = 5.0;
  double initial_heading_std_rad = 0.5;
  double initial_speed_std_mps = 0.5;
  double initial_yaw_rate_std_rps = 0.1;

  bool IsValid(std::string* error) const;
};

class Ekf {
 public:
  explicit Ekf(EkfOptions options = {});

  // State and covariance (diagonal from the options' initial sigmas).
  void initialize(const Eigen::Vector3d& eta, const Eigen::Vector3d& nu = Eigen::Vector3d::Zero());
  void set(const EkfState& state, const EkfCovariance& covariance);

  // Time update over dt seconds with body-frame accelerations [a_x, a_y] (m/s^2).
  void predict(double dt, const Eigen::Vector2d& accel_body = Eigen::Vector2d::Zero());
  // Measurement updates; `std` <= 0 uses the option's sigma. Return the normalised innovation
  // squared (chi-square with 2 resp. 1 degrees of freedom), for monitoring.
  double update_position(const Eigen::Vector2d& xy, double std = 0.0);
  double update_heading(double psi, double std = 0.0);
  double update_yaw_rate(double r, double std = 0.0);

  bool initialized() const { return initialized_; }
  const EkfState& state() const { return s_; }
  const EkfCovariance& covariance() const { return P_; }
  Eigen::Vector3d eta() const { return s_.head<3>(); }
  Eigen::Vector3d nu() const { return s_.tail<3>(); }
  const EkfOptions& options() const { return options_; }

 private:
  template <int M>
  double update(const Eigen::Matrix<double, M, 6>& H, const Eigen::Matrix<double, M, 1>& innovation,
                const Eigen::Matrix<double, M, M>& R);

  EkfOptions options_;
  EkfState s_ = EkfState::Zero();
  EkfCovariance P_ = EkfCovariance::Identity();
  bool initialized_ = false;
};

}  // namespace waverley::agent
