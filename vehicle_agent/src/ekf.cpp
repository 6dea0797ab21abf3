#include "waverley/agent/ekf.hpp"

#include "waverley/agent/angles.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <initializer_list>

namespace waverley::agent {

bool EkfOptions::IsValid(std::string* error) const {
  for (double v :
       {gps_std_m, heading_std_rad, yaw_rate_std_rps, accel_noise_mps2, yaw_accel_noise_rps2,
        position_noise_m, heading_noise_rad, initial_position_std_m, initial_heading_std_rad,
        initial_speed_std_mps, initial_yaw_rate_std_rps}) {
    if (!(v > 0.0 && std::isfinite(v))) {
      if (error != nullptr) *error = "every EKF noise and initial sigma must be finite and > 0";
      return false;
    }
  }
  return true;
}

Ekf::Ekf(EkfOptions options) : options_(options) {}

void Ekf::initialize(const Eigen::Vector3d& eta, const Eigen::Vector3d& nu) {
  s_.head<3>() = eta;
  s_(2) = wrap_angle(s_(2));
  s_.tail<3>() = nu;
  const double p = options_.initial_position_std_m, h = options_.initial_heading_std_rad;
  const double v = options_.initial_speed_std_mps, r = options_.initial_yaw_rate_std_rps;
  P_ = EkfState(p * p, p * p, h * h, v * v, v * v, r * r).asDiagonal();
  initialized_ = true;
}

void Ekf::set(const EkfState& state, const EkfCovariance& covariance) {
  s_ = state;
  s_(2) = wrap_angle(s_(2));
  P_ = covariance;
  initialized_ = true;
}

void Ekf::predict(double dt, const Eigen::Vector2d& accel_body) {
  if (!(dt > 0.0)) return;
  const double psi = s_(2), u = s_(3), v = s_(4), r = s_(5);
  const double c = std::cos(psi), s = std::sin(psi);

  // The Jacobian is F = I + G with these entries of G. F P F^T is taken as row then column
  // operations on P: the dense 6x6 triple product was the agent loop's largest cost.
  struct Entry {
    int i, j;
    double g;
  };
  const Entry G[] = {{0, 2, (-u * s - v * c) * dt},
                     {0, 3, c * dt},
                     {0, 4, -s * dt},
                     {1, 2, (u * c - v * s) * dt},
                     {1, 3, s * dt},
                     {1, 4, c * dt},
                     {2, 5, dt},
                     {3, 4, r * dt},
                     {3, 5, v * dt},
                     {4, 3, -r * dt},
                     {4, 5, -u * dt}};

  s_(0) += (u * c - v * s) * dt;
  s_(1) += (u * s + v * c) * dt;
  s_(2) = wrap_angle(psi + r * dt);
  s_(3) += (accel_body.x() + r * v) * dt;
  s_(4) += (accel_body.y() - r * u) * dt;

  const double qp = options_.position_noise_m, qh = options_.heading_noise_rad;
  const double qa = options_.accel_noise_mps2, qr = options_.yaw_accel_noise_rps2;
  const EkfState q(qp * qp, qp * qp, qh * qh, qa * qa, qa * qa, qr * qr);
  EkfCovariance FP = P_;
  for (const Entry& e : G) FP.row(e.i) += e.g * P_.row(e.j);
  P_ = FP;
  for (const Entry& e : G) P_.col(e.i) += e.g * FP.col(e.j);
  P_.diagonal() += q * dt;
  P_ = 0.5 * (P_ + P_.transpose());
}

template <int M>
double Ekf::update(const Eigen::Matrix<double, M, 6>& H, const Eigen::Matrix<double, M, 1>& y,
                   const Eigen::Matrix<double, M, M>& R) {
  const Eigen::Matrix<double, M, 6> HP = H * P_;
  const Eigen::Matrix<double, M, M> S = HP * H.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  const Eigen::Matrix<double, 6, M> K = ldlt.solve(HP).transpose();
  s_ += K * y;
  s_(2) = wrap_angle(s_(2));
  // Joseph form (I - KH) P (I - KH)^T + K R K^T, multiplied out into products of the M-row
  // factors: P - K HP - (K HP)^T + K S K^T (S = H P H^T + R), equal for any gain K.
  const EkfCovariance KHP = K * HP;
  P_ += K * S * K.transpose() - KHP - KHP.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
  return y.dot(ldlt.solve(y));
}

double Ekf::update_position(const Eigen::Vector2d& xy, double std) {
  const double sigma = std > 0.0 ? std : options_.gps_std_m;
  Eigen::Matrix<double, 2, 6> H = Eigen::Matrix<double, 2, 6>::Zero();
  H(0, 0) = 1.0;
  H(1, 1) = 1.0;
  const Eigen::Vector2d y = xy - s_.head<2>();
  return update<2>(H, y, Eigen::Matrix2d::Identity() * sigma * sigma);
}

double Ekf::update_heading(double psi, double std) {
  const double sigma = std > 0.0 ? std : options_.heading_std_rad;
  Eigen::Matrix<double, 1, 6> H = Eigen::Matrix<double, 1, 6>::Zero();
  H(0, 2) = 1.0;
  Eigen::Matrix<double, 1, 1> y;
  y(0) = wrap_angle(psi - s_(2));
  Eigen::Matrix<double, 1, 1> R;
  R(0) = sigma * sigma;
  return update<1>(H, y, R);
}

double Ekf::update_yaw_rate(double r, double std) {
  const double sigma = std > 0.0 ? std : options_.yaw_rate_std_rps;
  Eigen::Matrix<double, 1, 6> H = Eigen::Matrix<double, 1, 6>::Zero();
  H(0, 5) = 1.0;
  Eigen::Matrix<double, 1, 1> y;
  y(0) = r - s_(5);
  Eigen::Matrix<double, 1, 1> R;
  R(0) = sigma * sigma;
  return update<1>(H, y, R);
}

}  // namespace waverley::agent
