// Navigation as the agent runs it: the sensor samples of a frame in time order into the EKF
// (predict to each sample's time with the latest accelerations, then update with the GPS fix or
// the IMU's heading and yaw rate), and a prediction to the tick's time. The filter starts at the
// first GPS fix once a heading has been seen. The anemometer's true wind, where the vehicle has
// one, is low-passed over kWindTimeConstantS (its noise is larger than a gust's change over that
// time). Used by the onboard agent, and by the planner's
// flight model to fly the same estimate the vehicle flies.
#pragma once

#include "waverley/agent/ekf.hpp"
#include "waverley/agent/vehicle_io.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace waverley::agent {

class Navigator {
 public:
  explicit Navigator(EkfOptions options = {});

  // Takes the frame's samples and predicts to t_s.
  void update(const SensorFrame& frame, double t_s);

  bool initialized() const { return ekf_.initialized(); }
  const Ekf& ekf() const { return ekf_; }
  Eigen::Vector3d eta() const { return ekf_.eta(); }
  Eigen::Vector3d nu() const { return ekf_.nu(); }
  // The true wind over ground (east, north, m/s, where the air moves to); none before the first
  // anemometer sample (or without one).
  const std::optional<Eigen::Vector2d>& wind() const { return wind_; }

  static constexpr double kWindTimeConstantS = 2.0;

 private:
  struct Sample {
    double t;
    const GpsFix* gps;
    const ImuSample* imu;
  };
  Ekf ekf_;
  double ekf_t_ = 0.0;
  std::optional<double> first_heading_;  // before the filter starts
  std::vector<Sample> samples_;          // kept: no allocation per tick
  Eigen::Vector2d last_accel_ = Eigen::Vector2d::Zero();
  std::optional<Eigen::Vector2d> wind_;
  double wind_t_ = 0.0;
};

}  // namespace waverley::agent
