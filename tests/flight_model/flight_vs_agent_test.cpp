// The flight model against the closed loop it stands for: the onboard agent (EKF on noisy
// sensors, supervisor, pilot at 20 Hz) driving the simulated plant (120 Hz physics), both with
// the nominal vessel. Each case is a three-stop ordered mission (A, then B, then home) from home;
// a task's energy as the agent's monitor counts it (B's, or A's for the mission's first leg) is
// compared with the flight model's leg to it, which flies the pilot over the true state plus the
// replayed navigation error. The residuals measured here are the ones docs/energy-model.md
// states per case.
#include "waverley/flight_model/route_flight.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace waverley::flight {
namespace {

struct LegCase {
  const char* name;
  Eigen::Vector2d a, b;  // local metres; home is the origin
  double hold_b_s;
  double wind_mps;
  double tolerance;  // relative
  int compared = 1;  // the task compared: 0 (A, the mission's first leg) or 1 (B)
};

void PrintTo(const LegCase& c, std::ostream* os) { *os << c.name; }

nlohmann::json mission_json(const LegCase& c) {
  nlohmann::json tasks = nlohmann::json::array();
  tasks.push_back(
      {{"id", "A"}, {"position", {{"east_m", c.a.x()}, {"north_m", c.a.y()}}}, {"reward", 1}});
  nlohmann::json b = {
      {"id", "B"}, {"position", {{"east_m", c.b.x()}, {"north_m", c.b.y()}}}, {"reward", 1}};
  if (c.hold_b_s > 0.0) {
    b["kind"] = "hold";
    b["hold_s"] = c.hold_b_s;
  }
  tasks.push_back(b);
  return {{"version", 1},
          {"name", c.name},
          {"home", {{"lat", -41.431043}, {"lon", 147.188485}}},
          {"ordered", true},
          {"vehicles", {{{"id", "asv-1"}, {"vessel", "waverley-asv"}, {"budget_j", 200000}}}},
          {"tasks", tasks},
          {"environment", {{"wind", {{"speed_mps", c.wind_mps}, {"from_deg", 270.0}}}}},
          {"planner", {{"mode", "paper"}, {"samples", 200}, {"scenarios", 100}}}};
}

class FlightVsAgent : public ::testing::TestWithParam<LegCase> {};

TEST_P(FlightVsAgent, TaskEnergyWithinTheStatedResidual) {
  const LegCase& c = GetParam();
  const protocol::Mission mission =
      protocol::parse_mission(mission_json(c), protocol::MissionParseOptions{});
  const protocol::Vessel& vessel = mission.vehicles[0].vessel;

  // The closed loop: nominal vessel, the mission's weather, sensor noise on; no recourse. The
  // noise makes each run a different realisation (a task's energy varies 4-12 % between runs):
  // the mean over runs is compared, with enough runs that its standard error is 1-2 %.
  constexpr int kRuns = 32;
  const std::string compared = c.compared == 0 ? "A" : "B";
  double measured_j = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    mission_sim::MissionSimOptions o;
    o.plant.seed = 11 + static_cast<std::uint64_t>(run);
    o.plant.draw_true_model = false;
    o.plant.battery.draw_capacity = false;
    o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
    double task_j = -1.0;
    const mission_sim::MissionSimResult r =
        mission_sim::simulate_mission(mission, o, [&](const nlohmann::json& e) {
          if (e.value("kind", "") == "task_done" && e.value("task", "") == compared) {
            task_j = e["energy_j"].get<double>();
          }
        });
    ASSERT_TRUE(r.summary.returned_home);
    ASSERT_GT(task_j, 0.0);
    measured_j += task_j / kRuns;
  }

  // The flight model: the same stops from the same launch pose (at rest facing A), with the
  // navigation error of the agent's filter, over as many realisations.
  const std::vector<RouteStop> stops = {{c.a, 0.0}, {c.b, c.hold_b_s}, {{0.0, 0.0}, 0.0}};
  FlightOptions options;
  options.navigation_error = &navigation_error_for(vessel);
  options.navigation_from_start = true;
  constexpr int kFlights = 256;
  double predicted_j = 0.0;
  for (int k = 0; k < kFlights; ++k) {
    options.navigation_stream = static_cast<std::uint64_t>(k);
    const FlightResult f = fly_route(vessel, nominal_world(vessel, mission.environment),
                                     at_rest_facing({0.0, 0.0}, c.a), stops, options);
    ASSERT_EQ(f.status, FlightStatus::kCompleted);
    ASSERT_EQ(f.legs.size(), 3u);
    predicted_j += f.legs[static_cast<std::size_t>(c.compared)].energy_j / kFlights;
  }
  const double residual = (measured_j - predicted_j) / predicted_j;
  RecordProperty("residual", std::to_string(residual));
  std::printf("%s: agent %.0f J, flight model %.0f J, residual %+.1f %%\n", c.name, measured_j,
              predicted_j, 100.0 * residual);
  EXPECT_LT(std::abs(residual), c.tolerance)
      << "agent " << measured_j << " J, flight model " << predicted_j << " J";
}

TEST(NavigationError, MeasuredFromTheAgentsFilter) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
  const NavigationErrorModel& m = navigation_error_for(vessel);
  EXPECT_GT(m.measured_s, 300.0);
  EXPECT_EQ(m.record.size(), static_cast<std::size_t>(std::lround(m.measured_s / m.step_s)));
  // The filter's errors are those of a GNSS-aided EKF: decimetres in position, a fraction of a
  // degree in heading, centimetres per second in velocity; none zero (the sensors are noisy).
  EXPECT_GT(m.std[0], 0.05);
  EXPECT_LT(m.std[0], 2.0);
  EXPECT_GT(m.std[2], 1e-4);
  EXPECT_LT(m.std[2], 0.05);
  EXPECT_GT(m.std[3], 1e-3);
  EXPECT_LT(m.std[3], 0.3);
  for (int k = 0; k < NavigationErrorModel::kChannels; ++k) {
    const auto c = static_cast<std::size_t>(k);
    EXPECT_GT(m.time_constant_s[c], 0.0) << "channel " << k;
    std::printf("channel %d: std %.4g, time constant %.3g s (of %.0f s)\n", k, m.std[c],
                m.time_constant_s[c], m.measured_s);
  }
}

TEST(NavigationError, ReplaysTheRecordFromAnOffsetAtItsStep) {
  NavigationErrorModel m;
  m.step_s = 0.05;
  for (int i = 0; i < 50; ++i) m.record.push_back({double(i), 0.0, 0.0, 0.0, 0.0, 0.0});
  m.std = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  m.time_constant_s = {1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  NavigationError replay(m, 0.05, 1, 7);
  const double first = replay.step()[0];
  for (int i = 1; i <= 60; ++i) {
    EXPECT_EQ(replay.step()[0], std::fmod(first + i, 50.0)) << "tick " << i;  // wraps around
  }
  // Other streams start elsewhere in the record.
  int other_offsets = 0;
  for (std::uint64_t stream = 8; stream < 18; ++stream) {
    other_offsets += NavigationError(m, 0.05, 1, stream).step()[0] != first ? 1 : 0;
  }
  EXPECT_GE(other_offsets, 8);
  // At another step the record cannot be replayed: the Gauss-Markov fit, off the record's grid.
  NavigationError fit(m, 0.02, 1, 7);
  int off_grid = 0;
  for (int i = 0; i < 20; ++i) {
    const double x = fit.step()[0];
    off_grid += x != std::round(x) ? 1 : 0;
  }
  EXPECT_EQ(off_grid, 20);
}

TEST(NavigationError, AFlightFromTheStartPlaysAStartUpRecordFirst) {
  NavigationErrorModel m;
  m.step_s = 0.05;
  for (int i = 0; i < 50; ++i) m.record.push_back({double(i), 0.0, 0.0, 0.0, 0.0, 0.0});
  m.startups = {{{-1.0, 0, 0, 0, 0, 0}, {-2.0, 0, 0, 0, 0, 0}, {-3.0, 0, 0, 0, 0, 0}}};
  NavigationError started(m, 0.05, 1, 7, true);
  EXPECT_EQ(started.step()[0], -1.0);
  EXPECT_EQ(started.step()[0], -2.0);
  EXPECT_EQ(started.step()[0], -3.0);
  // Then the settled record, from its drawn offset.
  const double next = started.step()[0];
  EXPECT_GE(next, 0.0);
  EXPECT_EQ(started.step()[0], std::fmod(next + 1.0, 50.0));
  // A flight that does not start the mission never sees the start-up.
  NavigationError settled(m, 0.05, 1, 7);
  for (int i = 0; i < 60; ++i) EXPECT_GE(settled.step()[0], 0.0);
}

TEST(NavigationError, StartUpRecordsAreLargerThanTheSettledError) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
  const NavigationErrorModel& m = navigation_error_for(vessel);
  ASSERT_FALSE(m.startups.empty());
  double startup_sq = 0.0, settled_sq = 0.0;
  std::size_t n = 0;
  for (const auto& s : m.startups) {
    for (const auto& e : s) startup_sq += e[0] * e[0] + e[1] * e[1], ++n;
  }
  for (const auto& e : m.record) settled_sq += e[0] * e[0] + e[1] * e[1];
  ASSERT_GT(n, 0u);
  // The filter starts from one GPS fix and converges: its position error is larger at first.
  EXPECT_GT(startup_sq / static_cast<double>(n), settled_sq / static_cast<double>(m.record.size()));
}

INSTANTIATE_TEST_SUITE_P(
    Legs, FlightVsAgent,
    ::testing::Values(LegCase{"Straight", {15.0, 0.0}, {35.0, 0.0}, 0.0, 0.0, 0.05},
                      LegCase{"Turn90", {15.0, 0.0}, {15.0, 20.0}, 0.0, 0.0, 0.04},
                      LegCase{"Turn180", {25.0, 0.0}, {5.0, 0.5}, 0.0, 0.0, 0.03},
                      LegCase{"HoldInWind", {15.0, 0.0}, {25.0, 10.0}, 40.0, 5.0, 0.05},
                      LegCase{"FirstLeg", {20.0, 0.0}, {20.0, 20.0}, 0.0, 0.0, 0.04, 0}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace waverley::flight
