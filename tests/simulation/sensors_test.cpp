#include "waverley/simulation/sensors.hpp"

#include "sim_test_support.hpp"
#include "waverley/energy_model/dynamics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace waverley::simulation {
namespace {

TEST(Sensors, RatesOverTenSecondsAndExactSampleTimes) {
  SimulatedPlant plant(test::preset("waverley-asv"), test::ideal_options());
  const agent::SensorFrame all = test::run(plant, test::command({}), 10.0);
  ASSERT_EQ(all.gps.size(), 50u);
  ASSERT_EQ(all.imu.size(), 300u);
  ASSERT_EQ(all.power.size(), 100u);
  for (std::size_t k = 0; k < all.gps.size(); ++k) {
    EXPECT_EQ(all.gps[k].t_s, static_cast<double>(k + 1) / 5.0);
  }
  for (std::size_t k = 0; k < all.imu.size(); ++k) {
    EXPECT_EQ(all.imu[k].t_s, static_cast<double>(k + 1) / 30.0);
  }
  for (std::size_t k = 0; k < all.power.size(); ++k) {
    EXPECT_EQ(all.power[k].t_s, static_cast<double>(k + 1) / 10.0);
  }
  EXPECT_DOUBLE_EQ(plant.time_s(), 10.0);
}

TEST(Sensors, OneReadReturnsWhatWasProducedSinceTheLast) {
  SimulatedPlant plant(test::preset("waverley-asv"), test::ideal_options());
  agent::SensorFrame f = plant.read(0.05);  // steps 1..6 of 1/120 s
  EXPECT_EQ(f.imu.size(), 1u);              // t = 1/30
  EXPECT_TRUE(f.gps.empty());
  EXPECT_TRUE(f.power.empty());
  f = plant.read(1.0);
  EXPECT_EQ(f.imu.size(), 29u);
  EXPECT_EQ(f.gps.size(), 5u);
  EXPECT_EQ(f.power.size(), 10u);
  f = plant.read(1.0);  // same time: nothing new
  EXPECT_TRUE(f.imu.empty() && f.gps.empty() && f.power.empty());
  f = plant.read(0.5);  // earlier: nothing
  EXPECT_TRUE(f.imu.empty());
  EXPECT_DOUBLE_EQ(plant.time_s(), 1.0);
}

TEST(Sensors, NoiseStdIsTheOptions) {
  PlantOptions o = test::ideal_options();
  o.sensors.noise_scale = 1.0;
  o.initial_x_m = 10.0;
  o.initial_y_m = -4.0;
  o.initial_psi_rad = 0.7;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  std::vector<double> gx, gy, heading, rate, ax, ay, volt, amp;
  // At rest with no weather and no thrust: the truth is constant apart from the battery's slow
  // discharge, which is compared with the truth at the end of each 50 ms read.
  for (int k = 1; k <= 20 * 400; ++k) {
    const agent::SensorFrame f = plant.read(k * 0.05);
    for (const auto& g : f.gps) {
      gx.push_back(g.position_m.x() - plant.eta()(0));
      gy.push_back(g.position_m.y() - plant.eta()(1));
    }
    for (const auto& s : f.imu) {
      heading.push_back(energy::wrap_angle(s.heading_rad - plant.eta()(2)));
      rate.push_back(s.yaw_rate_rps - plant.nu()(2));
      ax.push_back(s.accel_mps2.x());
      ay.push_back(s.accel_mps2.y());
    }
    for (const auto& p : f.power) {
      volt.push_back(p.voltage_v - plant.battery().terminal_voltage_v());
      amp.push_back(p.current_a - plant.battery().current_a());
    }
  }
  ASSERT_EQ(gx.size(), 2000u);
  ASSERT_EQ(heading.size(), 12000u);
  ASSERT_EQ(volt.size(), 4000u);
  struct Check {
    const char* name;
    const std::vector<double>* values;
    double sigma;
  };
  const SensorOptions& s = o.sensors;
  for (const Check& c :
       {Check{"gps x", &gx, s.gps_std_m}, Check{"gps y", &gy, s.gps_std_m},
        Check{"heading", &heading, s.heading_std_rad}, Check{"yaw rate", &rate, s.yaw_rate_std_rps},
        Check{"a_x", &ax, s.accel_std_mps2}, Check{"a_y", &ay, s.accel_std_mps2},
        Check{"voltage", &volt, s.voltage_std_v}, Check{"current", &amp, s.current_std_a}}) {
    const test::Stats st = test::stats(*c.values);
    const double n = static_cast<double>(c.values->size());
    EXPECT_NEAR(st.std / c.sigma, 1.0, 0.08) << c.name;
    EXPECT_NEAR(st.mean / c.sigma, 0.0, 5.0 / std::sqrt(n)) << c.name;
  }
}

TEST(Sensors, NoiselessSamplesAreTheTruth) {
  PlantOptions o = test::ideal_options();
  o.initial_psi_rad = 3.0;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  const agent::ActuatorCommand turn = test::command({0.4, 0.5, 0.3});
  for (int k = 1; k <= 200; ++k) {
    plant.write(turn);
    const agent::SensorFrame f = plant.read(k * 0.05);
    // The last sample of the tick is at the plant's present time when the tick is a multiple of
    // the sensor's period.
    if (k % 4 == 0) {
      ASSERT_FALSE(f.gps.empty());
      EXPECT_EQ(f.gps.back().position_m, plant.eta().head<2>());
    }
    if (k % 2 == 0) {
      ASSERT_FALSE(f.power.empty());
      EXPECT_EQ(f.power.back().voltage_v, plant.battery().terminal_voltage_v());
      EXPECT_EQ(f.power.back().current_a, plant.battery().current_a());
    }
    if (k % 2 == 0) {
      ASSERT_FALSE(f.imu.empty());
      EXPECT_NEAR(f.imu.back().heading_rad, plant.eta()(2), 1e-12);
      EXPECT_EQ(f.imu.back().yaw_rate_rps, plant.nu()(2));
    }
  }
  EXPECT_GT(std::abs(plant.nu()(2)), 0.01);  // it did turn (and the heading wrapped past pi)
}

TEST(Sensors, AccelerationsAreTheSpecificForceInATurn) {
  // A steady turn: u' = v' = 0, so a_x = -r v and a_y = r u (centripetal).
  SimulatedPlant plant(test::preset("waverley-asv"), test::ideal_options());
  const agent::SensorFrame all = test::run(plant, test::command({0.0, 0.6, 0.4}), 120.0);
  const agent::ImuSample& last = all.imu.back();
  const double u = plant.nu()(0), v = plant.nu()(1), r = plant.nu()(2);
  ASSERT_GT(std::abs(r), 0.05);
  EXPECT_NEAR(last.accel_mps2.y(), r * u, 1e-6);
  EXPECT_NEAR(last.accel_mps2.x(), -r * v, 1e-6);
}

TEST(Sensors, AccelerationFromRestIsThrustOverSurgeMass) {
  protocol::Vessel vessel = test::preset("waverley-asv");
  for (auto& t : vessel.thrusters) t.time_constant_s = 0.0;
  SimulatedPlant plant(vessel, test::ideal_options());
  const energy::ThrusterSet set(vessel, energy::AllocationMode::kAutopilot);
  plant.write(test::command({0.0, set.duty_cycle(1, 20.0), set.duty_cycle(2, 20.0)}));
  const agent::SensorFrame f = plant.read(1.0 / 30.0);
  ASSERT_EQ(f.imu.size(), 1u);
  // 40 N on (m - X_udot) = 99 kg, less the damping of the speed picked up in 1/30 s.
  EXPECT_NEAR(f.imu[0].accel_mps2.x(), 40.0 / 99.0, 0.01);
  EXPECT_GT(f.imu[0].accel_mps2.x(), 0.0);
}

TEST(Sensors, HeadingBiasFaultShiftsTheMeanErrorAfterItsStartOnly) {
  PlantOptions o = test::ideal_options();
  o.sensors.noise_scale = 1.0;
  o.sensors.heading_bias_rad = 0.2;
  o.sensors.heading_bias_start_s = 30.0;
  o.initial_psi_rad = 0.5;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  const agent::SensorFrame all = test::run(plant, test::command({}), 60.0);
  std::vector<double> before, after;
  for (const agent::ImuSample& s : all.imu) {
    const double error = energy::wrap_angle(s.heading_rad - 0.5);
    (s.t_s < 30.0 ? before : after).push_back(error);
  }
  ASSERT_EQ(before.size(), 899u);
  ASSERT_EQ(after.size(), 901u);
  EXPECT_NEAR(test::stats(before).mean, 0.0, 0.006);
  EXPECT_NEAR(test::stats(after).mean, 0.2, 0.006);
  EXPECT_DOUBLE_EQ(plant.eta()(2), 0.5);  // the truth is untouched
}

// The anemometer reads the true wind over ground (gusts included) with its noise, at its rate;
// its noise has its own stream, so the other sensors read the same with it or without it.
TEST(Sensors, AnemometerReadsTheTrueWindAndLeavesTheOtherSensorsAlone) {
  PlantOptions o = test::ideal_options();
  o.sensors.noise_scale = 1.0;
  o.weather.wind_speed_mps = 5.0;
  o.weather.wind_from_deg = 90.0;  // from the east: the air moves west
  o.weather.gust_std_mps = 0.5;
  PlantOptions without = o;
  without.sensors.wind_rate_hz = 0;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  SimulatedPlant bare(test::preset("waverley-asv"), without);
  std::vector<double> east, north;
  for (int k = 1; k <= 20 * 600; ++k) {
    const agent::SensorFrame f = plant.read(k * 0.05);
    const agent::SensorFrame g = bare.read(k * 0.05);
    EXPECT_TRUE(g.wind.empty());
    ASSERT_EQ(f.gps.size(), g.gps.size());
    for (std::size_t i = 0; i < f.gps.size(); ++i) {
      ASSERT_EQ(f.gps[i].position_m, g.gps[i].position_m);
    }
    for (const agent::WindSample& w : f.wind) {
      // Read at the end of a 50 ms tick: the gust has not moved measurably since the sample.
      east.push_back(w.velocity_mps.x() - plant.wind_velocity().x());
      north.push_back(w.velocity_mps.y() - plant.wind_velocity().y());
    }
  }
  ASSERT_EQ(east.size(), 1200u);               // 2 Hz for 600 s
  EXPECT_LT(plant.wind_velocity().x(), -3.0);  // westward
  for (const std::vector<double>* errors : {&east, &north}) {
    const test::Stats st = test::stats(*errors);
    EXPECT_NEAR(st.std / o.sensors.wind_std_mps, 1.0, 0.1);
    EXPECT_NEAR(st.mean, 0.0, 0.05);
  }
}

TEST(SensorOptions, IsValidNamesTheBadField) {
  std::string why;
  SensorOptions o;
  EXPECT_TRUE(o.IsValid(&why));
  o.gps_rate_hz = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("gps_rate_hz"), std::string::npos);
  o = {};
  o.heading_std_rad = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("heading_std_rad"), std::string::npos);
  o = {};
  o.noise_scale = NAN;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("noise_scale"), std::string::npos);
  o = {};
  o.heading_bias_rad = INFINITY;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("heading_bias_rad"), std::string::npos);
  o = {};
  o.wind_rate_hz = 0;  // no anemometer
  EXPECT_TRUE(o.IsValid(&why));
  o.wind_rate_hz = -2;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("wind_rate_hz"), std::string::npos);
}

}  // namespace
}  // namespace waverley::simulation
