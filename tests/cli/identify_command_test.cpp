// The real `waverley identify` binary on logs the real `waverley sim` wrote: the report on
// stdout, the vessel file it writes (read back by another command), and bad input exiting 2
// naming the flag with nothing on stdout.
#include "../support/temp_dir.hpp"
#include "cli_test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;
using waverley::cli::testing::slurp;
using waverley::testing::TempDir;

namespace fs = std::filesystem;

// Logs of the medium example in calm water with every task in the budget, flown by the
// nominal trial ASV, made once for the suite.
class IdentifyCommand : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    fs::create_directories(dir_->path());
    std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) +
                     "/examples/missions/waverley-medium.geojson");
    nlohmann::json m = nlohmann::json::parse(in);
    m["environment"] = nlohmann::json::object();
    m["vehicles"][0]["budget_j"] = 200000;
    m["planner"] = {{"samples", 300}, {"scenarios", 100}};
    std::ofstream(mission()) << m.dump();
    const CommandRun r = run("sim --mission " + mission() +
                             " --nominal-plant --delta-b -1 --delta-p -1 --quiet --out " + logs());
    ASSERT_EQ(r.status, 0) << r.err;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static std::string mission() { return (dir_->path() / "calm.json").string(); }
  static std::string logs() { return (dir_->path() / "logs").string(); }
  static std::string path(const std::string& name) { return (dir_->path() / name).string(); }

  static TempDir* dir_;
};

TempDir* IdentifyCommand::dir_ = nullptr;

TEST_F(IdentifyCommand, HelpExitsZeroAndListsTheOptions) {
  const CommandRun r = run("identify --help");
  EXPECT_EQ(r.status, 0);
  for (const char* option : {"--logs", "--vessel", "--out", "--name"}) {
    EXPECT_NE(r.out.find(option), std::string::npos) << option << "\n" << r.out;
  }
}

TEST_F(IdentifyCommand, ReportsAndWritesAVesselOtherCommandsRead) {
  const std::string out = path("identified.json");
  const CommandRun r =
      run("identify --logs " + logs() + " --vessel waverley-asv --name asv-trial --out " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["vessel"], "asv-trial");
  EXPECT_EQ(report["prior_vessel"], "waverley-asv");
  ASSERT_EQ(report["parameters"].size(), 13u);
  std::vector<std::string> identified;
  for (const auto& p : report["parameters"]) {
    for (const char* key : {"name", "prior", "estimate", "sigma", "prior_sigma", "identified"}) {
      EXPECT_TRUE(p.contains(key)) << key << " in " << p;
    }
    if (p["identified"]) identified.push_back(p["name"]);
  }
  // Every parameter not identified is listed with its reason.
  EXPECT_EQ(report["not_identified"].size(), 13u - identified.size());
  for (const auto& n : report["not_identified"])
    EXPECT_FALSE(n["reason"].get<std::string>().empty());
  // The flights were the prior vessel itself: what is identified is close to it.
  for (const auto& p : report["parameters"]) {
    if (p["identified"]) {
      EXPECT_NEAR(p["factor"].get<double>(), 1.0, 0.1) << p;
    }
  }
  EXPECT_NE(std::find(identified.begin(), identified.end(), "power_scale"), identified.end());
  EXPECT_FALSE(report["residuals"].empty());

  const auto vessel = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(vessel["name"], "asv-trial");
  EXPECT_EQ(vessel["uncertainty"]["identified"]["parameters"].get<std::vector<std::string>>(),
            identified);
  EXPECT_EQ(vessel["provenance"]["identification"]["logs"][0].get<std::string>(),
            (fs::path(logs()) / "timeseries.csv").string());
  // The file is a vessel like any other.
  const CommandRun cruise = run("cruise-speed --vessel " + out);
  EXPECT_EQ(cruise.status, 0) << cruise.err;
}

TEST_F(IdentifyCommand, BadInputExits2NamingTheFlagWithNothingOnStdout) {
  const std::string out = path("never.json");
  struct Case {
    std::string args, flag;
  };
  fs::create_directories(path("broken"));
  std::ofstream(path("broken") + "/timeseries.csv") << "t,u,v\n0,0,0\n";
  for (const Case& c :
       {Case{"--logs " + path("missing") + " --out " + out, "--logs"},
        Case{"--logs " + path("broken") + " --out " + out, "--logs"},
        Case{"--logs " + logs() + " --vessel no-such-boat --out " + out, "--vessel"},
        Case{"--logs " + logs() + " --window -1 --out " + out, "--window"},
        Case{"--logs " + logs() + " --sigma-ratio 2 --out " + out, "--sigma-ratio"},
        Case{"--logs " + logs() + " --out " + path("no/such/dir.json"), "--out"}}) {
    const CommandRun r = run("identify " + c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.flag), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
