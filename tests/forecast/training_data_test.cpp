// Logs read back by column, thinned to the model's step, and cut into training pairs.
#include "waverley/forecast/training_data.hpp"
#include "../support/temp_dir.hpp"
#include "waverley/forecast/log_table.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace waverley::forecast {
namespace {

// A log in agent_log.cpp's columns: `rows` rows every `period` s; P = 100 + t, duty_0 = t / 100,
// u = t; transit except for rows [hold_from, hold_to), which hold a task.
// With `wind`: wind_x, wind_y = (2, 0) m/s, empty in the first row (before the anemometer's
// first sample).
std::string write_log(const testing::TempDir& dir, int rows, double period, int hold_from = -1,
                      int hold_to = -1, bool wind = false) {
  std::filesystem::create_directories(dir.path());
  const std::string path = (dir.path() / "timeseries.csv").string();
  std::ofstream out(path);
  out << "t,x,y,psi,u,v,r,tau_x,tau_y,tau_n,duty_0,duty_1,V,I,P,E,S_b,S_p,S_t,"
      << (wind ? "wind_x,wind_y," : "") << "mode,task\n";
  for (int i = 0; i < rows; ++i) {
    const double t = i * period;
    const bool holding = i >= hold_from && i < hold_to;
    out << t << ",0,0," << 0.1 * i << ',' << t << ",0,0,10,0,0," << t / 100 << ",0,12,1," << 100 + t
        << ",0,1,1,,";
    if (wind) out << (i == 0 ? ",," : "2,0,");
    out << (holding ? "holding_task" : "transit") << ",\"a, b\"\n";
  }
  return path;
}

TEST(LogTable, ReadsColumnsByName) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 5, 0.1));
  EXPECT_EQ(log.rows(), 5u);
  EXPECT_DOUBLE_EQ(log.column("P")[3], 100.3);
  EXPECT_TRUE(std::isnan(log.column("S_t")[0]));  // an empty field
  EXPECT_EQ(log.text("task")[0], "a, b");         // quoted, with its comma
  EXPECT_EQ(log.names_with_prefix("duty_"), (std::vector<std::string>{"duty_0", "duty_1"}));
  try {
    log.column("wind_speed");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kMissingField);
    EXPECT_NE(std::string(e.what()).find("wind_speed"), std::string::npos);
  }
}

TEST(LogTable, NamesTheLineOfABadNumber) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir.path());
  const std::string path = (dir.path() / "bad.csv").string();
  std::ofstream(path) << "t,P,mode\n0,1,transit\n0.1,x1,transit\n";
  try {
    LogTable::read(path);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("P"), std::string::npos);
  }
  EXPECT_THROW(LogTable::read((dir.path() / "absent.csv").string()), Error);
}

TEST(TrainingData, ThinsAFasterLogToTheStep) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 21, 0.05));  // 20 Hz for 1 s
  const std::vector<std::size_t> rows = rows_at_step(log, 0.1);
  ASSERT_EQ(rows.size(), 11u);
  for (std::size_t k = 0; k < rows.size(); ++k) EXPECT_EQ(rows[k], 2 * k);
}

TEST(TrainingData, RefusesALogCoarserThanTheStep) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 5, 0.5));
  EXPECT_THROW(rows_at_step(log, 0.1), Error);
}

TEST(TrainingData, PowerPairsSeeTheNextDuty) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 11, 0.1));
  const TrainingPairs pairs = power_pairs(log, 0.1);
  EXPECT_EQ(pairs.inputs, (std::vector<std::string>{"P", "duty_0_next", "duty_1_next"}));
  ASSERT_EQ(pairs.sequences.size(), 1u);
  const Sequence& s = pairs.sequences[0];
  ASSERT_EQ(s.steps(), 10);
  EXPECT_DOUBLE_EQ(s.inputs(0, 4), 100.4);   // P_k
  EXPECT_DOUBLE_EQ(s.inputs(1, 4), 0.005);   // d_{k+1}
  EXPECT_DOUBLE_EQ(s.targets(0, 4), 100.5);  // P_{k+1}
}

TEST(TrainingData, MotionPairsAreCutAtEachHold) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 30, 0.1, 10, 15));
  const TrainingPairs pairs = motion_pairs(log, 0.1);
  EXPECT_EQ(pairs.outputs, (std::vector<std::string>{"u_next", "v_next", "r_next"}));
  ASSERT_EQ(pairs.sequences.size(), 2u);  // rows 0-9 and 15-29
  EXPECT_EQ(pairs.sequences[0].steps(), 9);
  EXPECT_EQ(pairs.sequences[1].steps(), 14);
  const Sequence& s = pairs.sequences[1];
  EXPECT_DOUBLE_EQ(s.inputs(0, 0), 1.5);            // u at row 15
  EXPECT_DOUBLE_EQ(s.targets(0, 0), 1.6);           // u at row 16
  EXPECT_DOUBLE_EQ(s.inputs(3, 0), std::sin(1.5));  // sin psi
  EXPECT_DOUBLE_EQ(s.inputs(4, 0), std::cos(1.5));  // cos psi
  EXPECT_DOUBLE_EQ(s.inputs(5, 0), 10.0);           // tau_x
}

// hybrid-wind: the wind enters in the body frame (the air's velocity rotated by -psi), from the
// first row that has it; a log without wind columns is refused.
TEST(TrainingData, MotionPairsWithWindSeeItInTheBodyFrame) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 30, 0.1, -1, -1, true));
  const TrainingPairs pairs = motion_pairs(log, 0.1, true);
  EXPECT_EQ(pairs.inputs, motion_inputs(true));
  EXPECT_EQ(pairs.inputs.size(), 10u);
  ASSERT_EQ(pairs.sequences.size(), 1u);
  const Sequence& s = pairs.sequences[0];
  EXPECT_EQ(s.steps(), 28);                                // rows 1-29: row 0 has no wind yet
  const double psi = 0.1 * 5;                              // row 5 is column 4
  EXPECT_DOUBLE_EQ(s.inputs(8, 4), 2.0 * std::cos(psi));   // wind_u
  EXPECT_DOUBLE_EQ(s.inputs(9, 4), -2.0 * std::sin(psi));  // wind_v
  EXPECT_DOUBLE_EQ(s.inputs(5, 4), 10.0);                  // tau_x where it was

  testing::TempDir calm;
  const LogTable no_wind = LogTable::read(write_log(calm, 30, 0.1));
  try {
    motion_pairs(no_wind, 0.1, true);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("wind_x"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "--logs");
  }
}

// residual: what the physics leaves of the measured power, with the next duties.
TEST(TrainingData, PowerResidualPairsLeaveWhatThePhysicsDoesNotExplain) {
  testing::TempDir dir;
  const LogTable log = LogTable::read(write_log(dir, 11, 0.1));
  PhysicsPower physics;
  physics.hotel_w = 20.0;
  physics.curve_power_w = [](const Eigen::VectorXd& duty) { return 1000.0 * duty(0); };
  const TrainingPairs pairs = power_residual_pairs(log, 0.1, physics);
  EXPECT_EQ(pairs.inputs, (std::vector<std::string>{"P_residual", "duty_0_next", "duty_1_next"}));
  EXPECT_EQ(pairs.outputs, power_residual_outputs());
  ASSERT_EQ(pairs.sequences.size(), 1u);
  const Sequence& s = pairs.sequences[0];
  ASSERT_EQ(s.steps(), 10);
  // Row 4: P = 100.4, duty_0 = 0.004: 100.4 - 20 - 4; row 5: 100.5 - 20 - 5 (the curves' 4 W
  // and 5 W below the 80 W the thrusters were seen to draw: not held).
  EXPECT_NEAR(s.inputs(0, 4), 76.4, 1e-9);
  EXPECT_DOUBLE_EQ(s.inputs(1, 4), 0.005);
  EXPECT_NEAR(s.targets(0, 4), 75.5, 1e-9);

  // Curves that ask more than the thrusters were ever seen to draw are held to that (the
  // physics forecaster's power limit): row 4 asks 400 W, the most seen is 100.4 - 20.
  physics.curve_power_w = [](const Eigen::VectorXd& duty) { return 1e5 * duty(0); };
  const TrainingPairs held = power_residual_pairs(log, 0.1, physics);
  EXPECT_NEAR(held.sequences[0].inputs(0, 4), 0.0, 1e-9);
}

}  // namespace
}  // namespace waverley::forecast
