// The flight model against the closed loop it stands for: the onboard agent (EKF on noisy
// sensors, supervisor, pilot at 20 Hz) driving the simulated plant (120 Hz physics), both with
// the nominal vessel. Each case is a three-stop ordered mission (A, then B, then home) from home;
// the task B's energy as the agent's monitor counts it is compared with the flight model's leg
// to B, which flies the pilot over the true state at 40 Hz. The residuals measured here are the
// ones docs/energy-model.md states per case.
#include "waverley/flight_model/route_flight.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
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
  // noise makes each run a different realisation: the mean over runs is compared.
  constexpr int kRuns = 6;
  double measured_b = 0.0;
  for (int run = 0; run < kRuns; ++run) {
    mission_sim::MissionSimOptions o;
    o.plant.seed = 11 + static_cast<std::uint64_t>(run);
    o.plant.draw_true_model = false;
    o.plant.battery.draw_capacity = false;
    o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = -1.0;
    double task_b = -1.0;
    const mission_sim::MissionSimResult r =
        mission_sim::simulate_mission(mission, o, [&](const nlohmann::json& e) {
          if (e.value("kind", "") == "task_done" && e.value("task", "") == "B") {
            task_b = e["energy_j"].get<double>();
          }
        });
    ASSERT_TRUE(r.summary.returned_home);
    ASSERT_GT(task_b, 0.0);
    measured_b += task_b / kRuns;
  }

  // The flight model: the same stops from the same launch pose (at rest facing A), with the
  // navigation error of the agent's filter, over as many realisations.
  const std::vector<RouteStop> stops = {{c.a, 0.0}, {c.b, c.hold_b_s}, {{0.0, 0.0}, 0.0}};
  FlightOptions options;
  options.navigation_error = &navigation_error_for(vessel);
  constexpr int kFlights = 24;
  double predicted_b = 0.0;
  for (int k = 0; k < kFlights; ++k) {
    options.navigation_stream = static_cast<std::uint64_t>(k);
    const FlightResult f = fly_route(vessel, nominal_world(vessel, mission.environment),
                                     at_rest_facing({0.0, 0.0}, c.a), stops, options);
    ASSERT_EQ(f.status, FlightStatus::kCompleted);
    ASSERT_EQ(f.legs.size(), 3u);
    predicted_b += f.legs[1].energy_j / kFlights;
  }
  const double residual = (measured_b - predicted_b) / predicted_b;
  RecordProperty("residual", std::to_string(residual));
  EXPECT_LT(std::abs(residual), c.tolerance)
      << "agent " << measured_b << " J, flight model " << predicted_b << " J";
}

TEST(NavigationError, MeasuredFromTheAgentsFilter) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
  const NavigationErrorModel& m = navigation_error_for(vessel);
  EXPECT_GT(m.measured_s, 100.0);
  // The filter's errors are those of a GNSS-aided EKF: decimetres in position, a fraction of a
  // degree in heading, centimetres per second in velocity; none zero (the sensors are noisy).
  EXPECT_GT(m.std[0], 0.05);
  EXPECT_LT(m.std[0], 2.0);
  EXPECT_GT(m.std[2], 1e-4);
  EXPECT_LT(m.std[2], 0.05);
  EXPECT_GT(m.std[3], 1e-3);
  EXPECT_LT(m.std[3], 0.3);
  for (int k = 0; k < NavigationErrorModel::kChannels; ++k) {
    EXPECT_GT(m.time_constant_s[static_cast<std::size_t>(k)], 0.0) << "channel " << k;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Legs, FlightVsAgent,
    ::testing::Values(LegCase{"Straight", {15.0, 0.0}, {35.0, 0.0}, 0.0, 0.0, 0.03},
                      LegCase{"Turn90", {15.0, 0.0}, {15.0, 20.0}, 0.0, 0.0, 0.05},
                      LegCase{"Turn180", {25.0, 0.0}, {5.0, 0.5}, 0.0, 0.0, 0.03},
                      LegCase{"HoldInWind", {15.0, 0.0}, {25.0, 10.0}, 40.0, 5.0, 0.03}),
    [](const auto& param_info) { return std::string(param_info.param.name); });

}  // namespace
}  // namespace waverley::flight
