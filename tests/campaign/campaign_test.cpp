// Outcome campaigns end to end on a real example mission: every policy flies the same truth per
// run (common random numbers), the records do not depend on the threads that flew them, the
// policies are built as documented, and the outputs parse.
#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/policy.hpp"
#include "waverley/campaign/records_json.hpp"
#include "waverley/campaign/report.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/plant.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace waverley::campaign {
namespace {

protocol::Mission close_mission() {
  return protocol::read_mission_file(std::string(WAVERLEY_SOURCE_DIR) +
                                     "/examples/missions/waverley-close.geojson");
}

CampaignOptions small_campaign(int threads) {
  CampaignOptions o;
  o.runs = 2;  // hindsight plans per run: the suite's cost, above all under the sanitizers
  o.seed = 42;
  o.threads = threads;
  return o;
}

class Campaign : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    missions_ = new std::vector<NamedMission>{{"close", close_mission()}};
    result_ = new std::vector<MissionCampaign>(run_campaign(*missions_, small_campaign(2)));
  }
  static void TearDownTestSuite() {
    delete result_;
    delete missions_;
  }
  static std::vector<NamedMission>* missions_;
  static std::vector<MissionCampaign>* result_;
};
std::vector<NamedMission>* Campaign::missions_ = nullptr;
std::vector<MissionCampaign>* Campaign::result_ = nullptr;

TEST_F(Campaign, EveryPolicyFliesTheSameTruthInARun) {
  const MissionCampaign& c = result_->front();
  const std::size_t policies = small_campaign(2).policies.size();
  ASSERT_EQ(c.runs.size(), 2 * policies);
  std::set<std::uint64_t> seeds;
  for (std::size_t run = 0; run < 2; ++run) {
    const RunRecord& first = c.runs[run * policies];
    seeds.insert(first.plant_seed);
    for (std::size_t p = 0; p < policies; ++p) {
      const RunRecord& r = c.runs[run * policies + p];
      EXPECT_EQ(r.run, static_cast<int>(run));
      EXPECT_EQ(r.policy, small_campaign(2).policies[p]);
      EXPECT_EQ(r.plant_seed, first.plant_seed);
      EXPECT_EQ(r.true_wind_mps, first.true_wind_mps);
      EXPECT_EQ(r.true_wind_from_deg, first.true_wind_from_deg);
      EXPECT_EQ(r.true_current_mps, first.true_current_mps);
    }
  }
  EXPECT_EQ(seeds.size(), 2u);  // and each run its own
  // The truth's weather is a draw about the forecast (3 m/s from 270 degrees).
  for (const RunRecord& r : c.runs) {
    EXPECT_GT(r.true_wind_mps, 1.0);
    EXPECT_LT(r.true_wind_mps, 9.0);
    EXPECT_NE(r.true_wind_mps, 3.0);
  }
}

std::string runs_csv_text(const std::vector<MissionCampaign>& missions) {
  std::ostringstream out;
  write_runs_csv(out, missions);
  return out.str();
}

// Shares flown by separate processes (here one thread each, against the fixture's two threads
// over all runs), merged, give the same outputs byte for byte: how an MPI campaign gathers.
TEST_F(Campaign, SharesOnOtherThreadsMergeIntoTheSameOutputs) {
  CampaignOptions first = small_campaign(1), rest = small_campaign(1);
  first.run_count = 1;
  rest.first_run = 1;
  const std::vector<MissionCampaign> a = run_campaign(*missions_, first);
  const std::vector<MissionCampaign> b = run_campaign(*missions_, rest);
  ASSERT_EQ(a.front().runs.size(), small_campaign(1).policies.size());
  EXPECT_EQ(a.front().runs.front().run, 0);
  EXPECT_EQ(b.front().runs.front().run, 1);
  // Through JSON, as the ranks send them.
  const std::vector<MissionCampaign> merged =
      merge_shares({records_from_json(records_to_json(a)), records_from_json(records_to_json(b))});
  EXPECT_EQ(runs_csv_text(merged), runs_csv_text(*result_));
  EXPECT_EQ(summary_json(merged, small_campaign(1)).dump(),
            summary_json(*result_, small_campaign(2)).dump());
  EXPECT_GT(runs_csv_text(merged).size(), 1000u);
}

TEST_F(Campaign, FlightsAreRealAndRecordsConsistent) {
  for (const RunRecord& r : result_->front().runs) {
    SCOPED_TRACE(std::string(to_string(r.policy)) + " run " + std::to_string(r.run));
    EXPECT_EQ(r.vehicles, 1);
    EXPECT_GT(r.energy_used_j, 1000.0);  // a flight, not a stub: the hotel load alone is 24 W
    EXPECT_GT(r.duration_s, 10.0);
    EXPECT_LT(r.min_state_of_charge, 1.0);
    EXPECT_EQ(r.stranded, !r.returned_home);
    EXPECT_LE(r.reward, r.reward_planned + 49.0);  // replans may add tasks; never past the total
  }
}

TEST(CampaignPolicies, FixedMarginPlansByDistanceInCalmWaterWithinSeventyPercent) {
  const protocol::Mission m = close_mission();
  const protocol::Mission fm = policy_mission(Policy::kFixedMargin, m, nullptr);
  EXPECT_EQ(fm.planner.mode, protocol::TrajectoryMode::kPaper);
  EXPECT_EQ(fm.environment.wind_speed_mps, 0.0);
  EXPECT_EQ(fm.environment.gust_mps, 0.0);
  EXPECT_EQ(fm.vehicles[0].vessel.uncertainty.damping_sigma, 0.0);
  // The close mission's budget is far below 70 % of its battery: the budget binds.
  EXPECT_DOUBLE_EQ(fm.vehicles[0].budget_j, m.vehicles[0].budget_j);
  protocol::Mission full = m;
  full.vehicles[0].budget_j = full.vehicles[0].launch_energy_j();
  EXPECT_DOUBLE_EQ(policy_mission(Policy::kFixedMargin, full, nullptr).vehicles[0].budget_j,
                   0.7 * m.vehicles[0].launch_energy_j());
  const agent::AgentOptions onboard = policy_agent(Policy::kFixedMargin, fm.vehicles[0]);
  EXPECT_EQ(*onboard.delta_b, -1.0);
  EXPECT_EQ(*onboard.delta_p, -1.0);
  EXPECT_EQ(*onboard.low_voltage_v, m.vehicles[0].vessel.battery.warn_voltage_v);
  EXPECT_EQ(*onboard.low_voltage_timer_s, 10.0);
  const PreparedPolicy planned = prepare_policy(Policy::kFixedMargin, m, nullptr, 1);
  EXPECT_LE(planned.planned.plan.vehicles[0].energy_mean_j, fm.vehicles[0].budget_j);
  EXPECT_EQ(planned.mission->planner.threads, 1);
}

TEST(CampaignPolicies, PaperUsesGaussianSurvivalAndTheTrialThresholds) {
  const protocol::Mission m = close_mission();
  const protocol::Mission paper = policy_mission(Policy::kPaper, m, nullptr);
  EXPECT_EQ(paper.planner.mode, protocol::TrajectoryMode::kPaper);
  const agent::AgentOptions onboard = policy_agent(Policy::kPaper, paper.vehicles[0]);
  EXPECT_EQ(*onboard.use_scenarios, false);
  EXPECT_EQ(*onboard.delta_b, 0.5);
  EXPECT_EQ(*onboard.delta_p, 0.85);
  EXPECT_LT(*onboard.delta_t, 0.0);
  EXPECT_FALSE(policy_agent(Policy::kWaverley, m.vehicles[0]).use_scenarios.has_value());
}

TEST(CampaignPolicies, HindsightPlansWithThePlantsOwnTruth) {
  const protocol::Mission m = close_mission();
  CampaignOptions o;
  const RunTruth truth = draw_truth(m, o.weather, 5, 2);
  const protocol::Mission h = policy_mission(Policy::kHindsight, m, &truth);
  simulation::PlantOptions plant;
  plant.seed = truth.plant_seed;
  const energy::SampleModel real = simulation::true_model(m.vehicles[0].vessel, plant);
  EXPECT_DOUBLE_EQ(h.vehicles[0].vessel.hull.x_u, real.hull.xu);
  EXPECT_DOUBLE_EQ(h.vehicles[0].vessel.hull.n_rdot, real.hull.nrdot);
  EXPECT_DOUBLE_EQ(h.vehicles[0].vessel.hotel.mean_w, real.hotel_w);
  EXPECT_DOUBLE_EQ(h.vehicles[0].vessel.battery.capacity_j,
                   simulation::true_capacity_j(m.vehicles[0].vessel, plant));
  EXPECT_EQ(h.environment.wind_speed_mps, truth.weather.wind_speed_mps);
  EXPECT_EQ(h.environment.wind_speed_sigma, 0.0);
  EXPECT_THROW(policy_mission(Policy::kHindsight, m, nullptr), Error);
}

// Hindsight plans each run from waverley's plan of the mission: its calibration per vehicle and
// its routes, with a shorter solver stop.
TEST(CampaignPolicies, HindsightStartsFromWaverleysPlan) {
  protocol::Mission m = close_mission();
  m.planner.samples = m.planner.scenarios = 200;
  m.planner.route_scenarios = 4;
  const PreparedPolicy waverley = prepare_policy(Policy::kWaverley, m, nullptr, 2);
  const planner::PlanBasis basis = hindsight_basis(waverley);
  ASSERT_EQ(basis.calibrations.size(), 1u);
  EXPECT_EQ(basis.calibrations[0], planner::flight_calibration(*waverley.planned.state, 0));
  ASSERT_NE(basis.calibrations[0], nullptr);
  ASSERT_EQ(basis.initial_routes.size(), 1u);
  EXPECT_EQ(basis.initial_routes[0], waverley.planned.plan.vehicles[0].tasks);
  EXPECT_GT(basis.stagnation_iterations, 0);
}

TEST(CampaignPolicies, BatteryMarginSetsTheLaunchCharge) {
  const protocol::Mission m = close_mission();
  const double budget = m.vehicles[0].budget_j;
  CampaignOptions o;
  EXPECT_EQ(launched_mission(m, o).vehicles[0].state_of_charge, m.vehicles[0].state_of_charge);
  o.battery_margin = 0.1;
  EXPECT_NEAR(launched_mission(m, o).vehicles[0].launch_energy_j(), 1.1 * budget, 1e-6 * budget);
  o.battery_margin = m.vehicles[0].vessel.battery.capacity_j / budget;  // past a full battery
  try {
    launched_mission(m, o);
    FAIL() << "a charge above a full battery was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/battery_margin");
    EXPECT_NE(std::string(e.what()).find("asv-1"), std::string::npos) << e.what();
  }
}

TEST(CampaignPolicies, DriftIsOutsideTheForecast) {
  const protocol::Mission m = close_mission();
  WeatherCase drift;
  drift.kind = WeatherKind::kDrift;
  double forecast_sum = 0.0, drift_sum = 0.0;
  for (std::uint64_t run = 0; run < 50; ++run) {
    forecast_sum += draw_truth(m, WeatherCase{}, 1, run).weather.wind_speed_mps;
    drift_sum += draw_truth(m, drift, 1, run).weather.wind_speed_mps;
  }
  EXPECT_NEAR(forecast_sum / 50, 3.0, 0.4);
  EXPECT_NEAR(drift_sum / 50, 5.0, 0.6);
}

TEST(CampaignPolicies, BadOptionsAreNamed) {
  try {
    parse_policies("waverley,fixed-margins", "--policies");
    FAIL() << "an unknown policy was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "--policies");
    EXPECT_NE(std::string(e.what()).find("fixed-margins"), std::string::npos);
  }
  std::string why;
  CampaignOptions no_runs;
  no_runs.runs = 0;
  EXPECT_FALSE(no_runs.IsValid(&why));
  EXPECT_NE(why.find("runs"), std::string::npos);
  CampaignOptions twice;
  twice.policies = {Policy::kPaper, Policy::kPaper};
  EXPECT_FALSE(twice.IsValid(&why));
  EXPECT_NE(why.find("twice"), std::string::npos);
  CampaignOptions past_the_end;
  past_the_end.runs = 3;
  past_the_end.first_run = 2;
  past_the_end.run_count = 2;
  EXPECT_FALSE(past_the_end.IsValid(&why));
  EXPECT_NE(why.find("run_count"), std::string::npos);
}

TEST_F(Campaign, OutputsParse) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("waverley-campaign-" + std::to_string(::getpid()));
  write_campaign_outputs(dir, *result_, small_campaign(2));
  std::ifstream summary_file(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(summary_file);
  ASSERT_EQ(summary["missions"].size(), 1u);
  const nlohmann::json& policies = summary["missions"][0]["policies"];
  ASSERT_EQ(policies.size(), 4u);
  for (const nlohmann::json& p : policies) {
    SCOPED_TRACE(p["policy"].get<std::string>());
    EXPECT_EQ(p["runs"], 2);
    const double mean = p["reward"]["mean"];
    EXPECT_LE(p["reward"]["ci95"][0].get<double>(), mean);
    EXPECT_GE(p["reward"]["ci95"][1].get<double>(), mean);
    EXPECT_LE(p["stranded_wilson95"][0].get<double>(), p["stranded_rate"].get<double>());
    EXPECT_GE(p["stranded_wilson95"][1].get<double>(), p["stranded_rate"].get<double>());
    EXPECT_TRUE(p["reward_fraction_of_hindsight"].is_number() ||
                p["reward_fraction_of_hindsight"].is_null());
  }
  EXPECT_TRUE(policies[0]["reward_minus_fixed_margin"].is_null());  // fixed-margin itself
  EXPECT_TRUE(policies[2]["reward_minus_fixed_margin"]["mean"].is_number());

  std::ifstream csv(dir / "runs.csv");
  std::string header, line;
  std::getline(csv, header);
  const auto columns = std::count(header.begin(), header.end(), ',');
  int rows = 0;
  while (std::getline(csv, line)) {
    ++rows;
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    EXPECT_EQ(line.rfind("close,", 0), 0u) << line;
  }
  EXPECT_EQ(rows, 8);
  for (const char* name : {"close-reward.svg", "close-stranded.svg"}) {
    std::ifstream svg(dir / name);
    std::stringstream text;
    text << svg.rdbuf();
    EXPECT_EQ(text.str().rfind("<svg", 0), 0u) << name;
    EXPECT_NE(text.str().find("</svg>"), std::string::npos) << name;
    EXPECT_NE(text.str().find("hindsight"), std::string::npos) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace waverley::campaign
