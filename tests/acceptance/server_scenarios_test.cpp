// Acceptance scenarios (b), (d), (g) of issue 5 through the real server: a waverley server on
// loopback, the agent's HTTP link (behind the Wi-Fi range model), the onboard agent and the
// simulated plant, paced at 100x real time so that the link's wall-clock periods and the agent's
// clock keep their proportions.
#include "../server/test_server.hpp"
#include "acceptance_support.hpp"
#include "waverley/agent/agent.hpp"
#include "waverley/agent/agent_runner.hpp"
#include "waverley/agent/http_link.hpp"
#include "waverley/agent/physics_forecaster.hpp"
#include "waverley/agent/range_limited_link.hpp"
#include "waverley/simulation/plant.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <thread>

namespace waverley::acceptance {
namespace {

using server::testing::body_json;
using server::testing::kVehicleToken;
using server::testing::TempDb;
using server::testing::TestServer;

constexpr double kSpeedup = 100.0;

class ServerScenario : public ::testing::Test {
 protected:
  void start_server(int port = 0) {
    server_ = std::make_unique<TestServer>(db_.path(), true, 64,
                                           server::ServerConfig{}.http.max_body_bytes, port);
    port_ = server_->port();
  }

  // Creates the mission and waits for its plan.
  void submit(nlohmann::json mission) {
    mission["planner"].update(
        {{"samples", 1000}, {"scenarios", 500}, {"route_scenarios", 48}, {"time_limit_s", 0.5}});
    auto op = server_->client();
    auto created = op.Post("/v1/missions", mission.dump(), "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201) << created->body;
    mission_ = body_json(created)["id"];
    op.set_read_timeout(90, 0);  // longer than the wait: planning under the sanitizers is slow
    auto ready = op.Get("/v1/missions/" + mission_ + "?wait=60");
    ASSERT_TRUE(ready);
    ASSERT_EQ(body_json(ready)["status"], "ready") << ready->body;
  }

  agent::HttpLinkOptions link_options() const {
    agent::HttpLinkOptions o;
    o.server_url = "http://127.0.0.1:" + std::to_string(port_);
    o.token = kVehicleToken;
    o.mission = mission_;
    o.vehicle = "asv-1";
    o.request_timeout_s = 1.0;
    o.telemetry_period_s = 1.0 / kSpeedup;
    o.command_poll_period_s = 0.05;
    o.log = [](const std::string&) {};
    return o;
  }

  nlohmann::json vehicle_plan() const {
    auto r =
        server_->client(kVehicleToken).Get("/v1/missions/" + mission_ + "/vehicles/asv-1/plan");
    EXPECT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    return body_json(r);
  }

  nlohmann::json stored_samples() const {
    auto r = server_->client().Get("/v1/missions/" + mission_ +
                                   "/vehicles/asv-1/telemetry?limit=100000");
    EXPECT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    return body_json(r)["samples"];
  }

  // Flies the vehicle's current plan to the end. `during` runs on this thread while the agent
  // flies on another (e.g. to stop and restart the server).
  agent::AgentSummary fly(agent::AgentOptions options, simulation::PlantOptions plant_options,
                          const std::function<void(const agent::Agent&)>& during = {},
                          agent::EnergyForecaster* forecaster = nullptr) {
    const protocol::Vessel vessel =
        protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
    agent::HttpShoreLink http(link_options());
    agent::RangeLimitedLink link(http, Eigen::Vector2d::Zero(), options.shore_range_m);
    const nlohmann::json document = vehicle_plan();
    const agent::OnboardPlan plan = agent::parse_onboard_plan(document);
    const Eigen::Vector3d pose = agent::launch_pose(plan);
    plant_options.initial_x_m = pose.x();
    plant_options.initial_y_m = pose.y();
    plant_options.initial_psi_rad = pose.z();
    simulation::SimulatedPlant plant(vessel, plant_options);
    agent::Agent onboard(vessel, document, plant, link, options);
    onboard.set_event_sink([this](const nlohmann::json& e) { events_(e); });
    if (forecaster != nullptr) onboard.set_forecaster(forecaster);
    agent::RunOptions run;
    run.speedup = kSpeedup;
    run.max_duration_s = 3600;
    std::thread flying([&] { agent::run_agent(onboard, run); });
    if (during) during(onboard);
    flying.join();
    EXPECT_TRUE(link.flush(20.0)) << link.telemetry_backlog() << " samples not delivered";
    samples_sent_ = onboard.summary().telemetry_samples;
    return onboard.summary();
  }

  static simulation::PlantOptions gusty(double speed, double gust) {
    simulation::PlantOptions o;
    o.seed = 5;
    o.weather.wind_speed_mps = speed;
    o.weather.wind_from_deg = 250.0;
    o.weather.gust_std_mps = gust;
    return o;
  }

  TempDb db_;
  std::unique_ptr<TestServer> server_;
  int port_ = 0;
  std::string mission_;
  Events events_;
  std::size_t samples_sent_ = 0;
};

TEST_F(ServerScenario, B_LikeRun7ReplansWhenPlanSurvivalFallsHoldsAndReturnsHome) {
  start_server();
  ASSERT_NO_FATAL_FAILURE(submit(paper_planned(example_mission("waverley-medium"))));
  agent::AgentOptions o;
  o.checks = protocol::SupervisorChecks::kPaper;  // the trials' plan survival S_p
  o.delta_p = 0.85;
  o.delta_t = -1.0;
  // 6 s of wall time at 100x: a sanitizer build's slower replan must not count as no answer.
  o.replan_timeout_s = 600.0;
  const agent::AgentSummary s = fly(o, gusty(5.0, 1.5));
  const int asked = events_.index("replan_requested");
  ASSERT_GE(asked, 0) << events_.dump();
  EXPECT_LT(events_.list[static_cast<std::size_t>(asked)]["s_p"].get<double>(), 0.85);
  const int received = events_.index("replan_received");
  ASSERT_GT(received, asked) << events_.dump();
  const nlohmann::json& answer = events_.list[static_cast<std::size_t>(received)];
  EXPECT_GE(answer["held_s"].get<double>(), 0.0);
  EXPECT_GE(answer["plan_version"].get<int>(), 2);
  EXPECT_GE(s.replans, 1);
  EXPECT_TRUE(s.returned_home) << events_.dump();
  // The shore has the new version, and the agent was following it when it got home.
  EXPECT_EQ(vehicle_plan()["plan_version"], answer["plan_version"]);
  EXPECT_EQ(vehicle_plan()["vehicle"]["completed"].size(),
            s.tasks_completed.size() -
                static_cast<std::size_t>(std::count_if(
                    events_.list.begin() + received, events_.list.end(),
                    [](const nlohmann::json& e) { return e["kind"] == "task_done"; })));
}

TEST_F(ServerScenario, D_ReplanBeyondShoreRangeReturnsHomeAndTelemetryCatchesUp) {
  start_server();
  ASSERT_NO_FATAL_FAILURE(submit(paper_planned(example_mission("waverley-long"))));
  agent::AgentOptions o;
  o.delta_p = 0.85;
  o.shore_range_m = 55.0;
  const agent::AgentSummary s = fly(o, gusty(5.0, 1.5));
  const nlohmann::json asked = events_.first("replan_requested");
  ASSERT_FALSE(asked.is_null()) << events_.dump();
  EXPECT_GT(asked["from_shore_m"].get<double>(), 55.0);
  const nlohmann::json failed = events_.first("replan_failed");
  ASSERT_FALSE(failed.is_null());
  EXPECT_EQ(failed["reason"], "beyond shore range");
  EXPECT_EQ(events_.count("replan_received"), 0);
  EXPECT_TRUE(s.returned_home) << events_.dump();
  EXPECT_EQ(vehicle_plan()["plan_version"], 1);  // nothing reached the shore
  // Telemetry held while out of range arrived once back in range: every sample, once.
  EXPECT_EQ(stored_samples().size(), samples_sent_);
}

// Issue 13: the vehicle's forecast reaches the shore in its telemetry, the mean and, once the
// vehicle has calibrated it on its own past forecasts, the band; with the battery voltage.
TEST_F(ServerScenario, ForecastTelemetryCarriesTheMeanAndTheBandAshore) {
  start_server();
  ASSERT_NO_FATAL_FAILURE(submit(example_mission("waverley-medium")));
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
  agent::PhysicsForecaster physics(vessel);
  const agent::AgentSummary s = fly(agent::AgentOptions{}, gusty(3.0, 0.8), {}, &physics);
  EXPECT_TRUE(s.returned_home) << events_.dump();
  std::size_t forecasts = 0, banded = 0;
  for (const nlohmann::json& sample : stored_samples()) {
    // Measured from the first power sample on (absent before).
    if (sample["mode"] != "starting") {
      EXPECT_GT(sample.value("voltage_v", 0.0), 10.0) << sample;
    }
    if (!sample.contains("forecast") || sample["forecast"].is_null()) continue;
    const nlohmann::json& f = sample["forecast"];
    ++forecasts;
    EXPECT_GT(f["energy_j"].get<double>(), 0.0) << f;
    EXPECT_LE(f["horizon_s"].get<double>(), 30.0 + 1e-9) << f;
    if (f.contains("low_j")) {
      ++banded;
      EXPECT_LE(f["low_j"].get<double>(), f["high_j"].get<double>()) << f;
    }
  }
  EXPECT_GT(forecasts, 100u);
  EXPECT_GT(banded, forecasts / 2);
  // And the band is checked as the vehicle goes: most measured energies fell inside it.
  EXPECT_GT(s.forecasts_resolved, 100u);
  EXPECT_GT(s.forecast_band_hit_rate, 0.5);
}

TEST_F(ServerScenario, G_ServerKilledMidMissionAgentKeepsToTheRulesTelemetryArrivesAfter) {
  // A fixed port: the agent's link keeps its address across the restart.
  start_server();
  const int port = port_;
  ASSERT_NO_FATAL_FAILURE(submit(example_mission("waverley-medium")));
  agent::AgentOptions o;
  o.delta_p = 0.85;
  const agent::AgentSummary s = fly(o, gusty(5.0, 1.5), [&](const agent::Agent&) {
    // Down from about 60 s to 160 s of agent time (wall time at 100x; the agent's own state
    // belongs to its thread).
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    server_.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    start_server(port);
  });
  EXPECT_FALSE(s.stranded) << events_.dump();
  EXPECT_TRUE(s.returned_home);
  // A replan asked while the shore was down was retried, then given up for home (or answered
  // after the restart): never left hanging.
  if (events_.index("replan_requested") >= 0) {
    EXPECT_TRUE(events_.count("replan_received") + events_.count("replan_failed") >= 1)
        << events_.dump();
  }
  // Everything sent while the server was down reached it after the restart, once each.
  const nlohmann::json samples = stored_samples();
  EXPECT_EQ(samples.size(), samples_sent_);
  for (std::size_t i = 1; i < samples.size(); ++i) {
    // 1 s apart (the last one, at the end, may be closer).
    EXPECT_LE(samples[i]["t"].get<double>() - samples[i - 1]["t"].get<double>(), 1.0 + 1e-6)
        << "a gap at sample " << i;
  }
}

}  // namespace
}  // namespace waverley::acceptance
