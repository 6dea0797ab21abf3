// Every program's command-line conventions, on the real binaries: --version prints the
// program and the project version on stdout and exits 0; --help exits 0 with the usage on
// stdout; a usage error exits 2 with CLI11's message on stderr and nothing on stdout.
#include "cli_test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace {

using waverley::cli::testing::CommandRun;
using waverley::cli::testing::run;

class Conventions : public ::testing::TestWithParam<const char*> {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(std::string(WAVERLEY_BIN_DIR) + "/" + GetParam())) {
      GTEST_SKIP() << GetParam() << " is not built (WAVERLEY_BUILD_BENCH=OFF)";
    }
  }
};

TEST_P(Conventions, VersionExitsZeroNamingProgramAndVersion) {
  const CommandRun r = run("--version", GetParam());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, std::string(GetParam()) + " " + WAVERLEY_VERSION + "\n");
  EXPECT_EQ(r.err, "");
}

TEST_P(Conventions, HelpExitsZeroWithTheUsageOnStdout) {
  const CommandRun r = run("--help", GetParam());
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("--version"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--help"), std::string::npos) << r.out;
}

TEST_P(Conventions, UsageErrorExitsTwoWithTheMessageOnStderr) {
  // CLI11 reports the first thing wrong: the unknown option, or a required option or
  // subcommand that is missing; either way a usage error.
  const CommandRun r = run("--no-such-option", GetParam());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("Run with --help"), std::string::npos) << r.err;
  EXPECT_GT(r.err.size(), std::string("Run with --help").size()) << r.err;
}

INSTANTIATE_TEST_SUITE_P(Programs, Conventions,
                         ::testing::Values("waverley", "waverley-server", "waverley-agent",
                                           "waverley-bench", "waverley-loadtest"),
                         [](const auto& param_info) {
                           std::string name = param_info.param;
                           for (char& c : name) c = c == '-' ? '_' : c;
                           return name;
                         });

}  // namespace
