// The onboard battery estimator on the shared battery model: it follows the charge of a battery
// with another resistance than the vessel file's, learns that resistance from the load's swings,
// and corrects a charge the plan stated wrongly once the voltage says so (near the knee).
#include "waverley/agent/battery_estimator.hpp"
#include "waverley/energy_model/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace waverley::agent {
namespace {

constexpr double kCapacity = 302400.0;  // the trial ASV's 12 V 7 Ah SLA

energy::BatteryModel vessel_battery() {
  energy::BatteryModel m = energy::BatteryModel::sla(kCapacity, 12.0);
  m.limit_voltage_v = 10.2;
  m.capacity_std_j = 275.0;
  return m;
}

// A true battery (its own resistance and charge) under a cruise with a turn every 30 s, sampled
// at 10 Hz with the trial power sensor's noise; returns its true charge at the end.
double fly(BatteryEstimator& estimator, double true_soc, double true_resistance, double seconds,
           std::uint64_t seed = 1) {
  energy::BatteryModel truth = vessel_battery();
  truth.internal_resistance_ohm = true_resistance;
  energy::Rng noise(seed, 0);
  double soc = true_soc;
  const double dt = 0.1;
  for (int k = 0; k * dt < seconds; ++k) {
    const double t = k * dt;
    const double power = std::fmod(t, 30.0) < 8.0 ? 400.0 : 140.0;  // turns, then cruise
    const auto op = truth.operating_point(soc, power);
    estimator.add_sample(t, op.voltage_v + 0.01 * noise.normal(),
                         op.current_a + 0.008 * noise.normal());
    soc -= op.voltage_v * op.current_a * dt / kCapacity;
  }
  return soc;
}

TEST(BatteryEstimator, FollowsTheChargeAndLearnsTheResistance) {
  BatteryEstimator e(vessel_battery(), 0.5);
  const double soc = fly(e, 0.5, 0.08, 600.0);
  EXPECT_NEAR(e.state_of_charge(), soc, 0.01);
  EXPECT_NEAR(e.resistance_ohm(), 0.08, 0.01);  // from the vessel file's 0.05
  EXPECT_LT(e.resistance_std_ohm(), 0.01);
  // The usable energy is the model's from the estimated charge, at the learned resistance.
  energy::BatteryModel learned = vessel_battery();
  learned.internal_resistance_ohm = e.resistance_ohm();
  EXPECT_NEAR(e.usable_energy_j(24.0), learned.usable_energy_j(e.state_of_charge(), 24.0), 1e-6);
  EXPECT_GT(e.usable_energy_std_j(24.0), 0.0);
}

TEST(BatteryEstimator, NearTheKneeTheVoltageCorrectsAChargeStatedTooHigh) {
  // The plan says 15 %; the battery holds 8 %, on the steep part of the curve (a minute uses
  // about 4 % of it).
  BatteryEstimator e(vessel_battery(), 0.15);
  const double soc = fly(e, 0.08, 0.05, 60.0);
  ASSERT_GT(soc, 0.03);
  EXPECT_NEAR(e.state_of_charge(), soc, 0.015);
  EXPECT_LT(e.state_of_charge(), 0.1);
}

TEST(BatteryEstimator, CountsEnergyWhereTheVoltageSaysLittle) {
  // On the flat middle a count from the right start stays right.
  BatteryEstimator e(vessel_battery(), 0.7);
  const double soc = fly(e, 0.7, 0.05, 600.0, 2);
  EXPECT_NEAR(e.state_of_charge(), soc, 0.005);
}

TEST(BatteryEstimator, RefusesWhatIsNotABattery) {
  EXPECT_THROW(BatteryEstimator(vessel_battery(), 0.0), std::invalid_argument);
  energy::BatteryModel bad = vessel_battery();
  bad.capacity_j = -1.0;
  EXPECT_THROW(BatteryEstimator(bad, 0.5), std::invalid_argument);
  BatteryEstimatorOptions o;
  o.voltage_std_v = 0.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("voltage_std_v"), std::string::npos);
}

}  // namespace
}  // namespace waverley::agent
