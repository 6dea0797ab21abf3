// The forecast's band, calibrated on the vehicle's own forecasts (issue 13, telemetry): every
// forecast is kept until its horizon has passed, then its relative error against the energy the
// vehicle measured over that time joins a window of recent errors; the band of a new forecast is
// the window's central `coverage` quantiles applied to it. An empirical (split-conformal) band:
// it needs no model of the forecaster's error, follows the weather as it changes, and is checked
// as it goes (hits over banded: how often the measured energy fell inside the band that was
// issued). Errors are exchangeable only within one kind of manoeuvre: the agent keeps a band per
// kind (transits, holds) and abandons the pending forecasts of a manoeuvre that ended before they
// were due (what the vehicle drew after it is another manoeuvre's).
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

struct ForecastBandOptions {
  double coverage = 0.95;  // the band's central probability, in (0, 1)
  // Resolved errors the quantiles are taken over (the most recent): ten minutes of forecasts at
  // one a second. Consecutive forecasts overlap and their errors are correlated, so a short
  // window holds few independent ones and under-covers (measured: docs/performance.md).
  int window = 600;     // >= min_errors
  int min_errors = 10;  // no band before this many forecasts have resolved, >= 1

  bool IsValid(std::string* error) const;
};

struct BandedForecast {
  double horizon_s = 0.0;
  double energy_j = 0.0;                // expected to be drawn over the horizon
  std::optional<double> low_j, high_j;  // the band, once calibrated
};

class ForecastBand {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit ForecastBand(ForecastBandOptions options = {});

  // Resolves the forecasts whose horizon has passed by t_s, `measured_j` the battery energy
  // used so far (monotone in time), then issues this forecast of `energy_j` over `horizon_s`
  // made at t_s and returns it with its band.
  BandedForecast issue(double t_s, double measured_j, double horizon_s, double energy_j);
  // Resolves what is due without issuing (call every tick while forecasts are pending).
  void resolve(double t_s, double measured_j);
  // Drops the pending forecasts due after t_s + kAbandonSlackS (their manoeuvre ended at t_s).
  void abandon(double t_s);
  // A transit forecast stops at the pilot copy's arrival, which may come this much after the
  // vehicle's own without the forecast being of another manoeuvre.
  static constexpr double kAbandonSlackS = 2.0;

  std::size_t resolved() const { return resolved_; }
  // Resolved forecasts that were issued with a band, and those inside it.
  std::size_t banded() const { return banded_; }
  std::size_t hits() const { return hits_; }

 private:
  struct Pending {
    double due_s, start_j, energy_j;
    std::optional<double> low_j, high_j;
  };
  ForecastBandOptions options_;
  std::deque<Pending> pending_;  // not in due order: horizons differ (see resolve)
  std::vector<double> errors_;   // ring of relative errors (measured / forecast - 1)
  std::size_t next_ = 0, resolved_ = 0, banded_ = 0, hits_ = 0;
  mutable std::vector<double> sorted_;  // scratch for the quantiles
};

}  // namespace waverley::agent
