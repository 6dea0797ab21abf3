// `waverley campaign` as operators run it: its outputs on disk, and under `mpirun -np 2` the
// same outputs byte for byte as one process with the same seed (issue 12).
#include "cli_test_support.hpp"
#include "waverley/protocol/csv.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace waverley::cli::testing {
namespace {

std::string campaign_args(const std::filesystem::path& out,
                          const std::string& policies = "fixed-margin") {
  return std::string("campaign --mission ") + WAVERLEY_SOURCE_DIR +
         "/examples/missions/waverley-close.geojson --runs 3 --seed 9 --threads 1 --policies " +
         policies + " --out " + out.string();
}

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("waverley_campaign_" + std::to_string(::getpid()) + "_" + name);
}

TEST(CampaignCommand, HelpListsTheOptions) {
  const CommandRun help = run("campaign --help");
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--mission", "--runs", "--weather", "--policies", "--seed",
                             "--battery-margin", "--forecaster", "--out"}) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  }
}

TEST(CampaignCommand, BadInputNamesTheOption) {
  const CommandRun policy = run(campaign_args(scratch("bad"), "waverley,fastest"));
  EXPECT_EQ(policy.status, 2);
  EXPECT_NE(policy.err.find("--policies"), std::string::npos) << policy.err;
  EXPECT_NE(policy.err.find("fastest"), std::string::npos) << policy.err;
  const CommandRun weather = run(campaign_args(scratch("bad")) + " --weather no-such-file.json");
  EXPECT_NE(weather.status, 0);
  EXPECT_NE(weather.err.find("no-such-file.json"), std::string::npos) << weather.err;
  // The close mission's budget is 21.6 kJ of a 302 kJ battery: 20 budgets do not fit.
  const CommandRun margin = run(campaign_args(scratch("bad")) + " --battery-margin 20");
  EXPECT_EQ(margin.status, 2);
  EXPECT_NE(margin.err.find("--battery-margin"), std::string::npos) << margin.err;
  EXPECT_NE(margin.err.find("waverley-close"), std::string::npos) << margin.err;
  const CommandRun forecaster =
      run(campaign_args(scratch("bad")) + " --forecaster no-such-model.json");
  EXPECT_EQ(forecaster.status, 2);
  EXPECT_NE(forecaster.err.find("--forecaster"), std::string::npos) << forecaster.err;
  EXPECT_FALSE(std::filesystem::exists(scratch("bad")));
}

// The waverley policy with the physics forecaster flies the same truths as without it (the
// same seed): the runs' truth columns agree.
TEST(CampaignCommand, TheForecasterFliesTheSameTruths) {
  const auto plain = scratch("plain"), forecast = scratch("forecast");
  ASSERT_EQ(run(campaign_args(plain, "waverley")).status, 0);
  const CommandRun r = run(campaign_args(forecast, "waverley") + " --forecaster physics");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto column = [](const std::filesystem::path& dir, const std::string& name) {
    std::istringstream csv(slurp((dir / "runs.csv").string()));
    std::string line;
    std::getline(csv, line);
    const std::vector<std::string> header = protocol::split_csv_line(line);
    const auto index =
        static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
    std::vector<std::string> values;
    while (std::getline(csv, line)) values.push_back(protocol::split_csv_line(line).at(index));
    return values;
  };
  EXPECT_EQ(column(plain, "true_wind_mps"), column(forecast, "true_wind_mps"));
  EXPECT_EQ(column(plain, "plant_seed"), column(forecast, "plant_seed"));
  EXPECT_EQ(column(forecast, "true_wind_mps").size(), 3u);
  std::filesystem::remove_all(plain);
  std::filesystem::remove_all(forecast);
}

// One process's outputs on disk; then mpirun from Debian's OpenMPI (scripts/install-deps.sh
// installs it): two ranks split the 3 runs 2 + 1 and write the same outputs byte for byte. The
// cheapest policy keeps it short (hindsight's merge is checked in tests/campaign).
TEST(CampaignCommand, WritesItsOutputsAndTwoMpiRanksWriteTheSame) {
  const auto one = scratch("single"), two = scratch("mpi");
  const CommandRun single = run(campaign_args(one));
  ASSERT_EQ(single.status, 0) << single.err;
  EXPECT_NE(single.out.find("waverley-close  fixed-margin: reward"), std::string::npos)
      << single.out;
  for (const char* file : {"runs.csv", "summary.json", "timings.json", "waverley-close-reward.svg",
                           "waverley-close-stranded.svg"}) {
    EXPECT_TRUE(std::filesystem::exists(one / file)) << file;
  }
  const nlohmann::json timings = nlohmann::json::parse(slurp((one / "timings.json").string()));
  EXPECT_EQ(timings["processes"], 1);
  EXPECT_EQ(timings["flights"], 3);
  EXPECT_GT(timings["simulated_s_per_core_s"].get<double>(), 1.0);
  EXPECT_GT(slurp((one / "runs.csv").string()).size(), 300u);

  if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "no mpirun";
  // Root in CI containers needs OpenMPI's consent. Under AddressSanitizer, OpenMPI's plugins
  // leak at MPI_Finalize and are unloaded before LeakSanitizer reports, so the leaks cannot be
  // suppressed by library: leak checks are off for the ranks only (the one-process run keeps them).
  const std::string mpirun =
      "env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ASAN_OPTIONS=detect_leaks=0 "
      "mpirun --oversubscribe -np 2 " +
      std::string(WAVERLEY_BIN_DIR) + "/waverley " + campaign_args(two);
  const std::string log = scratch("mpi.log").string();
  ASSERT_EQ(std::system((mpirun + " >" + log + " 2>&1").c_str()), 0) << slurp(log);
  const nlohmann::json two_timings = nlohmann::json::parse(slurp((two / "timings.json").string()));
  EXPECT_EQ(two_timings["processes"], 2) << "the binary was built without MPI";
  for (const char* file :
       {"runs.csv", "summary.json", "waverley-close-reward.svg", "waverley-close-stranded.svg"}) {
    EXPECT_EQ(slurp((two / file).string()), slurp((one / file).string())) << file;
  }
  std::filesystem::remove_all(one);
  std::filesystem::remove_all(two);
  std::filesystem::remove(log);
}

}  // namespace
}  // namespace waverley::cli::testing
