#include "waverley/agent/forecast_band.hpp"

#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace waverley::agent {

bool ForecastBandOptions::IsValid(std::string* error) const {
  if (!(coverage > 0.0 && coverage < 1.0)) return invalid(error, "coverage must be in (0, 1)");
  if (min_errors < 1) return invalid(error, "min_errors must be >= 1");
  if (window < min_errors) return invalid(error, "window must be >= min_errors");
  return true;
}

ForecastBand::ForecastBand(ForecastBandOptions options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("forecast band: " + why);
  errors_.reserve(static_cast<std::size_t>(options_.window));
  sorted_.reserve(static_cast<std::size_t>(options_.window));
}

void ForecastBand::resolve(double t_s, double measured_j) {
  constexpr double kSlack = 1e-9;  // float times
  // Horizons differ (a forecast stops at its leg's end), so the due times are not in order:
  // every pending forecast is looked at; there are at most horizon / period of them.
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->due_s > t_s + kSlack) {
      ++it;
      continue;
    }
    const double drawn = measured_j - it->start_j;
    if (it->energy_j > 0.0) {
      const double error = drawn / it->energy_j - 1.0;
      if (errors_.size() < static_cast<std::size_t>(options_.window)) {
        errors_.push_back(error);
      } else {
        errors_[next_] = error;
        next_ = (next_ + 1) % errors_.size();
      }
      ++resolved_;
      if (it->low_j) {
        ++banded_;
        if (drawn >= *it->low_j && drawn <= *it->high_j) ++hits_;
      }
    }
    it = pending_.erase(it);
  }
}

BandedForecast ForecastBand::issue(double t_s, double measured_j, double horizon_s,
                                   double energy_j) {
  resolve(t_s, measured_j);
  BandedForecast out{horizon_s, energy_j, std::nullopt, std::nullopt};
  if (errors_.size() >= static_cast<std::size_t>(options_.min_errors) && energy_j > 0.0) {
    sorted_.assign(errors_.begin(), errors_.end());
    std::sort(sorted_.begin(), sorted_.end());
    const auto quantile = [&](double p) {  // linear between order statistics
      const double at = p * static_cast<double>(sorted_.size() - 1);
      const auto lo = static_cast<std::size_t>(std::floor(at));
      const std::size_t hi = std::min(lo + 1, sorted_.size() - 1);
      return sorted_[lo] + (at - static_cast<double>(lo)) * (sorted_[hi] - sorted_[lo]);
    };
    // Split-conformal's finite-sample correction: of n past errors, the ceil((n + 1) q)-th
    // bounds a new one with probability q, so the levels move out by (n + 1) / n.
    const double n = static_cast<double>(sorted_.size());
    const double upper = std::min(1.0, (1.0 - 0.5 * (1.0 - options_.coverage)) * (n + 1.0) / n);
    out.low_j = energy_j * (1.0 + quantile(1.0 - upper));
    out.high_j = energy_j * (1.0 + quantile(upper));
  }
  pending_.push_back({t_s + horizon_s, measured_j, energy_j, out.low_j, out.high_j});
  return out;
}

void ForecastBand::abandon(double t_s) {
  std::erase_if(pending_, [t_s](const Pending& p) { return p.due_s > t_s + kAbandonSlackS; });
}

}  // namespace waverley::agent
