// The energy monitor's low-passed voltage (voltage_time_constant_s), which the V_lim check uses:
// an exact first-order response to a step, the raw sample when the constant is 0.
#include "waverley/agent/energy_monitor.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace waverley::agent {
namespace {

// 12 V up to t = 10 s, then 11 V, sampled at 10 Hz from t = 0.
double step_voltage(int k) { return k <= 100 ? 12.0 : 11.0; }

TEST(EnergyMonitorFilter, StepReachesSixtyThreePercentAfterOneTimeConstant) {
  EnergyMonitorOptions o;
  o.voltage_time_constant_s = 5.0;
  EnergyMonitor m(o);
  for (int k = 0; k <= 100; ++k) ASSERT_TRUE(m.add_sample(0.1 * k, step_voltage(k), 2.0));
  EXPECT_DOUBLE_EQ(m.voltage_filtered_v(), 12.0);  // settled before the step
  double fraction_after_one_sample = 0.0;
  for (int k = 101; k <= 150; ++k) {  // 50 samples = 5 s = one time constant
    ASSERT_TRUE(m.add_sample(0.1 * k, step_voltage(k), 2.0));
    if (k == 101) fraction_after_one_sample = 12.0 - m.voltage_filtered_v();
  }
  EXPECT_DOUBLE_EQ(m.voltage_v(), 11.0);  // the raw sample is not filtered
  const double fraction = 12.0 - m.voltage_filtered_v();
  EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 1e-9);
  // One sample in, the filter has moved only dt / tau of the way, not the whole step.
  EXPECT_NEAR(fraction_after_one_sample, 1.0 - std::exp(-0.02), 1e-12);
  // Three time constants: 95 %.
  for (int k = 151; k <= 250; ++k) ASSERT_TRUE(m.add_sample(0.1 * k, step_voltage(k), 2.0));
  EXPECT_NEAR(12.0 - m.voltage_filtered_v(), 1.0 - std::exp(-3.0), 1e-9);
}

// The filter steps exactly for the time between samples, not per sample: uneven sampling gives
// the same value at the same time.
TEST(EnergyMonitorFilter, ExactForUnevenSampling) {
  EnergyMonitorOptions o;
  o.voltage_time_constant_s = 2.0;
  EnergyMonitor m(o);
  m.add_sample(0.0, 12.0, 1.0);
  m.add_sample(0.5, 10.0, 1.0);
  m.add_sample(0.6, 10.0, 1.0);
  m.add_sample(2.0, 10.0, 1.0);
  EXPECT_NEAR(m.voltage_filtered_v(), 10.0 + 2.0 * std::exp(-1.0), 1e-12);
}

TEST(EnergyMonitorFilter, FirstSampleInitialisesTheFilter) {
  EnergyMonitor m;  // default time constant
  EXPECT_TRUE(m.add_sample(0.0, 11.3, 1.0));
  EXPECT_DOUBLE_EQ(m.voltage_filtered_v(), 11.3);
}

TEST(EnergyMonitorFilter, ZeroTimeConstantIsTheRawSample) {
  EnergyMonitorOptions o;
  o.voltage_time_constant_s = 0.0;
  std::string error;
  ASSERT_TRUE(o.IsValid(&error)) << error;
  EnergyMonitor m(o);
  m.add_sample(0.0, 12.0, 1.0);
  m.add_sample(0.1, 9.5, 1.0);
  EXPECT_DOUBLE_EQ(m.voltage_filtered_v(), 9.5);
  m.add_sample(0.2, 12.25, 1.0);
  EXPECT_DOUBLE_EQ(m.voltage_filtered_v(), 12.25);
}

TEST(EnergyMonitorFilter, RejectedSamplesLeaveTheFilterAlone) {
  EnergyMonitorOptions o;
  o.voltage_time_constant_s = 0.0;
  EnergyMonitor m(o);
  m.add_sample(1.0, 12.0, 1.0);
  EXPECT_FALSE(m.add_sample(0.5, 5.0, 1.0));  // not after the previous sample
  EXPECT_FALSE(m.add_sample(2.0, std::numeric_limits<double>::quiet_NaN(), 1.0));
  EXPECT_DOUBLE_EQ(m.voltage_filtered_v(), 12.0);
}

TEST(EnergyMonitorFilter, IsValidRejectsNegativeOrNonFiniteTimeConstant) {
  EnergyMonitorOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;
  for (double bad :
       {-0.1, std::numeric_limits<double>::infinity(), std::numeric_limits<double>::quiet_NaN()}) {
    o.voltage_time_constant_s = bad;
    error.clear();
    EXPECT_FALSE(o.IsValid(&error)) << bad;
    EXPECT_NE(error.find("voltage_time_constant_s"), std::string::npos) << error;
  }
}

}  // namespace
}  // namespace waverley::agent
