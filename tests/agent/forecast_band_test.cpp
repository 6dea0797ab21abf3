// The forecast band calibrated on the vehicle's own past forecasts: no band until enough have
// resolved, then the window's quantiles of the relative error; each forecast resolved only once
// its horizon has passed, against the energy measured over it.
#include "waverley/agent/forecast_band.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace waverley::agent {
namespace {

TEST(ForecastBand, NoBandUntilEnoughForecastsResolved) {
  ForecastBandOptions o;
  o.min_errors = 3;
  ForecastBand band(o);
  // Forecast 100 J over 10 s each second; the vehicle draws 11 J/s: every error +10 %.
  for (int t = 0; t <= 12; ++t) {
    const BandedForecast f = band.issue(t, 11.0 * t, 10.0, 100.0);
    // Resolved by t: the forecasts made at 0 .. t - 10.
    EXPECT_EQ(band.resolved(), static_cast<std::size_t>(std::max(0, t - 9))) << t;
    EXPECT_EQ(f.low_j.has_value(), t >= 12) << t;
  }
  const BandedForecast f = band.issue(13.0, 11.0 * 13, 10.0, 200.0);
  ASSERT_TRUE(f.low_j && f.high_j);
  EXPECT_NEAR(*f.low_j, 220.0, 1e-9);  // every error the same: a band of one point
  EXPECT_NEAR(*f.high_j, 220.0, 1e-9);
  EXPECT_EQ(band.banded(), 0u);  // none issued with a band has resolved
}

// Errors drawn from a known distribution: the band's ends are its quantiles, and the measured
// energies fall inside it as often as the coverage says.
TEST(ForecastBand, CoversWhatItSays) {
  ForecastBandOptions o;
  o.coverage = 0.9;
  o.window = 400;
  ForecastBand band(o);
  std::mt19937 rng(7);
  std::normal_distribution<double> relative_error(0.0, 0.1);
  double used = 0.0;
  const double horizon = 5.0;
  std::vector<double> truth;  // the energy each second will draw: 50 J with +-10 % noise
  for (int k = 0; k < 5000; ++k) truth.push_back(50.0 * (1.0 + relative_error(rng)));
  BandedForecast last;
  for (int t = 0; t + horizon < 5000; ++t) {
    // A forecast that knows the mean (250 J over 5 s) but not the noise.
    last = band.issue(t, used, horizon, 250.0);
    used += truth[static_cast<std::size_t>(t)];
  }
  ASSERT_TRUE(last.low_j && last.high_j);
  // The sum of 5 draws has a relative std of 0.1 / sqrt(5): the 90 % band is +-1.645 of it.
  const double half = 1.645 * 0.1 / std::sqrt(5.0) * 250.0;
  EXPECT_NEAR(*last.low_j, 250.0 - half, 0.25 * half);
  EXPECT_NEAR(*last.high_j, 250.0 + half, 0.25 * half);
  EXPECT_NEAR(static_cast<double>(band.hits()) / static_cast<double>(band.banded()), 0.9, 0.03);
}

// A manoeuvre that ends early takes its pending forecasts with it: they never resolve.
TEST(ForecastBand, AbandonedForecastsNeverResolve) {
  ForecastBand band;
  band.issue(0.0, 0.0, 30.0, 100.0);
  band.issue(1.0, 5.0, 1.5, 10.0);  // due at 2.5 s: within the slack of an end at 1 s
  band.abandon(1.0);
  band.resolve(100.0, 500.0);
  EXPECT_EQ(band.resolved(), 1u);
}

TEST(ForecastBandOptions, IsValidNamesTheBadField) {
  std::string why;
  ForecastBandOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.coverage = 1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("coverage"), std::string::npos);
  o = {};
  o.window = 5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("window"), std::string::npos);
  EXPECT_THROW(ForecastBand{o}, std::invalid_argument);
}

}  // namespace
}  // namespace waverley::agent
