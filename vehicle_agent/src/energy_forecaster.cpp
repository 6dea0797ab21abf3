#include "waverley/agent/energy_forecaster.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace waverley::agent {

double EnergyForecast::energy_at(double t) const {
  if (energy_j.empty() || !(t > 0.0)) return 0.0;
  const double position = t / step_s;  // in steps; energy_j[k] is at k + 1
  if (position >= steps()) return energy_j.back();
  const int k = static_cast<int>(std::floor(position));
  const double before = k == 0 ? 0.0 : energy_j[static_cast<std::size_t>(k - 1)];
  const double after = energy_j[static_cast<std::size_t>(k)];
  return before + (position - k) * (after - before);
}

PersistenceForecaster::PersistenceForecaster(double step_s, int window)
    : step_s_(step_s), recent_w_(static_cast<std::size_t>(std::max(window, 1)), 0.0) {
  if (!(step_s > 0.0)) throw std::invalid_argument("persistence forecaster: step_s must be > 0");
  if (window < 1) throw std::invalid_argument("persistence forecaster: window must be >= 1");
}

void PersistenceForecaster::reset() {
  next_ = 0;
  count_ = 0;
}

void PersistenceForecaster::observe(const ForecastObservation& now) {
  recent_w_[next_] = now.power_w;
  next_ = (next_ + 1) % recent_w_.size();
  count_ = std::min(count_ + 1, recent_w_.size());
}

void PersistenceForecaster::forecast(Pilot /*pilot*/, int steps, EnergyForecast& out) {
  out.step_s = step_s_;
  out.arrival_step = -1;
  out.energy_j.clear();
  out.power_w.clear();
  if (count_ == 0) return;
  const double power =
      std::accumulate(recent_w_.begin(), recent_w_.begin() + static_cast<std::ptrdiff_t>(count_),
                      0.0) /
      static_cast<double>(count_);
  for (int k = 1; k <= steps; ++k) {
    out.power_w.push_back(power);
    out.energy_j.push_back(power * k * step_s_);
  }
}

}  // namespace waverley::agent
