#include "waverley/agent/navigator.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::agent {

Navigator::Navigator(EkfOptions options) : ekf_(options) {}

void Navigator::update(const SensorFrame& frame, double t_s) {
  for (const WindSample& w : frame.wind) {
    if (!wind_) {
      wind_ = w.velocity_mps;
    } else if (w.t_s > wind_t_) {
      const double gain = 1.0 - std::exp(-(w.t_s - wind_t_) / kWindTimeConstantS);
      *wind_ += gain * (w.velocity_mps - *wind_);
    }
    wind_t_ = std::max(wind_t_, w.t_s);
  }
  samples_.clear();
  for (const GpsFix& g : frame.gps) samples_.push_back({g.t_s, &g, nullptr});
  for (const ImuSample& i : frame.imu) samples_.push_back({i.t_s, nullptr, &i});
  std::stable_sort(samples_.begin(), samples_.end(),
                   [](const Sample& a, const Sample& b) { return a.t < b.t; });
  for (const Sample& s : samples_) {
    if (!ekf_.initialized()) {
      if (s.imu) {
        first_heading_ = s.imu->heading_rad;
      } else if (first_heading_) {
        ekf_.initialize({s.gps->position_m.x(), s.gps->position_m.y(), *first_heading_});
        ekf_t_ = s.t;
      }
      continue;
    }
    if (s.t > ekf_t_) {
      ekf_.predict(s.t - ekf_t_, last_accel_);
      ekf_t_ = s.t;
    }
    if (s.gps) {
      ekf_.update_position(s.gps->position_m);
    } else {
      ekf_.update_heading(s.imu->heading_rad);
      ekf_.update_yaw_rate(s.imu->yaw_rate_rps);
      last_accel_ = s.imu->accel_mps2;
    }
  }
  if (ekf_.initialized() && t_s > ekf_t_) {
    ekf_.predict(t_s - ekf_t_, last_accel_);
    ekf_t_ = t_s;
  }
}

}  // namespace waverley::agent
