#include "waverley/agent/weather_correction.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::agent {
namespace {

// A leg ahead is flown from rest at its start facing its end: the difference is the weather's,
// and a turn there costs alike in both winds to first order.
Eigen::Vector3d at_rest_facing(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return {from.x(), from.y(), d.squaredNorm() > 0.0 ? std::atan2(d.y(), d.x()) : 0.0};
}

}  // namespace

double WeatherCorrection::extra(const Pilot& pilot, const Eigen::Vector3d& eta,
                                const Eigen::Vector3d& nu, const Eigen::Vector2d& to,
                                const Eigen::Vector2d& measured, const Eigen::Vector2d& forecast,
                                double gust) const {
  // A flight that cannot arrive in the measured wind: more than any battery here holds.
  constexpr double kNoArrivalJ = 1e9;
  const double in_forecast = flight_.energy_j(pilot, eta, nu, to, forecast, gust);
  if (!std::isfinite(in_forecast)) return 0.0;
  const double in_measured = flight_.energy_j(pilot, eta, nu, to, measured, gust);
  return std::isfinite(in_measured) ? in_measured - in_forecast : kNoArrivalJ;
}

void WeatherCorrection::update(const WeatherCorrectionInput& in) {
  if (in.t_s < next_s_) return;
  const protocol::RouteWorlds* worlds = in.worlds;
  const std::size_t legs = in.stops.size() < 2 ? 0 : in.stops.size() - 1;
  if (worlds == nullptr || worlds->empty() || in.pilot == nullptr || !in.wind ||
      in.wind->seconds < protocol::kMinMeasuredWindS || legs == 0) {
    return;  // (at once when the wind is known)
  }
  next_s_ = in.t_s + kPeriodS;
  ready_ = true;
  Eigen::Vector2d forecast = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < worlds->size(); ++i) {
    forecast += Eigen::Vector2d(worlds->wind_east_mps[i], worlds->wind_north_mps[i]);
  }
  forecast /= static_cast<double>(worlds->size());
  double spread2 = 0.0;
  for (std::size_t i = 0; i < worlds->size(); ++i) {
    spread2 += (Eigen::Vector2d(worlds->wind_east_mps[i], worlds->wind_north_mps[i]) - forecast)
                   .squaredNorm();
  }
  const double spread = std::sqrt(spread2 / static_cast<double>(worlds->size()));
  const Eigen::Vector2d measured(in.wind->east_mps, in.wind->north_mps);
  if ((measured - forecast).norm() <= std::max(1.0, 2.0 * spread)) {
    legs_.clear();
    whole_.clear();
    stops_.clear();
    home_ = 0.0;
    return;
  }
  const double gust = in.wind->gust_mps;
  const Eigen::Vector2d& home = in.stops.back();
  home_ = extra(*in.pilot, in.eta, in.nu, home, measured, forecast, gust);
  if (in.returning_home) {
    legs_.assign(1, home_);
    whole_ = legs_;
    stops_.clear();
    return;
  }
  // The whole legs (the current one and those before it too: a completed leg is measured against
  // its whole), flown again only when their route or the wind has moved.
  if (stops_ != in.stops || (measured - wind_).norm() > 0.3 || whole_.size() != legs) {
    whole_.assign(legs, 0.0);
    for (std::size_t l = 0; l < legs; ++l) {
      const Eigen::Vector3d start = at_rest_facing(in.stops[l], in.stops[l + 1]);
      whole_[l] = extra(*in.pilot, start, Eigen::Vector3d::Zero(), in.stops[l + 1], measured,
                        forecast, gust);
    }
    stops_ = in.stops;
    wind_ = measured;
  }
  legs_ = whole_;
  // The current leg's rest, from where the vehicle is.
  const auto current = static_cast<std::size_t>(std::max(in.leg, 0));
  if (current < legs) {
    legs_[current] =
        extra(*in.pilot, in.eta, in.nu, in.stops[current + 1], measured, forecast, gust);
  }
}

}  // namespace waverley::agent
