#include "waverley/simulation/plant.hpp"

#include "sim_test_support.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/energy_model/power_curve.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/energy_model/thruster_set.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>

namespace waverley::simulation {
namespace {

using energy::AllocationMode;

// The surge speed where the true hull's damping and the still air's drag on the windage balance
// `thrust` (pure surge: C(nu) nu has no surge component without sway and yaw).
double steady_surge_speed(const protocol::Hull& geometry, double thrust) {
  const energy::HullModel hull = energy::HullModel::from(geometry);
  const energy::EnvironmentState calm;
  double lo = 0.0, hi = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    const energy::Vector3 nu{mid, 0.0, 0.0};
    const double resistance =
        hull.damping_force(nu)(0) - energy::wind_load(geometry, calm, 0.0, nu)(0);
    (resistance < thrust ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

TEST(Plant, ConstantDutyReachesTheSpeedTheDynamicsPredict) {
  for (const char* name : {"waverley-asv", "otter"}) {
    const protocol::Vessel vessel = test::preset(name);
    SimulatedPlant plant(vessel, test::ideal_options());
    const energy::ThrusterSet set(vessel, AllocationMode::kAutopilot);
    // The same thrust on both aft thrusters (the two have different command maps): no yaw moment.
    const double f = 15.0;
    std::vector<double> duty(static_cast<std::size_t>(set.size()), 0.0);
    const int first_aft = set.size() - 2;
    duty[static_cast<std::size_t>(first_aft)] = set.duty_cycle(first_aft, f);
    duty[static_cast<std::size_t>(first_aft + 1)] = set.duty_cycle(first_aft + 1, f);
    test::run(plant, test::command(duty), 90.0);
    const double expected = steady_surge_speed(vessel.hull, 2.0 * f);
    EXPECT_NEAR(plant.nu()(0), expected, 1e-4) << name;
    EXPECT_NEAR(plant.nu()(1), 0.0, 1e-9) << name;
    EXPECT_NEAR(plant.nu()(2), 0.0, 1e-9) << name;
    EXPECT_NEAR(plant.eta()(1), 0.0, 1e-6) << name;
    EXPECT_GT(plant.eta()(0), 0.8 * expected * 90.0) << name;
    // Electrical power: the curves at 15 N each plus the hotel load.
    const double thrust_power = 2.0 * energy::thruster_power_w(vessel.thrusters.back().power, f);
    EXPECT_NEAR(plant.power_w(), thrust_power + vessel.hotel.mean_w, 1e-6) << name;
  }
}

TEST(Plant, CurrentCarriesAnUnpoweredVessel) {
  PlantOptions o = test::ideal_options();
  o.weather.current_speed_mps = 0.2;
  o.weather.current_to_deg = 0.0;  // towards north
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  test::run(plant, test::command({}), 120.0);
  // Over ground it moves with the water: the relative velocity has decayed. (The sway-yaw
  // coupling N_v turns it a little on the way, so compare in the earth frame.)
  const double c = std::cos(plant.eta()(2)), s = std::sin(plant.eta()(2));
  const double east = c * plant.nu()(0) - s * plant.nu()(1);
  const double north = s * plant.nu()(0) + c * plant.nu()(1);
  EXPECT_NEAR(east, 0.0, 1e-4);
  EXPECT_NEAR(north, 0.2, 1e-4);
  EXPECT_NEAR(plant.current_velocity().y(), 0.2, 1e-12);
  EXPECT_GT(plant.eta()(1), 0.2 * 100.0);
  EXPECT_LT(std::abs(plant.eta()(0)), 0.05 * plant.eta()(1));
}

TEST(Plant, WindPushesTheVesselDownwind) {
  PlantOptions o = test::ideal_options();
  o.weather.wind_speed_mps = 6.0;
  o.weather.wind_from_deg = 90.0;  // from the east: blows west
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  test::run(plant, test::command({}), 60.0);
  EXPECT_LT(plant.eta()(0), -1.0);
  EXPECT_LT(plant.wind_velocity().x(), -5.99);
}

TEST(Plant, HeadingStaysWrapped) {
  SimulatedPlant plant(test::preset("waverley-asv"), test::ideal_options());
  const agent::ActuatorCommand spin = test::command({0.8, 0.0, 0.0});  // bow thruster only
  double turned = 0.0, previous = plant.eta()(2);
  for (int k = 1; k <= 20 * 120; ++k) {
    plant.write(spin);
    plant.read(k * 0.05);
    ASSERT_LE(std::abs(plant.eta()(2)), std::numbers::pi);
    turned += energy::wrap_angle(plant.eta()(2) - previous);
    previous = plant.eta()(2);
  }
  EXPECT_GT(std::abs(turned), 2.0 * std::numbers::pi);  // more than one full turn
}

TEST(Plant, PowerSaveIsZeroThrustAndHotelLoadOnly) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  SimulatedPlant plant(vessel, test::ideal_options());
  test::run(plant, test::command({0.3, 0.6, 0.6}), 10.0);
  ASSERT_GT(plant.power_w(), vessel.hotel.mean_w + 20.0);
  agent::ActuatorCommand off;
  off.power_save = true;
  plant.write(off);
  plant.read(plant.time_s() + 0.05);
  EXPECT_TRUE(plant.power_save());
  // Later commands do not restart the motors.
  test::run(plant, test::command({0.3, 0.6, 0.6}), 5.0);
  EXPECT_TRUE(plant.thrusters().thrust_n().isZero());
  EXPECT_DOUBLE_EQ(plant.power_w(), vessel.hotel.mean_w);
  EXPECT_FALSE(plant.battery().depleted());
}

TEST(Plant, EnergyUsedIsTheIntegralOfTruePower) {
  PlantOptions o = test::ideal_options();
  o.draw_true_model = true;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  double integral = 0.0;
  for (int k = 1; k <= 120 * 30; ++k) {
    if (k % 6 == 1) plant.write(test::command({0.3 * std::sin(k * 1e-3), 0.5, 0.45}));
    plant.read(k / 120.0);
    integral += plant.power_w() / 120.0;
  }
  EXPECT_GT(integral, 30.0 * 50.0);
  EXPECT_NEAR(plant.battery().energy_used_j(), integral, 1e-9 * integral);
}

TEST(Plant, DepletedBatteryBrownsTheVesselOut) {
  PlantOptions o = test::ideal_options();
  o.battery.initial_state_of_charge = 0.02;  // 6,048 J: about 35 s at ~170 W
  o.battery.supply_floor_v = 0.0;            // no ESC current limit: run down at full thrust
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  const agent::SensorFrame all = test::run(plant, test::command({0.0, 0.35, 0.35}), 60.0);
  EXPECT_TRUE(plant.battery().depleted());
  EXPECT_FALSE(plant.power_save());
  EXPECT_EQ(plant.power_w(), 0.0);
  EXPECT_TRUE(plant.thrusters().thrust_n().isZero());
  // Run down by charge, not by a voltage collapse: all of it delivered.
  EXPECT_NEAR(plant.battery().energy_used_j(), 0.02 * 302400.0, 5.0);
  EXPECT_EQ(all.power.back().voltage_v, 0.0);
  EXPECT_EQ(all.power.back().current_a, 0.0);
  EXPECT_GT(all.power.front().voltage_v, 9.0);
}

TEST(Plant, SupplyFloorHoldsTheBusUnderAFullAuthorityTurn) {
  // Both aft thrusters at full duty in opposite directions: ~1.4 kW on the trial ASV's curves,
  // past the 7 Ah battery's maximum power (~820 W at R = 0.05 ohm).
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const agent::ActuatorCommand turn = test::command({1.0, -1.0, 1.0});
  SimulatedPlant limited(vessel, test::ideal_options());
  const agent::SensorFrame all = test::run(limited, turn, 20.0);
  EXPECT_FALSE(limited.battery().depleted());
  for (const agent::PowerSample& p : all.power) ASSERT_GE(p.voltage_v, 10.5 - 1e-9) << p.t_s;
  EXPECT_NEAR(all.power.back().voltage_v, 10.5, 1e-4);  // at the floor: thrust is limited
  EXPECT_LT(limited.thrusters().thrust_n()(2), limited.thrusters().commanded_n()(2));
  EXPECT_GT(limited.thrusters().thrust_n()(2), 20.0);
  EXPECT_GT(std::abs(limited.nu()(2)), 0.1);  // and it still turns
  // The delivered thrust is what the hull gets: body force = T f with the limited f.
  const energy::ThrusterSet set(vessel, AllocationMode::kAutopilot);
  EXPECT_TRUE(limited.thrusters().body_force().isApprox(
      set.configuration() * limited.thrusters().mean_thrust_n(), 1e-12));

  PlantOptions o = test::ideal_options();
  o.battery.supply_floor_v = 0.0;  // no ESC current limit
  SimulatedPlant unlimited(vessel, o);
  test::run(unlimited, turn, 2.0);
  EXPECT_TRUE(unlimited.battery().depleted());  // the voltage collapsed
  EXPECT_LT(unlimited.battery().energy_used_j(), 1000.0);
}

TEST(Plant, TrueModelIsOneDrawOfThePlannersUncertainty) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  PlantOptions o;
  o.seed = 7;
  SimulatedPlant a(vessel, o), b(vessel, o);
  o.seed = 8;
  SimulatedPlant c(vessel, o);
  EXPECT_EQ(a.true_hull().xu, b.true_hull().xu);
  EXPECT_EQ(a.true_power_scale(), b.true_power_scale());
  EXPECT_EQ(a.battery().capacity_j(), b.battery().capacity_j());
  EXPECT_NE(a.true_hull().xu, c.true_hull().xu);
  EXPECT_NE(a.true_hull().nrdot, c.true_hull().nrdot);
  EXPECT_NE(a.true_power_scale(), c.true_power_scale());
  EXPECT_NE(a.true_hotel_w(), c.true_hotel_w());
  EXPECT_NE(a.battery().capacity_j(), c.battery().capacity_j());
  // The same coefficients as the energy model's scenario draw on the plant's stream.
  const energy::SampleModel m =
      energy::make_sample_model(vessel, {}, energy::draw_scenario(7, kTrueModelStream));
  EXPECT_EQ(a.true_hull().xu, m.hull.xu);
  EXPECT_EQ(a.true_hotel_w(), m.hotel_w);
  // The capacity spread is the vessel's: within 6 sigma.
  EXPECT_NEAR(a.battery().capacity_j(), vessel.battery.capacity_j,
              6.0 * vessel.battery.capacity_std_j);

  PlantOptions nominal;
  nominal.draw_true_model = false;
  nominal.battery.draw_capacity = false;
  SimulatedPlant n(vessel, nominal);
  EXPECT_EQ(n.true_hull().xu, vessel.hull.x_u);
  EXPECT_EQ(n.true_power_scale(), 1.0);
  EXPECT_EQ(n.true_hotel_w(), vessel.hotel.mean_w);
  EXPECT_EQ(n.battery().capacity_j(), vessel.battery.capacity_j);
}

// The whole sample stream, compared field by field.
void expect_same(const agent::SensorFrame& x, const agent::SensorFrame& y) {
  ASSERT_EQ(x.gps.size(), y.gps.size());
  ASSERT_EQ(x.imu.size(), y.imu.size());
  ASSERT_EQ(x.power.size(), y.power.size());
  for (std::size_t i = 0; i < x.gps.size(); ++i) {
    EXPECT_EQ(x.gps[i].t_s, y.gps[i].t_s);
    EXPECT_EQ(x.gps[i].position_m, y.gps[i].position_m);
  }
  for (std::size_t i = 0; i < x.imu.size(); ++i) {
    EXPECT_EQ(x.imu[i].heading_rad, y.imu[i].heading_rad);
    EXPECT_EQ(x.imu[i].yaw_rate_rps, y.imu[i].yaw_rate_rps);
    EXPECT_EQ(x.imu[i].accel_mps2, y.imu[i].accel_mps2);
  }
  for (std::size_t i = 0; i < x.power.size(); ++i) {
    EXPECT_EQ(x.power[i].voltage_v, y.power[i].voltage_v);
    EXPECT_EQ(x.power[i].current_a, y.power[i].current_a);
  }
}

TEST(Plant, SameSeedSameSamplesDifferentSeedDifferentSamples) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  PlantOptions o;
  o.seed = 42;
  o.weather.wind_speed_mps = 4.0;
  o.weather.gust_std_mps = 1.0;
  o.weather.current_speed_mps = 0.1;
  const agent::ActuatorCommand cmd = test::command({0.2, 0.5, 0.55});
  SimulatedPlant a(vessel, o), b(vessel, o);
  const agent::SensorFrame fa = test::run(a, cmd, 30.0);
  const agent::SensorFrame fb = test::run(b, cmd, 30.0);
  expect_same(fa, fb);
  EXPECT_EQ(a.eta(), b.eta());
  o.seed = 43;
  SimulatedPlant c(vessel, o);
  const agent::SensorFrame fc = test::run(c, cmd, 30.0);
  EXPECT_NE(fa.gps.back().position_m, fc.gps.back().position_m);
  EXPECT_NE(a.eta(), c.eta());
}

TEST(Plant, WorksThroughTheVehicleIoInterface) {
  std::unique_ptr<agent::VehicleIo> io =
      std::make_unique<SimulatedPlant>(test::preset("otter"), test::ideal_options());
  io->write(test::command({0.5, 0.5}));
  const agent::SensorFrame f = io->read(1.0);
  EXPECT_EQ(f.imu.size(), 30u);
  EXPECT_GT(f.imu.back().accel_mps2.x(), 0.0);
}

TEST(PlantOptions, IsValidNamesTheBadField) {
  struct Case {
    const char* field;
    void (*spoil)(PlantOptions&);
  };
  const Case cases[] = {
      {"initial_x_m", [](PlantOptions& o) { o.initial_x_m = NAN; }},
      {"initial_psi_rad", [](PlantOptions& o) { o.initial_psi_rad = INFINITY; }},
      {"steps_per_second", [](PlantOptions& o) { o.steps_per_second = 0; }},
      {"steps_per_second", [](PlantOptions& o) { o.steps_per_second = 100; }},  // 30 Hz IMU
      {"weather.wind_speed_mps", [](PlantOptions& o) { o.weather.wind_speed_mps = -1.0; }},
      {"weather.gust_std_mps", [](PlantOptions& o) { o.weather.gust_std_mps = -0.1; }},
      {"weather.gust_time_constant_s",
       [](PlantOptions& o) { o.weather.gust_time_constant_s = 0.0; }},
      {"weather.current_speed_mps", [](PlantOptions& o) { o.weather.current_speed_mps = NAN; }},
      {"weather.wind_from_deg", [](PlantOptions& o) { o.weather.wind_from_deg = NAN; }},
      {"weather.current_to_deg", [](PlantOptions& o) { o.weather.current_to_deg = INFINITY; }},
      {"battery.initial_state_of_charge",
       [](PlantOptions& o) { o.battery.initial_state_of_charge = 0.0; }},
      {"battery.internal_resistance_ohm",
       [](PlantOptions& o) { o.battery.internal_resistance_ohm = -1.0; }},
      {"battery.supply_floor_v", [](PlantOptions& o) { o.battery.supply_floor_v = -1.0; }},
      {"sensors.imu_rate_hz", [](PlantOptions& o) { o.sensors.imu_rate_hz = -30; }},
      {"sensors.gps_std_m", [](PlantOptions& o) { o.sensors.gps_std_m = -1.5; }},
      {"sensors.current_std_a", [](PlantOptions& o) { o.sensors.current_std_a = NAN; }},
  };
  std::string why;
  EXPECT_TRUE(PlantOptions{}.IsValid(&why)) << why;
  EXPECT_TRUE(PlantOptions{}.IsValid(nullptr));
  for (const Case& c : cases) {
    PlantOptions o;
    c.spoil(o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << c.field;
    EXPECT_NE(why.find(c.field), std::string::npos) << c.field << ": " << why;
    EXPECT_FALSE(o.IsValid(nullptr));
    EXPECT_THROW(SimulatedPlant(test::preset("waverley-asv"), o), std::invalid_argument) << c.field;
  }
}

// Not a timing assertion: prints how long a 10-minute mission (12,000 ticks) takes, for the
// report; the check is only that it ran the whole mission.
TEST(Plant, TenMinuteMissionCost) {
  PlantOptions o;
  o.weather.wind_speed_mps = 4.0;
  o.weather.gust_std_mps = 1.0;
  o.weather.current_speed_mps = 0.1;
  SimulatedPlant plant(test::preset("waverley-asv"), o);
  const auto start = std::chrono::steady_clock::now();
  std::size_t samples = 0;
  for (int k = 1; k <= 12000; ++k) {
    plant.write(test::command({0.1 * std::sin(k * 0.01), 0.5, 0.5}));
    const agent::SensorFrame f = plant.read(k * 0.05);
    samples += f.gps.size() + f.imu.size() + f.power.size();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::cout << "[ cost     ] 12,000 ticks (600 s simulated) in " << wall * 1e3 << " ms\n";
  EXPECT_EQ(samples, 600u * (5 + 30 + 10));
  EXPECT_DOUBLE_EQ(plant.time_s(), 600.0);
}

}  // namespace
}  // namespace waverley::simulation
