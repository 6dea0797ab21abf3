// Operator commands through the in-process link: pause (the vehicle holds until the time limit),
// return_home (home at once, no task done) and goto (to a local waypoint, then hold there). The
// commands are queued before the run; the agent takes them at its first tick after the start.
#include "../support/temp_dir.hpp"
#include "acceptance_support.hpp"
#include "waverley/mission_sim/simulate.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace waverley::acceptance {
namespace {

namespace fs = std::filesystem;
using mission_sim::MissionSimOptions;
using mission_sim::MissionSimResult;
using waverley::testing::TempDir;

// Every survival check off: only the operator changes what the vehicle does.
MissionSimOptions options_with_command(const nlohmann::json& command, double max_duration_s) {
  MissionSimOptions o;
  o.plant.seed = 5;
  o.agent.delta_b = -1.0;
  o.agent.delta_p = -1.0;
  o.agent.delta_t = -1.0;
  o.run.max_duration_s = max_duration_s;
  o.prepare_link = [command](mission_sim::InProcessLink& link) { link.push_command(command); };
  return o;
}

Outcome fly(MissionSimOptions options) { return acceptance::fly(medium(), options); }

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// The rows of timeseries.csv, by column name.
struct Timeseries {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::string at(const std::vector<std::string>& row, const std::string& column) const {
    for (std::size_t i = 0; i < header.size() && i < row.size(); ++i) {
      if (header[i] == column) return row[i];
    }
    return "";
  }
  double number(const std::vector<std::string>& row, const std::string& column) const {
    return std::stod(at(row, column));
  }
  // The first row at or after t_s (the last row when none).
  const std::vector<std::string>& row_at(double t_s) const {
    for (const auto& row : rows) {
      if (number(row, "t") >= t_s) return row;
    }
    return rows.back();
  }
};

Timeseries read_timeseries(const std::string& dir) {
  std::ifstream in(dir + "/timeseries.csv");
  Timeseries t;
  std::string line;
  if (std::getline(in, line)) t.header = split(line);
  while (std::getline(in, line)) t.rows.push_back(split(line));
  return t;
}

int count_after(const Events& events, int index, const std::string& kind) {
  int n = 0;
  for (std::size_t i = static_cast<std::size_t>(index) + 1; i < events.list.size(); ++i) {
    if (events.list[i].value("kind", "") == kind) ++n;
  }
  return n;
}

TEST(OperatorCommands, PauseHoldsTheVehicleUntilTheTimeLimit) {
  TempDir logs;
  MissionSimOptions o = options_with_command({{"command", "pause"}}, 120.0);
  o.log_dir = logs.string();
  const Outcome run = fly(o);
  const int command = run.events.index("command");
  ASSERT_GE(command, 0) << run.events.dump();
  const nlohmann::json& c = run.events.list[static_cast<std::size_t>(command)];
  EXPECT_EQ(c["command"], "pause");
  EXPECT_FALSE(c.contains("ignored")) << c;
  EXPECT_GE(run.events.index("plan_started"), 0);
  EXPECT_LT(run.events.index("plan_started"), command);
  EXPECT_EQ(count_after(run.events, command, "task_done"), 0) << run.events.dump();
  EXPECT_EQ(run.result.summary.tasks_completed.size(),
            static_cast<std::size_t>(run.events.count("task_done")));
  // Held until the time limit: stopped, away from home, nothing flown.
  const nlohmann::json stopped = run.events.first("stopped");
  ASSERT_FALSE(stopped.is_null()) << run.events.dump();
  EXPECT_GE(stopped["t"].get<double>(), 119.0);
  EXPECT_TRUE(run.result.summary.stranded);
  EXPECT_FALSE(run.result.summary.returned_home);
  EXPECT_EQ(run.events.count("return_home"), 0);
  EXPECT_NEAR(run.result.mission_s, 120.0, 1.0);
  const Timeseries t = read_timeseries(logs.string());
  ASSERT_GT(t.rows.size(), 100u);
  const auto& last = t.rows.back();
  EXPECT_EQ(t.at(last, "mode"), "paused");
  // Held where it was paused: the estimate at the end is near the one just after the command.
  const auto& paused = t.row_at(c["t"].get<double>() + 0.5);
  EXPECT_EQ(t.at(paused, "mode"), "paused");
  const double dx = t.number(last, "x") - t.number(paused, "x");
  const double dy = t.number(last, "y") - t.number(paused, "y");
  EXPECT_LT(std::hypot(dx, dy), 5.0) << dx << ", " << dy;
  // The log directory has the run's events and summary too.
  EXPECT_TRUE(fs::exists(logs.string() + "/events.jsonl"));
  EXPECT_TRUE(fs::exists(logs.string() + "/summary.json"));
}

TEST(OperatorCommands, ReturnHomeGoesHomeWithoutATask) {
  const Outcome run = fly(options_with_command({{"command", "return_home"}}, 600.0));
  const nlohmann::json command = run.events.first("command");
  ASSERT_FALSE(command.is_null()) << run.events.dump();
  EXPECT_EQ(command["command"], "return_home");
  const nlohmann::json home = run.events.first("return_home");
  ASSERT_FALSE(home.is_null()) << run.events.dump();
  EXPECT_EQ(home["reason"], "operator");
  EXPECT_EQ(run.events.count("task_done"), 0) << run.events.dump();
  EXPECT_TRUE(run.result.summary.tasks_completed.empty());
  EXPECT_DOUBLE_EQ(run.result.summary.reward, 0.0);
  EXPECT_TRUE(run.result.summary.returned_home) << run.events.dump();
  EXPECT_FALSE(run.result.summary.stranded);
  EXPECT_EQ(run.events.count("stopped"), 0);
  EXPECT_LT(run.result.mission_s, 600.0);
}

TEST(OperatorCommands, GotoReachesTheWaypointAndHoldsThere) {
  TempDir logs;
  MissionSimOptions o =
      options_with_command({{"command", "goto"}, {"x", 10.0}, {"y", -10.0}}, 300.0);
  o.log_dir = logs.string();
  const Outcome run = fly(o);
  const nlohmann::json command = run.events.first("command");
  ASSERT_FALSE(command.is_null()) << run.events.dump();
  EXPECT_EQ(command["command"], "goto");
  EXPECT_DOUBLE_EQ(command["x"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(command["y"].get<double>(), -10.0);
  const int reached = run.events.index("goto_reached");
  ASSERT_GE(reached, 0) << run.events.dump();
  const nlohmann::json& r = run.events.list[static_cast<std::size_t>(reached)];
  EXPECT_DOUBLE_EQ(r["x"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(r["y"].get<double>(), -10.0);
  EXPECT_LT(r["t"].get<double>(), 300.0);
  EXPECT_EQ(run.events.count("task_done"), 0) << run.events.dump();
  // Held at the waypoint until the time limit.
  EXPECT_GE(run.events.index("stopped"), reached);
  EXPECT_TRUE(run.result.summary.stranded);
  const Timeseries t = read_timeseries(logs.string());
  ASSERT_GT(t.rows.size(), 100u);
  const auto& last = t.rows.back();
  EXPECT_EQ(t.at(last, "mode"), "paused");
  const double x = t.number(last, "x");
  const double y = t.number(last, "y");
  EXPECT_LT(std::hypot(x - 10.0, y + 10.0), 5.0) << x << ", " << y;
  // It went there: where it was when the command came is further from the waypoint.
  const auto& from = t.row_at(command["t"].get<double>());
  EXPECT_EQ(t.at(from, "mode"), "goto");
  const double x0 = t.number(from, "x");
  const double y0 = t.number(from, "y");
  EXPECT_GT(std::hypot(x0 - 10.0, y0 + 10.0), std::hypot(x - 10.0, y + 10.0) + 5.0);
}

TEST(OperatorCommands, GotoWithAHoldTimeResumesThePlanAfterIt) {
  const Outcome run = fly(options_with_command(
      {{"command", "goto"}, {"x", 10.0}, {"y", -10.0}, {"hold_s", 15.0}}, 1800.0));
  const int reached = run.events.index("goto_reached");
  const int resumed = run.events.index("resumed");
  ASSERT_GE(reached, 0) << run.events.dump();
  ASSERT_GT(resumed, reached) << run.events.dump();
  EXPECT_NEAR(run.events.list[static_cast<std::size_t>(resumed)]["t"].get<double>() -
                  run.events.list[static_cast<std::size_t>(reached)]["t"].get<double>(),
              15.0, 0.1);
  // Then the plan as before: its tasks, and home.
  EXPECT_GT(run.events.index("task_done"), resumed);
  EXPECT_EQ(run.result.summary.tasks_completed, run.result.plan.vehicles.at(0).tasks);
  EXPECT_TRUE(run.result.summary.returned_home) << run.events.dump();
}

}  // namespace
}  // namespace waverley::acceptance
