// The agent's supervisor overrides (AgentOptions::low_voltage_v, low_voltage_timer_s,
// use_scenarios) reach the supervisor, and the low-voltage return home is an event whose reason
// says so. A stationary vehicle at a constant voltage: only the supervisor acts.
#include "agent_test_support.hpp"
#include "waverley/agent/agent.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace waverley::agent {
namespace {

// One task 15 m from the start, V_lim 10.2 V; no low level (the document has none).
nlohmann::json failsafe_plan() {
  return nlohmann::json::parse(R"({
    "mission": "m-1",
    "plan_version": 1,
    "status": "planned",
    "method": "exact",
    "vehicle": {
      "id": "asv-1",
      "budget_j": 250000.0,
      "tasks": ["T1"],
      "reward": 2.0,
      "ordered_tasks": [
        {"id": "T1", "lat": 51.5001, "lon": -0.1001, "x_m": 12.5, "y_m": -7.0, "reward": 2.0,
         "kind": "waypoint", "hold_s": 0}
      ],
      "legs": [
        {"from": "start", "to": "T1", "mean_j": 1000.0, "std_j": 100.0},
        {"from": "T1", "to": "home", "mean_j": 1200.0, "std_j": 90.0}
      ],
      "start": {"lat": 51.5, "lon": -0.1, "x_m": 1.0, "y_m": 2.0},
      "home": {"lat": 51.5, "lon": -0.1, "x_m": 0.0, "y_m": 0.0},
      "energy_mean_j": 2200.0,
      "energy_std_j": 135.0,
      "replan_basis_j": 2300.0,
      "battery": {"capacity_j": 302400.0, "capacity_std_j": 275.0, "limit_voltage_v": 10.2},
      "thresholds": {"delta_b": 0.6, "delta_p": 0.85, "delta_t": -1}
    }
  })");
}

// Stays at the start, heading east, the battery at a constant voltage and 1 A.
class StillVehicle : public VehicleIo {
 public:
  explicit StillVehicle(double voltage_v) : voltage_v_(voltage_v) {}
  SensorFrame read(double t_s) override {
    SensorFrame f;
    f.imu.push_back({t_s - 1e-3, 0.0, 0.0, Eigen::Vector2d::Zero()});
    f.gps.push_back({t_s, Eigen::Vector2d(1.0, 2.0)});
    f.power.push_back({t_s, voltage_v_, 1.0});
    return f;
  }
  void write(const ActuatorCommand&) override {}

 private:
  double voltage_v_;
};

// A shore that never answers.
class SilentLink : public ShoreLink {
 public:
  void start_plan_fetch() override {}
  std::optional<LinkReply> poll_plan() override { return std::nullopt; }
  void start_replan(const nlohmann::json&) override {}
  std::optional<LinkReply> poll_replan() override { return std::nullopt; }
  void queue_telemetry(nlohmann::json) override {}
  std::size_t telemetry_backlog() const override { return 0; }
  std::vector<nlohmann::json> take_commands() override { return {}; }
  bool flush(double) override { return true; }
};

// Runs 20 s at 20 Hz; the events it emitted.
std::vector<nlohmann::json> fly_still(Agent& agent) {
  std::vector<nlohmann::json> events;
  agent.set_event_sink([&](const nlohmann::json& e) { events.push_back(e); });
  for (int k = 0; k <= 400 && agent.running(); ++k) agent.tick(k / 20.0);
  return events;
}

std::vector<nlohmann::json> events_of_kind(const std::vector<nlohmann::json>& events,
                                           const std::string& kind) {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json& e : events) {
    if (e.value("kind", "") == kind) out.push_back(e);
  }
  return out;
}

TEST(AgentFailsafe, OptionsOverrideTheSupervisorsDefaults) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  StillVehicle io(12.0);
  SilentLink link;
  {
    Agent agent(vessel, failsafe_plan(), io, link);
    const SupervisorOptions& s = agent.supervisor().options();
    EXPECT_EQ(s.low_voltage_v, 0.0);  // the plan has no low level: disabled
    EXPECT_EQ(s.low_voltage_timer_s, 10.0);
    EXPECT_TRUE(s.use_scenarios);
    EXPECT_DOUBLE_EQ(s.limit_voltage_v, 10.2);  // the plan's
  }
  AgentOptions o;
  o.low_voltage_v = 11.1;
  o.low_voltage_timer_s = 3.0;
  o.use_scenarios = false;
  Agent agent(vessel, failsafe_plan(), io, link, o);
  const SupervisorOptions& s = agent.supervisor().options();
  EXPECT_DOUBLE_EQ(s.low_voltage_v, 11.1);
  EXPECT_DOUBLE_EQ(s.low_voltage_timer_s, 3.0);
  EXPECT_FALSE(s.use_scenarios);
  EXPECT_DOUBLE_EQ(s.limit_voltage_v, 10.2);
}

TEST(AgentFailsafe, LowVoltageReturnsHomeWithItsReason) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  SilentLink link;
  // The paper's checks: the voltage failsafe alone (the belief's battery estimate would read
  // 10.8 V as a nearly empty battery and go home on the safe-return check).
  AgentOptions paper;
  paper.checks = protocol::SupervisorChecks::kPaper;
  {
    // 10.8 V: above V_lim, and no low level by default: the vehicle carries on.
    StillVehicle io(10.8);
    Agent agent(vessel, failsafe_plan(), io, link, paper);
    const std::vector<nlohmann::json> events = fly_still(agent);
    EXPECT_TRUE(events_of_kind(events, "return_home").empty());
    EXPECT_EQ(agent.supervisor().mode(), SupervisorMode::kFollowingPlan);
  }
  StillVehicle io(10.8);
  AgentOptions o = paper;
  o.low_voltage_v = 11.0;
  o.low_voltage_timer_s = 5.0;
  Agent agent(vessel, failsafe_plan(), io, link, o);
  const std::vector<nlohmann::json> events = fly_still(agent);
  const std::vector<nlohmann::json> home = events_of_kind(events, "return_home");
  ASSERT_EQ(home.size(), 1u);
  EXPECT_EQ(home[0].value("reason", ""), "low_voltage");
  EXPECT_DOUBLE_EQ(home[0].value("voltage_v", 0.0), 10.8);
  EXPECT_GE(home[0].value("below_s", 0.0), 5.0);
  // The timer starts on the first supervised tick (after the start): home by 5.2 s.
  EXPECT_GE(home[0].value("t", 0.0), 5.0);
  EXPECT_LE(home[0].value("t", 0.0), 5.2);
  EXPECT_TRUE(events_of_kind(events, "emergency").empty());
  EXPECT_EQ(agent.summary().events.at("return_home"), 1);
}

TEST(AgentFailsafe, InvalidLowVoltageOptionsAreRejectedNamingTheField) {
  std::string why;
  AgentOptions o;
  o.low_voltage_timer_s = -1.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_timer_s"), std::string::npos) << why;
  o = {};
  o.low_voltage_v = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("low_voltage_v"), std::string::npos) << why;
  // Below the plan's V_lim (10.2 V) the supervisor refuses it.
  o = {};
  o.low_voltage_v = 10.0;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  StillVehicle io(12.0);
  SilentLink link;
  EXPECT_THROW(Agent(test::preset("waverley-asv"), failsafe_plan(), io, link, o),
               std::invalid_argument);
}

}  // namespace
}  // namespace waverley::agent
