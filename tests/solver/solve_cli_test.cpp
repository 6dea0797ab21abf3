// `waverley solve` end to end: one JSON object on success; on bad input exit code 2, nothing on
// stdout and a message naming the field or line. Skipped when the binary is not built.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

class SolveCli : public ::testing::Test {
 protected:
  void SetUp() override {
    binary_ = fs::path(WAVERLEY_BIN_DIR) / "waverley";
    if (!fs::exists(binary_)) GTEST_SKIP() << "waverley binary not built: " << binary_;
    dir_ =
        fs::temp_directory_path() /
        ("waverley_solve_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  CliRun Solve(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd =
        binary_.string() + " solve " + args + " > " + out.string() + " 2> " + err.string();
    CliRun r;
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    auto slurp = [](const fs::path& p) {
      std::ifstream in(p);
      std::stringstream s;
      s << in.rdbuf();
      return s.str();
    };
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  fs::path binary_, dir_;
};

TEST_F(SolveCli, ChaoInstancePrintsOneJsonObject) {
  const std::string chao = std::string(WAVERLEY_SHARED_DIR) + "/benchmarks/top/chao/p2.2.f.txt";
  const CliRun r = Solve(chao + " --time-limit 0.5 --seed 3 --threads 1");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.size(), 4u);
  EXPECT_TRUE(j["reward"].is_number_integer());
  ASSERT_EQ(j["routes"].size(), 2u);
  for (const auto& route : j["routes"]) {
    ASSERT_GE(route.size(), 2u);
    EXPECT_EQ(route.front(), 0);
    EXPECT_EQ(route.back(), 20);
  }
  EXPECT_TRUE(j["seconds"].is_number());
  EXPECT_TRUE(j["status"].is_string());
}

TEST_F(SolveCli, UnreachableEndGivesEmptyRoutes) {
  const std::string chao = std::string(WAVERLEY_SHARED_DIR) + "/benchmarks/top/chao/p6.4.a.txt";
  const CliRun r = Solve(chao);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reward"], 0);
  EXPECT_EQ(j["routes"], nlohmann::json::parse("[[], [], [], []]"));
}

TEST_F(SolveCli, MatrixJson) {
  const std::string f = Write("m.json", R"({"start": 0, "end": 0, "rewards": [0, 5, 7, 1],
    "budgets": [10, 4], "cost": [[0, 2, 3, 9], [2, 0, 2, 9], [3, 2, 0, 9], [9, 9, 9, 0]]})");
  const CliRun r = Solve(f + " --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["reward"], 12);
  EXPECT_EQ(j["status"], "optimal");
  // 1 and 2 (reward 12) fit only the larger budget; node 3 is too far for anyone.
  EXPECT_EQ(j["routes"][0].size(), 4u);
}

TEST_F(SolveCli, BadInputExitsTwoWithoutPartialOutput) {
  struct Case {
    std::string name, text, needle;
  };
  const Case cases[] = {
      {"a.txt", "n 3\nm 1\ntmax 4\n0 0 0\n1 1\n2 2 0\n", "line 5"},
      {"b.txt", "n 3\nm 1\n", "tmax"},
      {"c.json", "{\"start\": 0", "JSON"},
      {"d.json", R"({"start": 0, "end": 0, "rewards": [0, 1], "budgets": [-1],
                     "cost": [[0, 1], [1, 0]]})",
       "/budgets/0"},
      {"e.json", R"({"start": 0, "end": 0, "rewards": [0, 1], "budgets": [3],
                     "cost": [[0, 1], [1]]})",
       "/cost/1"},
      {"f.json", R"({"start": 5, "end": 0, "rewards": [0, 1], "budgets": [3],
                     "cost": [[0, 1], [1, 0]]})",
       "/start"},
      {"g.json", R"({"start": 0, "end": 0, "rewards": [0, "x"], "budgets": [3],
                     "cost": [[0, 1], [1, 0]]})",
       "/rewards/1"},
      {"h.json", R"({"start": 0, "end": 0, "rewards": [0, 1], "cost": [[0, 1], [1, 0]]})",
       "/budgets"},
      {"i.json", R"({"start": 0, "end": 0, "rewards": [0, 1], "budgets": [3],
                     "cost": [[0, -1], [1, 0]]})",
       "/cost/0/1"},
  };
  for (const auto& c : cases) {
    const CliRun r = Solve(Write(c.name, c.text));
    EXPECT_EQ(r.code, 2) << c.name << ": " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.name << ": " << r.out;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.name << ": " << r.err;
  }
  const CliRun missing = Solve((dir_ / "nope.txt").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(missing.out.empty());
}

}  // namespace
