// Reading logs for identification: the agent's own AgentLog files read back column for column,
// malformed files are refused naming the file, line and column, and logs that excite nothing
// identify nothing, saying why.
#include "identification_support.hpp"
#include "waverley/agent/agent_log.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace waverley::identification_test {
namespace {

using energy::read_vehicle_log;

// Passes when `f` throws a waverley::Error with this code whose message contains `text`.
template <typename F>
::testing::AssertionResult fails_with(F&& f, ErrorCode code, const std::string& text) {
  try {
    f();
  } catch (const Error& e) {
    if (e.code() == code && std::string(e.what()).find(text) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "got " << error_code_name(e.code()) << ": " << e.what();
  }
  return ::testing::AssertionFailure() << "no error";
}

void write(const std::filesystem::path& dir, const std::string& text) {
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "timeseries.csv") << text;
}

const std::string kHeader =
    "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,duty_0,duty_1,duty_2,V,I,P,E,S_b,S_p,S_t,mode,task\n";

TEST(VehicleLog, ReadsWhatTheAgentWrites) {
  testing::TempDir dir;
  {
    agent::AgentLog log(dir.string(), 3);
    agent::LogRow row;
    row.t_s = 0.05;
    row.u = 0.5;
    row.v = -0.01;
    row.r = 0.02;
    row.duty = {0.0, 0.3, -0.25};
    row.voltage_v = 12.6;
    row.power_w = 80.5;
    row.mode = "transit";
    row.task = "m1, the \"first\"";  // quoted by the writer
    log.row(row);
    row.t_s = 0.1;
    row.power_w = std::nan("");  // written empty
    row.mode = "holding_task";
    log.row(row);
  }
  const energy::VehicleLog log = read_vehicle_log(dir.string(), 3);
  ASSERT_EQ(log.rows(), 2u);
  EXPECT_EQ(log.t_s[1], 0.1);
  EXPECT_EQ(log.u[0], 0.5);
  EXPECT_EQ(log.v[0], -0.01);
  EXPECT_EQ(log.r[0], 0.02);
  EXPECT_EQ(log.duty[0], (std::vector<double>{0.0, 0.3, -0.25}));
  EXPECT_EQ(log.power_w[0], 80.5);
  EXPECT_TRUE(std::isnan(log.power_w[1]));
  EXPECT_EQ(log.voltage_v[0], 12.6);
  EXPECT_EQ(log.mode[0], energy::AllocationMode::kAutopilot);
  EXPECT_EQ(log.mode[1], energy::AllocationMode::kDynamicPositioning);
}

TEST(VehicleLog, MalformedFilesNameFileLineAndColumn) {
  testing::TempDir dir;
  const auto d = dir.path();
  EXPECT_TRUE(fails_with([&] { read_vehicle_log((d / "none").string(), 3); }, ErrorCode::kNotFound,
                         "timeseries.csv"));
  const std::string row = "0,0,0,0,0,0,0,0,0,0,0,0,0,12,1,30,0,,,,transit,\n";
  struct Case {
    std::string name, text;
    std::size_t thrusters;
    ErrorCode code;
    std::string message;
  };
  for (const Case& c :
       {Case{"no-power", "t,u,v,r,duty_0,duty_1,duty_2,V,mode\n0,0,0,0,0,0,0,12,transit\n", 3,
             ErrorCode::kInvalidField, "no column \"P\""},
        Case{"two-thrusters", kHeader + row, 2, ErrorCode::kInvalidField, "more duty columns"},
        Case{"bad-number",
             kHeader + row + "0.05,0,0,0,fast,0,0,0,0,0,0,0,0,12,1,30,0,,,,transit,\n", 3,
             ErrorCode::kParseError, "line 3, column \"u\""},
        Case{"bad-mode", kHeader + "0,0,0,0,0,0,0,0,0,0,0,0,0,12,1,30,0,,,,cruising,\n", 3,
             ErrorCode::kParseError, "unknown mode \"cruising\""},
        Case{"backwards", kHeader + "1" + row.substr(1) + "0.5" + row.substr(1), 3,
             ErrorCode::kParseError, "time does not increase"}}) {
    write(d / c.name, c.text);
    EXPECT_TRUE(fails_with([&] { read_vehicle_log((d / c.name).string(), c.thrusters); }, c.code,
                           c.message))
        << c.name;
  }
}

TEST(VehicleLog, ALogOfAnotherVesselIsRefused) {
  energy::VehicleLog log;
  log.path = "two-thrusters.csv";
  log.t_s = {0.0};
  log.u = log.v = log.r = {0.0};
  log.duty = {{0.0, 0.0}};
  log.power_w = log.voltage_v = {30.0};
  log.mode = {energy::AllocationMode::kAutopilot};
  EXPECT_TRUE(fails_with([&] { energy::identify_vessel({log}, preset("waverley-asv")); },
                         ErrorCode::kInvalidField, "2 duties for the 3 thrusters"));
}

TEST(Identification, ALogThatExcitesNothingIdentifiesOnlyTheHotelLoad) {
  // Ten minutes at rest with the thrusters off: the power is the hotel load alone.
  energy::VehicleLog log;
  log.path = "at-rest.csv";
  for (int k = 0; k < 12000; ++k) {
    log.t_s.push_back(0.05 * k);
    log.u.push_back(0.0);
    log.v.push_back(0.0);
    log.r.push_back(0.0);
    log.duty.push_back({0.0, 0.0, 0.0});
    // A new 10 Hz sample every other row, with a small deterministic ripple.
    log.power_w.push_back(25.0 + 0.1 * std::sin(0.37 * (k / 2)));
    log.voltage_v.push_back(12.7);
    log.mode.push_back(energy::AllocationMode::kAutopilot);
  }
  const protocol::Vessel prior = preset("waverley-asv");
  const energy::IdentificationResult r = energy::identify_vessel({log}, prior);
  for (const energy::ParameterEstimate& p : r.parameters) {
    if (p.name == "hotel_w") {
      EXPECT_TRUE(p.identified);
      EXPECT_NEAR(p.estimate, 25.0, 0.01);
      continue;
    }
    EXPECT_FALSE(p.identified) << p.name;
    EXPECT_EQ(p.estimate, p.prior) << p.name;
    EXPECT_NE(p.reason.find("not excited"), std::string::npos) << p.name << ": " << p.reason;
  }
  EXPECT_EQ(r.windows, 0u);
  EXPECT_EQ(r.vessel.uncertainty.identified.parameters, std::vector<std::string>{"hotel_w"});
  // What was not identified keeps the prior's values and spreads.
  EXPECT_EQ(protocol::to_json(r.vessel)["hull"], protocol::to_json(prior)["hull"]);
  EXPECT_EQ(r.vessel.thrusters[0].power.k_forward, prior.thrusters[0].power.k_forward);
  EXPECT_EQ(r.vessel.uncertainty.damping_sigma, prior.uncertainty.damping_sigma);
}

}  // namespace
}  // namespace waverley::identification_test
