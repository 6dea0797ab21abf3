// The agent's logs: timeseries.csv (header, NaN as empty, RFC 4180 quoting), events.jsonl (one
// object per line), summary.json, and an unwritable directory rejected naming --log.
#include "waverley/agent/agent_log.hpp"
#include "waverley/protocol/error.hpp"

#include "../support/temp_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

namespace waverley::agent {
namespace {

using waverley::testing::TempDir;

namespace fs = std::filesystem;

std::vector<std::string> lines(const fs::path& file) {
  std::ifstream in(file);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

LogRow sample_row() {
  LogRow r;
  r.t_s = 1.5;
  r.x = 10.0;
  r.y = -2.0;
  r.psi = 0.25;
  r.u = 1.0;
  r.v = 0.0;
  r.r = -0.125;
  r.tau_x = 20.0;
  r.tau_y = 0.0;
  r.tau_n = 3.0;
  r.duty = {0.5, -0.25};
  r.voltage_v = 12.5;
  r.current_a = 4.0;
  r.power_w = 50.0;
  r.energy_j = 75.0;
  r.s_b = 1.0;
  r.s_p = 0.875;
  r.s_t = 0.5;
  r.from_x = 0.0;  // a transit's segment; no hold heading
  r.from_y = 1.0;
  r.target_x = 2.0;
  r.target_y = 3.0;
  r.wind_x = 1.25;
  r.wind_y = -0.5;
  r.mode = "transit";
  r.task = "T1";
  return r;
}

TEST(AgentLog, TimeseriesHeaderHasOneDutyColumnPerThruster) {
  TempDir dir;
  { AgentLog log((dir.path() / "run").string(), 3); }
  const auto rows = lines(dir.path() / "run" / "timeseries.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(
      rows[0],
      "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,duty_0,duty_1,duty_2,V,I,P,E,S_b,S_p,S_t,from_x,from_y,"
      "target_x,target_y,target_psi,wind_x,wind_y,mode,task");
}

TEST(AgentLog, RowsWriteValuesInHeaderOrder) {
  TempDir dir;
  {
    AgentLog log(dir.path().string(), 2);
    EXPECT_EQ(log.directory(), dir.path().string());
    log.row(sample_row());
  }
  const auto rows = lines(dir.path() / "timeseries.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0],
            "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,duty_0,duty_1,V,I,P,E,S_b,S_p,S_t,from_x,from_y,"
            "target_x,target_y,target_psi,wind_x,wind_y,mode,task");
  EXPECT_EQ(rows[1],
            "1.5,10,-2,0.25,1,0,-0.125,20,0,3,0.5,-0.25,12.5,4,50,75,1,0.875,0.5,0,1,2,3,,1.25,-0."
            "5,transit,T1");
}

TEST(AgentLog, NanSurvivalsAreEmptyFieldsAndMissingDutiesZero) {
  TempDir dir;
  {
    AgentLog log(dir.path().string(), 2);
    LogRow r = sample_row();
    r.duty = {0.5};  // one short: the second thruster's column is 0
    r.s_b = 0.75;
    r.s_p = std::numeric_limits<double>::quiet_NaN();
    r.s_t = std::numeric_limits<double>::quiet_NaN();
    r.mode = "returning_home";
    r.task = "";
    log.row(r);
  }
  const auto rows = lines(dir.path() / "timeseries.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1],
            "1.5,10,-2,0.25,1,0,-0.125,20,0,3,0.5,0,12.5,4,50,75,0.75,,,0,1,2,3,,1.25,-0.5,"
            "returning_home,");
}

TEST(AgentLog, TaskIdWithCommaOrQuoteIsQuoted) {
  TempDir dir;
  {
    AgentLog log(dir.path().string(), 1);
    LogRow r = sample_row();
    r.duty = {0.0};
    r.task = "buoy 3, north";
    log.row(r);
    r.task = "the \"big\" one";
    log.row(r);
  }
  const auto rows = lines(dir.path() / "timeseries.csv");
  ASSERT_EQ(rows.size(), 3u);
  const std::string prefix =
      "1.5,10,-2,0.25,1,0,-0.125,20,0,3,0,12.5,4,50,75,1,0.875,0.5,0,1,2,3,,1.25,-0.5,transit,";
  EXPECT_EQ(rows[1], prefix + "\"buoy 3, north\"");
  EXPECT_EQ(rows[2], prefix + "\"the \"\"big\"\" one\"");
}

TEST(AgentLog, EventsAreOneJsonObjectPerLineAndSummaryIsJson) {
  TempDir dir;
  {
    AgentLog log(dir.path().string(), 2);
    log.event({{"kind", "plan_started"}, {"t", 0.1}, {"tasks", {"T1", "T2"}}});
    log.event({{"kind", "task_done"}, {"t", 42.0}, {"task", "T1"}, {"note", "line\nbreak"}});
    // Events are flushed as they happen: readable before the log is closed.
    const auto early = lines(dir.path() / "events.jsonl");
    EXPECT_EQ(early.size(), 2u);
    log.summary({{"tasks_completed", {"T1"}}, {"returned_home", true}});
  }
  const auto events = lines(dir.path() / "events.jsonl");
  ASSERT_EQ(events.size(), 2u);
  const auto first = nlohmann::json::parse(events[0]);
  const auto second = nlohmann::json::parse(events[1]);
  EXPECT_EQ(first["kind"], "plan_started");
  EXPECT_EQ(first["tasks"], nlohmann::json({"T1", "T2"}));
  EXPECT_EQ(second["kind"], "task_done");
  EXPECT_EQ(second["task"], "T1");
  EXPECT_EQ(second["note"], "line\nbreak");
  const auto summary = nlohmann::json::parse(slurp(dir.path() / "summary.json"));
  EXPECT_EQ(summary["tasks_completed"], nlohmann::json({"T1"}));
  EXPECT_EQ(summary["returned_home"], true);
}

TEST(AgentLog, DirectoryUnderARegularFileIsRejectedNamingLog) {
  TempDir dir;
  fs::create_directories(dir.path());
  const fs::path file = dir.path() / "not_a_directory";
  std::ofstream(file) << "x";
  try {
    AgentLog log((file / "logs").string(), 2);
    FAIL() << "a log directory under a regular file was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField);
    EXPECT_EQ(e.field(), "--log");
  }
}

}  // namespace
}  // namespace waverley::agent
