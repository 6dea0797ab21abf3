#include "waverley/simulation/gust.hpp"

#include "sim_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace waverley::simulation {
namespace {

using test::kStep;

TEST(GustProcess, LongRunMeanAndStdAreTheOptions) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    GustProcess gust(4.0, 1.0, 8.0, kStep, seed, 7);
    // 20,000 s is about 1,250 independent 2T windows: the mean is good to ~0.03 (1 sigma), the
    // std to ~2 %.
    std::vector<double> samples;
    samples.reserve(200000);
    for (int k = 0; k < 20000 * 120; ++k) {
      gust.step();
      if (k % 12 == 0) samples.push_back(gust.speed_mps());
    }
    const test::Stats s = test::stats(samples);
    EXPECT_NEAR(s.mean, 4.0, 0.12) << seed;
    EXPECT_NEAR(s.std, 1.0, 0.08) << seed;
  }
}

TEST(GustProcess, AutocorrelationAtOneTimeConstantIsOneOverE) {
  const double tau = 8.0;
  GustProcess gust(0.0, 1.0, tau, kStep, 11, 0);
  const int lag = static_cast<int>(tau / kStep);
  std::vector<double> x;
  x.reserve(30000 * 120 / 24);
  for (int k = 0; k < 30000 * 120; ++k) {
    gust.step();
    if (k % 24 == 0) x.push_back(gust.unclipped_mps());
  }
  const int lag_samples = lag / 24;
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i + static_cast<std::size_t>(lag_samples) < x.size(); ++i) {
    num += x[i] * x[i + static_cast<std::size_t>(lag_samples)];
  }
  for (double v : x) den += v * v;
  EXPECT_NEAR(num / den, std::exp(-1.0), 0.06);
}

TEST(GustProcess, SpeedIsClippedAtZero) {
  GustProcess gust(0.5, 2.0, 8.0, kStep, 5, 0);
  bool saw_negative_process = false;
  for (int k = 0; k < 120 * 600; ++k) {
    EXPECT_GE(gust.step(), 0.0);
    if (gust.unclipped_mps() < 0.0) saw_negative_process = true;
  }
  EXPECT_TRUE(saw_negative_process);
}

TEST(GustProcess, NoGustsIsTheConstantMean) {
  GustProcess gust(3.0, 0.0, 8.0, kStep, 5, 0);
  for (int k = 0; k < 1000; ++k) EXPECT_EQ(gust.step(), 3.0);
}

TEST(GustProcess, SameSeedSameGusts) {
  GustProcess a(3.0, 1.0, 8.0, kStep, 9, 4), b(3.0, 1.0, 8.0, kStep, 9, 4),
      c(3.0, 1.0, 8.0, kStep, 10, 4);
  bool differs = false;
  for (int k = 0; k < 1000; ++k) {
    const double va = a.step();
    EXPECT_EQ(va, b.step());
    if (va != c.step()) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(GustProcess, RejectsBadParameters) {
  EXPECT_THROW(GustProcess(1.0, 1.0, 0.0, kStep, 1, 0), std::invalid_argument);
  EXPECT_THROW(GustProcess(1.0, -1.0, 8.0, kStep, 1, 0), std::invalid_argument);
}

TEST(PlantWind, MeanSpeedStdAndDirectionFromTheOptions) {
  PlantOptions o = test::ideal_options();
  o.weather.wind_speed_mps = 5.0;
  o.weather.wind_from_deg = 270.0;  // from the west: the air moves east
  o.weather.gust_std_mps = 1.0;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  std::vector<double> speeds;
  for (int k = 1; k <= 20 * 4000; ++k) {
    plant.read(k * 0.05);
    speeds.push_back(plant.wind_speed_mps());
    const Eigen::Vector2d w = plant.wind_velocity();
    ASSERT_NEAR(w.norm(), plant.wind_speed_mps(), 1e-12);
    ASSERT_GE(w.x(), 0.0);
    ASSERT_NEAR(w.y(), 0.0, 1e-9 * (1.0 + w.norm()));
  }
  const test::Stats s = test::stats(speeds);
  EXPECT_NEAR(s.mean, 5.0, 0.3);
  EXPECT_NEAR(s.std, 1.0, 0.2);
}

}  // namespace
}  // namespace waverley::simulation
