// Identification fits the battery: the capacity and internal resistance shared by the logs and
// each log's starting charge, from the logged voltage and current. The flights are the agent's
// against a plant whose battery has 10 % less capacity than the prior vessel says and an internal
// resistance of 0.08 ohm instead of 0.05 (the plan and the agent know only the prior); the
// capacity shows only in logs that span enough charge to move the open-circuit voltage, which on
// a lead-acid battery means low on charge, where its curve is steep. Synthetic logs (the battery
// model sampled at rest with the power sensor's noise) check what cannot be identified, and the
// battery columns that are refused.
#include "identification_support.hpp"
#include "waverley/agent/agent_log.hpp"
#include "waverley/energy_model/battery_model.hpp"
#include "waverley/energy_model/random.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

namespace waverley::identification_test {
namespace {

using energy::BatteryIdentification;

constexpr double kTrueResistanceOhm = 0.08;
constexpr double kTrueCapacityFraction = 0.9;
// Recovery tolerances, well inside the gaps between the prior and the truth (10 % of the
// capacity; 0.03 ohm, 37.5 % of the true resistance): an estimate that stayed near the prior
// fails.
constexpr double kCapacityTolerance = 0.015;
constexpr double kResistanceTolerance = 0.03;

protocol::Battery prior_battery() { return preset("waverley-asv").battery; }
double true_capacity_j() { return kTrueCapacityFraction * prior_battery().capacity_j; }

// A survey line flown without recourse (as fly() does) from `initial_soc` on a plant whose
// battery is the truth above, exactly (no capacity draw); logs in `log_dir`.
mission_sim::MissionSimResult fly_on_true_battery(int tasks, double spacing_m, double initial_soc,
                                                  std::uint64_t seed, const std::string& log_dir) {
  protocol::Mission mission = survey_line(preset("waverley-asv"), tasks, spacing_m, 30.0);
  mission.planner.samples = 100;  // the plan only has to exist: every task is flown
  mission.planner.scenarios = 50;
  mission_sim::MissionSimOptions o;
  o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
  o.agent.shore_range_m = 0.0;
  o.plant.seed = seed;
  o.plant.draw_true_model = false;
  o.plant.battery.initial_state_of_charge = initial_soc;
  o.plant.battery.internal_resistance_ohm = kTrueResistanceOhm;
  o.plant.battery.draw_capacity = false;
  o.plant_battery_capacity_j = true_capacity_j();
  o.log_dir = log_dir;
  const mission_sim::MissionSimResult r = mission_sim::simulate_mission(mission, o);
  EXPECT_EQ(r.summary.tasks_completed.size(), static_cast<std::size_t>(tasks));
  EXPECT_DOUBLE_EQ(r.battery_capacity_j, true_capacity_j());
  EXPECT_GT(r.final_state_of_charge, 0.05) << "the flight must not run the battery flat";
  return r;
}

// The report's battery part in the test's output, for docs/identification.md.
void record(const BatteryIdentification& b) {
  ::testing::Test::RecordProperty(
      "capacity_j", std::to_string(b.capacity.fitted) + " sigma " +
                        std::to_string(b.capacity.sigma) +
                        (b.capacity.identified ? "" : " not identified: " + b.capacity.reason));
  ::testing::Test::RecordProperty(
      "internal_resistance_ohm",
      std::to_string(b.resistance.fitted) + " sigma " + std::to_string(b.resistance.sigma) +
          (b.resistance.identified ? "" : " not identified: " + b.resistance.reason));
  std::string starts;
  for (std::size_t i = 0; i < b.initial_soc.size(); ++i) {
    starts += (i > 0 ? ", " : "") + std::to_string(b.initial_soc[i]) + " sigma " +
              std::to_string(b.initial_soc_sigma[i]);
  }
  ::testing::Test::RecordProperty("initial_state_of_charge", starts);
}

double relative_error(double estimate, double truth) { return estimate / truth - 1.0; }

// Both identified, each within its tolerance of the plant's.
void expect_the_true_battery(const BatteryIdentification& b) {
  record(b);
  ASSERT_TRUE(b.capacity.identified) << b.capacity.reason;
  ASSERT_TRUE(b.resistance.identified) << b.resistance.reason;
  EXPECT_NEAR(relative_error(b.capacity.estimate, true_capacity_j()), 0.0, kCapacityTolerance);
  EXPECT_NEAR(relative_error(b.resistance.estimate, kTrueResistanceOhm), 0.0, kResistanceTolerance);
}

TEST(BatteryIdentification, RecoversCapacityAndResistanceFromAFlightLowOnCharge) {
  // From 30 % charge two 80 m survey legs and home spend about 60 kJ, 22 % of the charge, and
  // take the battery into the curve's knee below 10 %: the open-circuit voltage falls by 0.38 V.
  testing::TempDir dir;
  const auto flight = fly_on_true_battery(2, 80.0, 0.3, 3, dir.string());
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::IdentificationResult r =
      energy::identify_vessel({energy::read_vehicle_log(dir.string(), 3)}, prior);
  const BatteryIdentification& b = r.battery;
  expect_the_true_battery(b);
  // The start: the plant's charge when the agent's first voltage sample came in.
  ASSERT_EQ(b.initial_soc.size(), 1u);
  EXPECT_NEAR(b.initial_soc[0], 0.3, 0.01);
  EXPECT_GT(b.initial_soc_sigma[0], 0.0);
  // The data's sigmas are the ones the screen passed, and the model explains the voltage better.
  EXPECT_GT(b.capacity.sigma, 0.0);
  EXPECT_LE(b.capacity.sigma, 0.03 * b.capacity.estimate);
  EXPECT_GT(b.resistance.sigma, 0.0);
  EXPECT_LE(b.resistance.sigma, 0.1 * b.resistance.estimate);
  EXPECT_LT(b.identified_rms_v, b.prior_rms_v);
  EXPECT_GE(b.ocv_span_v, 0.1);
  EXPECT_TRUE(b.converged);
  EXPECT_LT(flight.final_state_of_charge, 0.1);

  // Written into the vessel: the estimates, and the capacity's spread with the estimate's sigma.
  const protocol::Battery& written = r.vessel.battery;
  EXPECT_EQ(written.capacity_j, b.capacity.estimate);
  EXPECT_EQ(written.internal_resistance_ohm, b.resistance.estimate);
  EXPECT_DOUBLE_EQ(written.capacity_std_j,
                   std::hypot(prior.battery.capacity_std_j, b.capacity.sigma));
  EXPECT_EQ(written.nominal_voltage_v, prior.battery.nominal_voltage_v);
  EXPECT_EQ(written.limit_voltage_v, prior.battery.limit_voltage_v);
  const nlohmann::json report = energy::to_json(r)["battery"];
  EXPECT_TRUE(report["not_identified"].empty()) << report.dump(1);
  EXPECT_EQ(report["capacity_j"]["estimate"], b.capacity.estimate);
  EXPECT_EQ(r.vessel.provenance["identification"]["battery"]["identified"],
            (nlohmann::json{"capacity_j", "internal_resistance_ohm"}));
}

TEST(BatteryIdentification, AShortFlightOnTheFlatOfTheCurveKeepsThePriorCapacity) {
  // From 70 % charge one 30 m leg and home spend about 18 kJ, 6.5 % of the charge: the
  // open-circuit voltage moves by 65 mV, too little to tell the capacity from the curve's own
  // error. The current still varies (the cruise, the turns, the hold), so the resistance is
  // identified.
  testing::TempDir dir;
  fly_on_true_battery(1, 30.0, 0.7, 4, dir.string());
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::IdentificationResult r =
      energy::identify_vessel({energy::read_vehicle_log(dir.string(), 3)}, prior);
  const BatteryIdentification& b = r.battery;
  record(b);
  EXPECT_FALSE(b.capacity.identified);
  EXPECT_NE(b.capacity.reason.find("too little charge"), std::string::npos) << b.capacity.reason;
  EXPECT_LT(b.ocv_span_v, 0.1);
  EXPECT_EQ(b.capacity.estimate, prior.battery.capacity_j);
  EXPECT_EQ(r.vessel.battery.capacity_j, prior.battery.capacity_j);
  EXPECT_EQ(r.vessel.battery.capacity_std_j, prior.battery.capacity_std_j);
  ASSERT_TRUE(b.resistance.identified) << b.resistance.reason;
  EXPECT_NEAR(relative_error(b.resistance.estimate, kTrueResistanceOhm), 0.0, kResistanceTolerance);
  EXPECT_NEAR(b.initial_soc[0], 0.7, 0.01);
  // The report says so.
  const nlohmann::json report = energy::to_json(r)["battery"];
  ASSERT_EQ(report["not_identified"].size(), 1u) << report.dump(1);
  EXPECT_EQ(report["not_identified"][0]["name"], "capacity_j");
  EXPECT_EQ(r.vessel.provenance["identification"]["battery"]["not_identified"]["capacity_j"],
            b.capacity.reason);
}

TEST(BatteryIdentification, LogsFromDifferentChargesShareOneCapacity) {
  // The two flights above together: each keeps its own starting charge, and the low one carries
  // the capacity for both.
  testing::TempDir dir;
  const std::string low = dir.string() + "/low", flat = dir.string() + "/flat";
  fly_on_true_battery(2, 80.0, 0.3, 3, low);
  fly_on_true_battery(1, 30.0, 0.7, 4, flat);
  const energy::IdentificationResult r =
      energy::identify_vessel({energy::read_vehicle_log(flat, 3), energy::read_vehicle_log(low, 3)},
                              preset("waverley-asv"));
  const BatteryIdentification& b = r.battery;
  expect_the_true_battery(b);
  ASSERT_EQ(b.initial_soc.size(), 2u);
  EXPECT_NEAR(b.initial_soc[0], 0.7, 0.01);
  EXPECT_NEAR(b.initial_soc[1], 0.3, 0.01);
}

// A log at rest (no thrust: the hull has nothing to fit) of the battery model `truth` sampled at
// 10 Hz with the trial power sensor's noise, from `soc0` at the current `current_a(t)`.
energy::VehicleLog battery_log(const energy::BatteryModel& truth, double soc0, double seconds,
                               const std::function<double(double)>& current_a,
                               std::uint64_t seed = 7) {
  energy::Rng noise(seed, 0);
  energy::VehicleLog log;
  log.path = "synthetic/timeseries.csv";
  double soc = soc0, energy_j = 0.0, previous_p = 0.0;
  const double dt = 0.1;
  for (int k = 0; k * dt <= seconds; ++k) {
    const double i = current_a(k * dt);
    const double v = truth.open_circuit_voltage_v(soc) - i * truth.internal_resistance_ohm;
    const double v_m = v + 0.01 * noise.normal(), i_m = i + 0.008 * noise.normal();
    if (k > 0) energy_j += 0.5 * (previous_p + v_m * i_m) * dt;
    previous_p = v_m * i_m;
    log.t_s.push_back(k * dt);
    log.u.push_back(0.0);
    log.v.push_back(0.0);
    log.r.push_back(0.0);
    log.duty.push_back({0.0, 0.0, 0.0});
    log.voltage_v.push_back(v_m);
    log.current_a.push_back(i_m);
    log.power_w.push_back(v_m * i_m);
    log.energy_j.push_back(energy_j);
    log.mode.push_back(energy::AllocationMode::kAutopilot);
    soc -= v * i * dt / truth.capacity_j;
  }
  return log;
}

energy::BatteryModel true_battery() {
  energy::BatteryModel m = energy::battery_model(prior_battery());
  m.capacity_j = true_capacity_j();
  m.internal_resistance_ohm = kTrueResistanceOhm;
  return m;
}

// A load stepping between the hotel load and a cruise every 20 s.
double stepping_load_a(double t) { return std::fmod(t, 40.0) < 20.0 ? 2.0 : 9.0; }

TEST(BatteryIdentification, ACurrentThatNeverChangesKeepsThePriorBattery) {
  // Ten minutes of the hotel load alone at 60 % charge: 2 A +- the sensor's noise, 5 % of the
  // charge. Neither parameter moves the voltage enough to be told apart from the start's charge.
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::IdentificationResult r = energy::identify_vessel(
      {battery_log(true_battery(), 0.6, 600.0, [](double) { return 2.0; })}, prior);
  const BatteryIdentification& b = r.battery;
  EXPECT_FALSE(b.resistance.identified);
  EXPECT_NE(b.resistance.reason.find("current varies"), std::string::npos) << b.resistance.reason;
  EXPECT_FALSE(b.capacity.identified);
  EXPECT_NE(b.capacity.reason.find("too little charge"), std::string::npos) << b.capacity.reason;
  // Nothing of the prior's battery block changes.
  EXPECT_EQ(protocol::to_json(r.vessel)["battery"], protocol::to_json(prior)["battery"]);
  // soc_0 takes up the prior's resistance error instead: 0.03 ohm at 2 A is 60 mV, 6 % of the
  // charge on the flat of the curve (1 V per unit of charge between 0.2 and 0.7).
  EXPECT_NEAR(b.initial_soc[0], 0.6 - 0.06, 0.01);
  EXPECT_EQ(energy::to_json(r)["battery"]["not_identified"].size(), 2u);
}

TEST(BatteryIdentification, ALogWithoutCurrentAndEnergyColumnsUsesPowerOverVoltage) {
  // Another vehicle's log with P and V only: I = P / V, and E is V I integrated.
  energy::VehicleLog log = battery_log(true_battery(), 0.3, 900.0, stepping_load_a);
  log.current_a.clear();
  log.energy_j.clear();
  const energy::IdentificationResult r = energy::identify_vessel({log}, preset("waverley-asv"));
  const BatteryIdentification& b = r.battery;
  ASSERT_TRUE(b.capacity.identified) << b.capacity.reason;
  ASSERT_TRUE(b.resistance.identified) << b.resistance.reason;
  EXPECT_NEAR(relative_error(b.capacity.estimate, true_capacity_j()), 0.0, kCapacityTolerance);
  EXPECT_NEAR(relative_error(b.resistance.estimate, kTrueResistanceOhm), 0.0, kResistanceTolerance);
  EXPECT_NEAR(b.initial_soc[0], 0.3, 0.01);
}

TEST(BatteryIdentification, ALogOfAnotherBatteryIsImplausibleAndKeepsThePrior) {
  // A 24 V battery's log against the 12 V trial ASV: no charge on its curve explains it.
  energy::BatteryModel other = true_battery();
  other.nominal_voltage_v = 24.0;
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::IdentificationResult r =
      energy::identify_vessel({battery_log(other, 0.3, 600.0, stepping_load_a)}, prior);
  for (const energy::BatteryParameterEstimate* p : {&r.battery.capacity, &r.battery.resistance}) {
    EXPECT_FALSE(p->identified) << p->name;
    EXPECT_NE(p->reason.find("implausible"), std::string::npos) << p->name << ": " << p->reason;
    EXPECT_EQ(p->estimate, p->prior) << p->name;
  }
  EXPECT_EQ(protocol::to_json(r.vessel)["battery"], protocol::to_json(prior)["battery"]);
}

// Passes when `f` throws a waverley::Error with this code and field whose message contains each
// of `texts`.
template <typename F>
::testing::AssertionResult fails_with(F&& f, ErrorCode code, const std::string& field,
                                      const std::vector<std::string>& texts) {
  try {
    f();
  } catch (const Error& e) {
    bool all = e.code() == code && e.field() == field;
    for (const std::string& t : texts) all = all && e.message().find(t) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure()
           << "got " << error_code_name(e.code()) << " at " << e.field() << ": " << e.what();
  }
  return ::testing::AssertionFailure() << "no error";
}

TEST(BatteryIdentification, BatteryColumnsThatCannotBeTheBatterysAreRefusedNamingTheFile) {
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::VehicleLog good = battery_log(true_battery(), 0.5, 60.0, stepping_load_a);
  // The energy count restarts halfway (two logs pasted together).
  energy::VehicleLog restarted = good;
  for (std::size_t k = restarted.rows() / 2; k < restarted.rows(); ++k) {
    restarted.energy_j[k] -= 5000.0;
  }
  EXPECT_TRUE(fails_with(
      [&] {
        energy::identify_vessel({good, restarted}, prior);
      },
      ErrorCode::kInvalidField, "/logs/1",
      {"synthetic/timeseries.csv", "column E falls", "t = 30"}));
  // A current sensor that reads discharge as negative.
  energy::VehicleLog reversed = good;
  for (double& i : reversed.current_a) i = -i;
  EXPECT_TRUE(fails_with([&] { energy::identify_vessel({reversed}, prior); },
                         ErrorCode::kInvalidField, "/logs/0",
                         {"synthetic/timeseries.csv", "column I", "negative"}));
  // A battery column of another length than the log's.
  energy::VehicleLog short_current = good;
  short_current.current_a.pop_back();
  EXPECT_TRUE(fails_with([&] { energy::identify_vessel({short_current}, prior); },
                         ErrorCode::kInvalidField, "/logs/0", {"different lengths"}));
  // Thresholds that cannot be.
  energy::IdentificationOptions options;
  options.max_capacity_sigma = 0.0;
  EXPECT_TRUE(fails_with([&] { energy::identify_vessel({good}, prior, options); },
                         ErrorCode::kInvalidField, "/options/max_capacity_sigma", {"positive"}));
  options = {};
  options.min_sag_span_v = -0.1;
  EXPECT_TRUE(fails_with([&] { energy::identify_vessel({good}, prior, options); },
                         ErrorCode::kInvalidField, "/options/min_sag_span_v", {">= 0"}));
}

TEST(BatteryIdentification, ReadsTheCurrentAndEnergyTheAgentLogs) {
  testing::TempDir dir;
  {
    agent::AgentLog log(dir.string(), 3);
    agent::LogRow row;
    row.t_s = 0.05;
    row.duty = {0.0, 0.0, 0.0};
    row.voltage_v = 12.4;
    row.current_a = 2.5;
    row.power_w = 31.0;
    row.energy_j = 120.5;
    row.mode = "transit";
    log.row(row);
  }
  const energy::VehicleLog log = energy::read_vehicle_log(dir.string(), 3);
  ASSERT_EQ(log.current_a.size(), 1u);
  EXPECT_EQ(log.current_a[0], 2.5);
  ASSERT_EQ(log.energy_j.size(), 1u);
  EXPECT_EQ(log.energy_j[0], 120.5);
  // A log without the two columns reads with them empty.
  std::filesystem::create_directories(dir.path() / "older");
  std::ofstream(dir.path() / "older" / "timeseries.csv")
      << "t,u,v,r,duty_0,duty_1,duty_2,V,P,mode\n0,0,0,0,0,0,0,12.5,30,transit\n";
  const energy::VehicleLog older = energy::read_vehicle_log((dir.path() / "older").string(), 3);
  EXPECT_EQ(older.rows(), 1u);
  EXPECT_TRUE(older.current_a.empty());
  EXPECT_TRUE(older.energy_j.empty());
}

}  // namespace
}  // namespace waverley::identification_test
