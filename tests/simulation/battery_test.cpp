#include "waverley/simulation/battery.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace waverley::simulation {
namespace {

constexpr double kCapacity = 302400.0;  // the trial ASV's 12 V 7 Ah SLA

TEST(SlaCurve, FullToTenPercentWithAKneeTowardsEmpty) {
  EXPECT_DOUBLE_EQ(sla_open_circuit_voltage_v(1.0), 12.8);
  EXPECT_DOUBLE_EQ(sla_open_circuit_voltage_v(0.1), 11.8);
  EXPECT_DOUBLE_EQ(sla_open_circuit_voltage_v(0.0), 10.5);
  EXPECT_DOUBLE_EQ(sla_open_circuit_voltage_v(2.0), 12.8);  // clamped
  double previous = 0.0;
  for (int k = 0; k <= 100; ++k) {
    const double v = sla_open_circuit_voltage_v(k / 100.0);
    EXPECT_GT(v, previous) << k;
    previous = v;
  }
  // The knee: the slope below 10 % is far steeper than in the middle of the range.
  const double slope_low =
      (sla_open_circuit_voltage_v(0.1) - sla_open_circuit_voltage_v(0.0)) / 0.1;
  const double slope_mid =
      (sla_open_circuit_voltage_v(0.6) - sla_open_circuit_voltage_v(0.4)) / 0.2;
  EXPECT_GT(slope_low, 5.0 * slope_mid);
}

TEST(SlaCurve, StateOfChargeInvertsTheCurve) {
  for (int k = 0; k <= 100; ++k) {
    const double soc = k / 100.0;
    EXPECT_NEAR(energy::sla_state_of_charge(sla_open_circuit_voltage_v(soc)), soc, 1e-12) << k;
  }
  EXPECT_EQ(energy::sla_state_of_charge(9.0), 0.0);
  EXPECT_EQ(energy::sla_state_of_charge(13.5), 1.0);
  EXPECT_NEAR(energy::sla_slope_v(0.02), (11.40 - 10.50) / 0.05, 1e-12);
  EXPECT_NEAR(energy::sla_slope_v(0.55), (12.32 - 12.22) / 0.1, 1e-12);
}

TEST(BatteryModel, UsableEnergyEndsWhereTheLoadMeetsTheCutOff) {
  energy::BatteryModel m = energy::BatteryModel::sla(kCapacity, 12.0);
  m.supply_floor_v = 0.0;
  EXPECT_EQ(m.cutoff_voltage_v(), 0.0);
  EXPECT_EQ(m.cutoff_state_of_charge(140.0), 0.0);  // no cut-off: all of it
  m.limit_voltage_v = 10.2;
  EXPECT_EQ(m.cutoff_voltage_v(), 10.2);
  const double cutoff = m.cutoff_state_of_charge(140.0);
  // At the cut-off the load's operating point is at V_lim.
  const auto op = m.operating_point(cutoff, 140.0);
  EXPECT_NEAR(op.voltage_v, 10.2, 1e-9);
  EXPECT_NEAR(op.voltage_v * op.current_a, 140.0, 1e-9);
  // About 2 % of the charge on this curve at a cruise load.
  EXPECT_GT(cutoff, 0.015);
  EXPECT_LT(cutoff, 0.03);
  // A larger load stops sooner; none leaves what is above V_lim at rest (all of this curve).
  EXPECT_GT(m.cutoff_state_of_charge(400.0), cutoff);
  EXPECT_NEAR(m.cutoff_state_of_charge(0.0), 0.0, 1e-12);  // V_oc(0) = 10.5 > 10.2
  EXPECT_NEAR(m.usable_energy_j(0.2, 140.0), (0.2 - cutoff) * kCapacity, 1e-6);
  EXPECT_EQ(m.usable_energy_j(0.5 * cutoff, 140.0), 0.0);
  m.capacity_std_j = 275.0;
  EXPECT_NEAR(m.usable_energy_std_j(0.2, 140.0), (0.2 - cutoff) * 275.0, 1e-9);
  // The ESCs' floor above V_lim is the cut-off: the trial ASV's hotel load alone meets it at
  // about 0.6 % of the charge.
  m.supply_floor_v = 10.5;
  EXPECT_EQ(m.cutoff_voltage_v(), 10.5);
  EXPECT_NEAR(m.operating_point(m.cutoff_state_of_charge(23.78), 23.78).voltage_v, 10.5, 1e-9);
  EXPECT_GT(m.cutoff_state_of_charge(23.78), 0.004);
  EXPECT_LT(m.cutoff_state_of_charge(23.78), 0.008);
}

TEST(BatteryModel, TheVesselsBatteryIsTheModel) {
  protocol::Battery b;
  b.capacity_j = kCapacity;
  b.capacity_std_j = 275.0;
  b.nominal_voltage_v = 24.0;
  b.limit_voltage_v = 20.4;
  b.internal_resistance_ohm = 0.08;
  b.supply_floor_v = 21.0;
  const energy::BatteryModel m = energy::battery_model(b);
  EXPECT_EQ(m.capacity_j, kCapacity);
  EXPECT_EQ(m.internal_resistance_ohm, 0.08);
  EXPECT_EQ(m.supply_floor_v, 21.0);
  EXPECT_DOUBLE_EQ(m.open_circuit_voltage_v(1.0), 25.6);
  Battery plant(m);
  EXPECT_EQ(plant.supply_floor_v(), 21.0);
  EXPECT_NEAR(plant.operating_point(100.0).voltage_v, m.operating_point(1.0, 100.0).voltage_v,
              1e-12);
  std::string why;
  b.internal_resistance_ohm = -1.0;
  EXPECT_FALSE(energy::battery_model(b).IsValid(&why));
  EXPECT_NE(why.find("internal_resistance_ohm"), std::string::npos);
}

TEST(Battery, TerminalVoltageFallsWithLoad) {
  Battery battery(kCapacity, 12.0);
  double previous = battery.open_circuit_voltage_v();
  EXPECT_DOUBLE_EQ(battery.terminal_voltage_v(), 12.8);  // at rest
  for (double p : {25.0, 100.0, 300.0, 600.0}) {
    const Battery::OperatingPoint op = battery.operating_point(p);
    ASSERT_TRUE(op.feasible) << p;
    EXPECT_LT(op.voltage_v, previous) << p;
    // P = V I and V = V_oc - I R.
    EXPECT_NEAR(op.voltage_v * op.current_a, p, 1e-9);
    EXPECT_NEAR(op.voltage_v, 12.8 - 0.05 * op.current_a, 1e-12);
    previous = op.voltage_v;
  }
  // The physical root: above half the open-circuit voltage.
  EXPECT_GT(battery.operating_point(800.0).voltage_v, 6.4);
}

TEST(Battery, TerminalVoltageFallsWithStateOfCharge) {
  Battery battery(kCapacity, 12.0);
  double previous = 1e9;
  for (int k = 0; k < 9; ++k) {
    battery.draw(100.0, 0.1 * kCapacity / 100.0);  // 10 % of the capacity each
    EXPECT_NEAR(battery.state_of_charge(), 1.0 - 0.1 * (k + 1), 1e-9);
    EXPECT_LT(battery.terminal_voltage_v(), previous);
    previous = battery.terminal_voltage_v();
  }
  EXPECT_FALSE(battery.depleted());
}

TEST(Battery, EnergyDrawnIsTheIntegralOfTerminalPower) {
  Battery battery(kCapacity, 12.0);
  double integral = 0.0;
  const double dt = 1.0 / 120.0;
  for (int k = 0; k < 12000; ++k) {
    const double p = 60.0 + 40.0 * std::sin(0.01 * k);
    ASSERT_TRUE(battery.draw(p, dt));
    integral += p * dt;
  }
  EXPECT_NEAR(battery.energy_used_j(), integral, 1e-9 * integral);
  EXPECT_NEAR(battery.state_of_charge(), 1.0 - integral / kCapacity, 1e-12);
}

TEST(Battery, InitialStateOfChargeAndNominalVoltageScale) {
  BatteryOptions o;
  o.initial_state_of_charge = 0.5;
  Battery battery(1e6, 24.0, o);
  EXPECT_DOUBLE_EQ(battery.open_circuit_voltage_v(), 2.0 * 12.22);
  EXPECT_DOUBLE_EQ(battery.state_of_charge(), 0.5);
}

TEST(Battery, DepletedWhenTheChargeIsGone) {
  BatteryOptions o;
  o.initial_state_of_charge = 0.01;  // 3,024 J left
  Battery battery(kCapacity, 12.0, o);
  int steps = 0;
  while (!battery.depleted() && steps < 100000) {
    battery.draw(100.0, 0.1);
    ++steps;
  }
  EXPECT_TRUE(battery.depleted());
  EXPECT_NEAR(steps * 10.0, 3024.0, 10.0);
  EXPECT_EQ(battery.state_of_charge(), 0.0);
  EXPECT_EQ(battery.terminal_voltage_v(), 0.0);
  EXPECT_EQ(battery.current_a(), 0.0);
  EXPECT_FALSE(battery.draw(10.0, 0.1));  // latched
}

TEST(Battery, VoltageCollapsesAboveTheMaximumPower) {
  Battery battery(kCapacity, 12.0);
  const double p_max = 12.8 * 12.8 / (4.0 * 0.05);
  EXPECT_NEAR(battery.max_power_w(), p_max, 1e-9);
  EXPECT_TRUE(battery.operating_point(0.99 * p_max).feasible);
  EXPECT_FALSE(battery.operating_point(1.01 * p_max).feasible);
  EXPECT_FALSE(battery.draw(1.01 * p_max, 0.01));
  EXPECT_TRUE(battery.depleted());
  EXPECT_EQ(battery.energy_used_j(), 0.0);
}

TEST(Battery, PowerAtVoltageInvertsTheOperatingPoint) {
  BatteryOptions o;
  o.initial_state_of_charge = 0.6;
  Battery battery(kCapacity, 12.0, o);
  const double p = battery.power_at_voltage_w(10.5);
  EXPECT_NEAR(p, 10.5 * (12.32 - 10.5) / 0.05, 1e-9);
  EXPECT_NEAR(battery.operating_point(p).voltage_v, 10.5, 1e-9);
  EXPECT_EQ(battery.power_at_voltage_w(13.0), 0.0);  // above V_oc
  EXPECT_DOUBLE_EQ(battery.supply_floor_v(), 10.5);
  EXPECT_DOUBLE_EQ(Battery(kCapacity, 24.0).supply_floor_v(), 21.0);  // scaled
}

TEST(Battery, NoResistanceMeansNoSag) {
  BatteryOptions o;
  o.internal_resistance_ohm = 0.0;
  Battery battery(kCapacity, 12.0, o);
  const Battery::OperatingPoint op = battery.operating_point(1000.0);
  EXPECT_TRUE(op.feasible);
  EXPECT_DOUBLE_EQ(op.voltage_v, 12.8);
  EXPECT_DOUBLE_EQ(op.current_a, 1000.0 / 12.8);
}

TEST(BatteryOptions, IsValidNamesTheBadField) {
  std::string why;
  BatteryOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.initial_state_of_charge = 1.5;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("initial_state_of_charge"), std::string::npos);
  o = {};
  o.internal_resistance_ohm = -0.1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("internal_resistance_ohm"), std::string::npos);
  o = {};
  o.supply_floor_v = NAN;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("supply_floor_v"), std::string::npos);
  EXPECT_THROW(Battery(0.0, 12.0), std::invalid_argument);
  EXPECT_THROW(Battery(1.0, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace waverley::simulation
