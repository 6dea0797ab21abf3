// Threshold tuning: the optimiser on toy objectives with known optima (no flights), its
// statuses and option checks, and one small real campaign whose output block a mission takes.
#include "waverley/campaign/tune.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace waverley::campaign {
namespace {

// Reward peaks at (delta_b, delta_p) = (0.8, 0.7); the rate (x + y) / 2 <= 0.5 cuts it off,
// so the answer is the peak's projection onto x + y = 1: (0.55, 0.45), reward 9.875.
TuneEvaluation toy_smooth(const TuneParameters& p) {
  TuneEvaluation e;
  e.mean_reward = 10.0 - std::pow(p.delta_b - 0.8, 2) - std::pow(p.delta_p - 0.7, 2);
  e.stranded_rate = (p.delta_b + p.delta_p) / 2.0;
  return e;
}

std::vector<TuneBound> toy_bounds() {
  return default_bounds({TuneParameter::kDeltaB, TuneParameter::kDeltaP});
}

TuneParameters toy_start() {
  TuneParameters p;
  p.delta_b = 0.2;
  p.delta_p = 0.2;
  return p;
}

TEST(Tune, FindsTheOptimumOnTheConstraintBoundary) {
  TuneOptions o;
  o.max_stranded_rate = 0.5;
  o.max_evaluations = 400;
  o.tolerance = 1e-5;
  const TuneResult r = tune(toy_smooth, toy_start(), toy_bounds(), o);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_EQ(r.status, TuneStatus::kConverged);
  EXPECT_NEAR(r.best->parameters.delta_b, 0.55, 0.01);
  EXPECT_NEAR(r.best->parameters.delta_p, 0.45, 0.01);
  EXPECT_NEAR(r.best->evaluation.mean_reward, 9.875, 1e-3);
  EXPECT_LE(r.best->evaluation.stranded_rate, 0.5);
  EXPECT_TRUE(r.best->feasible);
  // The parameters not tuned stay as they started.
  for (const TuneRecord& h : r.history) {
    EXPECT_EQ(h.parameters.delta_t, -1.0);
    EXPECT_EQ(h.parameters.alpha, 0.05);
  }
  EXPECT_LE(r.history.size(), 400u);
}

// As above, the rate a count over 20 runs: feasible while (x + y) / 2 < 11 / 20.
TEST(Tune, CopesWithAStepConstraint) {
  TuneOptions o;
  o.max_stranded_rate = 0.5;
  o.max_evaluations = 200;
  const TuneResult r = tune(
      [](const TuneParameters& p) {
        TuneEvaluation e = toy_smooth(p);
        e.runs = 20;
        e.stranded_rate = std::floor(20.0 * e.stranded_rate) / 20.0;
        return e;
      },
      toy_start(), toy_bounds(), o);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_LT(r.best->parameters.delta_b + r.best->parameters.delta_p, 1.1);
  EXPECT_LE(r.best->evaluation.stranded_rate, 0.5);
  // At least as good as the smooth constraint's answer less a little (the start has 9.39).
  EXPECT_GT(r.best->evaluation.mean_reward, 9.85);
}

TEST(Tune, SearchesAlphaOnALogScale) {
  TuneOptions o;
  o.max_evaluations = 200;
  o.tolerance = 1e-5;
  TuneParameters start;
  start.alpha = 0.3;
  const TuneResult r = tune(
      [](const TuneParameters& p) {
        TuneEvaluation e;
        e.mean_reward = -std::pow(std::log10(p.alpha) + 2.0, 2);  // peak at alpha 0.01
        return e;
      },
      start, default_bounds({TuneParameter::kAlpha}), o);
  ASSERT_TRUE(r.best.has_value());
  EXPECT_NEAR(r.best->parameters.alpha, 0.01, 0.0005);
  for (const TuneRecord& h : r.history) {
    EXPECT_GE(h.parameters.alpha, 0.001);
    EXPECT_LE(h.parameters.alpha, 0.5);
  }
}

TEST(Tune, ReportsInfeasibleWhenNoPointMeetsTheConstraint) {
  TuneOptions o;
  o.max_stranded_rate = 0.2;
  o.max_evaluations = 25;
  const TuneResult r = tune(
      [](const TuneParameters& p) {
        TuneEvaluation e;
        e.mean_reward = p.delta_b;
        e.stranded_rate = 0.3 + 0.1 * p.delta_p;
        return e;
      },
      toy_start(), toy_bounds(), o);
  EXPECT_EQ(r.status, TuneStatus::kInfeasible);
  EXPECT_FALSE(r.best.has_value());
  ASSERT_FALSE(r.history.empty());
  EXPECT_LE(r.history.size(), 25u);
  for (const TuneRecord& h : r.history) EXPECT_FALSE(h.feasible);
}

TEST(Tune, StopsAtMaxEvaluationsCountingEachPointOnce) {
  TuneOptions o;
  o.max_stranded_rate = 0.5;
  o.max_evaluations = 4;
  int calls = 0;
  int progress_calls = 0;
  const TuneResult r = tune(
      [&](const TuneParameters& p) {
        ++calls;
        return toy_smooth(p);
      },
      toy_start(), toy_bounds(), o,
      [&](const TuneRecord&, int k, int max) {
        ++progress_calls;
        EXPECT_EQ(k, progress_calls);
        EXPECT_EQ(max, 4);
      });
  EXPECT_EQ(r.status, TuneStatus::kMaxEvaluations);
  EXPECT_EQ(calls, 4);  // the objective and the constraint share one evaluation
  EXPECT_EQ(progress_calls, 4);
  ASSERT_EQ(r.history.size(), 4u);
  EXPECT_EQ(r.history.front().parameters.delta_b, 0.2);  // the start first
  ASSERT_TRUE(r.best.has_value());
  for (const TuneRecord& h : r.history) {
    if (h.feasible) {
      EXPECT_LE(h.evaluation.mean_reward, r.best->evaluation.mean_reward);
    }
  }
}

TEST(Tune, PassesTheEvaluationsExceptionOn) {
  int calls = 0;
  TuneOptions o;
  EXPECT_THROW(tune(
                   [&](const TuneParameters& p) {
                     if (++calls == 3) throw Error(ErrorCode::kInfeasible, "no route");
                     return toy_smooth(p);
                   },
                   toy_start(), toy_bounds(), o),
               Error);
  EXPECT_EQ(calls, 3);
}

TEST(Tune, RejectsInvalidOptionsNamingTheField) {
  const auto message = [](const TuneOptions& o) {
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    return why;
  };
  TuneOptions rate_low;
  rate_low.max_stranded_rate = -0.1;
  EXPECT_NE(message(rate_low).find("max_stranded_rate"), std::string::npos);
  TuneOptions rate_high;
  rate_high.max_stranded_rate = 1.5;
  EXPECT_NE(message(rate_high).find("max_stranded_rate"), std::string::npos);
  TuneOptions evaluations;
  evaluations.max_evaluations = 0;
  EXPECT_NE(message(evaluations).find("max_evaluations"), std::string::npos);
  TuneOptions tolerance;
  tolerance.tolerance = 0.0;
  EXPECT_NE(message(tolerance).find("tolerance"), std::string::npos);
  TuneOptions step;
  step.initial_step = 1.5;
  EXPECT_NE(message(step).find("initial_step"), std::string::npos);
  std::string why;
  EXPECT_TRUE(TuneOptions{}.IsValid(&why)) << why;

  try {
    tune(toy_smooth, toy_start(), toy_bounds(), evaluations);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_evaluations"), std::string::npos) << e.what();
  }
}

TEST(Tune, RejectsInvalidBounds) {
  const TuneOptions o;
  EXPECT_THROW(tune(toy_smooth, toy_start(), {}, o), std::invalid_argument);
  EXPECT_THROW(tune(toy_smooth, toy_start(), {{TuneParameter::kDeltaB, 1.0, 0.0, false}}, o),
               std::invalid_argument);
  EXPECT_THROW(tune(toy_smooth, toy_start(),
                    default_bounds({TuneParameter::kDeltaB, TuneParameter::kDeltaB}), o),
               std::invalid_argument);
  EXPECT_THROW(tune(toy_smooth, toy_start(), {{TuneParameter::kAlpha, 0.0, 0.5, true}}, o),
               std::invalid_argument);
}

TEST(Tune, ParsesParameterLists) {
  const std::vector<TuneParameter> all =
      parse_tune_parameters("delta_b,delta_p,delta_t,alpha", "--params");
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[3], TuneParameter::kAlpha);
  try {
    parse_tune_parameters("delta_b,delta_x", "--params");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "--params");
    EXPECT_NE(std::string(e.what()).find("delta_x"), std::string::npos);
  }
  EXPECT_THROW(parse_tune_parameters("alpha,alpha", "--params"), Error);
  EXPECT_THROW(parse_tune_parameters("", "--params"), Error);
}

TEST(Tune, StartsDisabledThresholdsAtAHalfAndSetsTheRiskModeWithAlpha) {
  protocol::PlannerOptions planner;  // delta_t off, risk expected
  const TuneParameters s =
      start_parameters(planner, {TuneParameter::kDeltaB, TuneParameter::kDeltaT});
  EXPECT_EQ(s.delta_b, 0.5);
  EXPECT_EQ(s.delta_t, kDisabledThresholdStart);
  EXPECT_EQ(start_parameters(planner, {TuneParameter::kDeltaB}).delta_t, -1.0);

  std::vector<NamedMission> missions(1);
  TuneParameters p;
  p.delta_p = 0.6;
  p.alpha = 0.02;
  const auto applied =
      apply_parameters(missions, p, {TuneParameter::kDeltaP, TuneParameter::kAlpha});
  EXPECT_EQ(applied[0].mission.planner.delta_p, 0.6);
  EXPECT_EQ(applied[0].mission.planner.risk.alpha, 0.02);
  EXPECT_EQ(applied[0].mission.planner.risk.mode, protocol::RiskMode::kScenarios);
  missions[0].mission.planner.risk.mode = protocol::RiskMode::kGaussian;
  EXPECT_EQ(apply_parameters(missions, p, {TuneParameter::kAlpha})[0].mission.planner.risk.mode,
            protocol::RiskMode::kGaussian);
  // Without alpha the risk model stays the mission's.
  missions[0].mission.planner.risk.mode = protocol::RiskMode::kExpected;
  EXPECT_EQ(apply_parameters(missions, p, {TuneParameter::kDeltaP})[0].mission.planner.risk.mode,
            protocol::RiskMode::kExpected);

  const nlohmann::json block =
      tuned_planner_block(p, {TuneParameter::kDeltaP}, protocol::RiskMode::kScenarios);
  EXPECT_EQ(block.at("planner").size(), 1u);
  EXPECT_EQ(block.at("planner").at("delta_p"), 0.6);
}

// A tiny real campaign: 2 runs of the close mission, 3 evaluations, and the block it writes
// applied to the mission file's JSON parses as the mission's planner settings.
TEST(TuneCampaign, WritesABlockTheMissionParses) {
  const std::string path =
      std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-close.geojson";
  std::vector<NamedMission> missions{{"close", protocol::read_mission_file(path)}};
  const std::vector<TuneParameter> tuned{TuneParameter::kDeltaB, TuneParameter::kAlpha};
  CampaignOptions campaign;
  campaign.runs = 2;
  campaign.seed = 11;
  campaign.threads = 2;
  TuneOptions o;
  o.max_stranded_rate = 1.0;
  o.max_evaluations = 3;
  const TuneResult r =
      tune(campaign_objective(missions, tuned, campaign),
           start_parameters(missions[0].mission.planner, tuned), default_bounds(tuned), o);
  ASSERT_EQ(r.history.size(), 3u);
  for (const TuneRecord& h : r.history) {
    EXPECT_EQ(h.evaluation.runs, 2u);
    EXPECT_GE(h.evaluation.mean_reward, 0.0);
  }
  ASSERT_TRUE(r.best.has_value());
  // The start's delta_b is the mission's 0.5; COBYLA's next points move it.
  EXPECT_EQ(r.history[0].parameters.delta_b, 0.5);
  EXPECT_NE(r.history[1].parameters.delta_b + r.history[1].parameters.alpha,
            r.history[0].parameters.delta_b + r.history[0].parameters.alpha);

  const nlohmann::json block =
      tuned_planner_block(r.best->parameters, tuned, tuned_risk_mode(missions));
  nlohmann::json doc = protocol::read_json_file(path);
  doc["planner"].merge_patch(block.at("planner"));  // as an operator would include it
  const protocol::Mission m = protocol::parse_mission(doc, {});
  EXPECT_EQ(m.planner.delta_b, r.best->parameters.delta_b);
  EXPECT_EQ(m.planner.risk.alpha, r.best->parameters.alpha);
  EXPECT_EQ(m.planner.risk.mode, protocol::RiskMode::kScenarios);
  EXPECT_EQ(m.planner.delta_p, protocol::PlannerOptions{}.delta_p);  // not tuned: untouched
}

}  // namespace
}  // namespace waverley::campaign
