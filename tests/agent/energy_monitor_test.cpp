#include "waverley/agent/energy_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace waverley::agent {
namespace {

// P(t) = 12 V * (2 + sin t) A at 10 Hz over [0, 10] s: E = 12 (20 + 1 - cos 10) J. The
// trapezoid's error is at most (b - a) h^2 / 12 * max|P''| = 10 * 0.01 / 12 * 12 = 0.1 J.
TEST(EnergyMonitor, TrapezoidAgainstTheAnalyticIntegral) {
  EnergyMonitor m;
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.1 * k;
    ASSERT_TRUE(m.add_sample(t, 12.0, 2.0 + std::sin(t)));
  }
  const double exact = 12.0 * (20.0 + 1.0 - std::cos(10.0));
  EXPECT_NEAR(m.energy_j(), exact, 0.1);
  EXPECT_GT(std::abs(m.energy_j() - exact), 1e-6);  // it is the trapezoid, not the exact value
  EXPECT_EQ(m.samples(), 101);
  EXPECT_EQ(m.gaps(), 0);
}

// Linear power is integrated exactly, whatever the (uneven) sampling.
TEST(EnergyMonitor, ExactForLinearPowerAndUnevenSteps) {
  EnergyMonitor m;
  const double times[] = {0.0, 0.05, 0.3, 0.31, 1.7, 2.0};
  for (double t : times) m.add_sample(t, 10.0, 1.0 + 0.5 * t);  // P = 10 + 5 t
  EXPECT_NEAR(m.energy_j(), 10.0 * 2.0 + 2.5 * 4.0, 1e-9);
  EXPECT_EQ(m.gaps(), 1);  // 0.31 -> 1.7 is longer than max_gap_s
  EXPECT_DOUBLE_EQ(m.voltage_v(), 10.0);
  EXPECT_DOUBLE_EQ(m.power_w(), 20.0);
}

TEST(EnergyMonitor, DatumsAndRejectedSamples) {
  EnergyMonitor m;
  m.add_sample(0.0, 12.0, 1.0);  // 12 W constant
  m.add_sample(10.0, 12.0, 1.0);
  m.mark_battery();  // o_b = 120
  m.add_sample(20.0, 12.0, 1.0);
  m.mark_plan_start();  // o_p = 240
  m.add_sample(30.0, 12.0, 1.0);
  m.mark_task_start();  // o_t = 360
  m.add_sample(35.0, 12.0, 1.0);
  EXPECT_DOUBLE_EQ(m.energy_j(), 420.0);
  EXPECT_DOUBLE_EQ(m.battery_energy_j(), 300.0);
  EXPECT_DOUBLE_EQ(m.plan_energy_j(), 180.0);
  EXPECT_DOUBLE_EQ(m.task_energy_j(), 60.0);

  EXPECT_FALSE(m.add_sample(35.0, 12.0, 1.0));  // not after the previous sample
  EXPECT_FALSE(m.add_sample(34.0, 12.0, 1.0));
  EXPECT_FALSE(m.add_sample(36.0, std::numeric_limits<double>::quiet_NaN(), 1.0));
  EXPECT_DOUBLE_EQ(m.energy_j(), 420.0);
  EXPECT_TRUE(m.add_sample(36.0, 12.0, 1.0));
  EXPECT_DOUBLE_EQ(m.energy_j(), 432.0);
}

}  // namespace
}  // namespace waverley::agent
