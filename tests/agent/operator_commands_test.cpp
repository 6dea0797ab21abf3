// Reading operator commands: what each does in which activity, and the event that reports it.
#include "waverley/agent/operator_commands.hpp"

#include <gtest/gtest.h>

namespace waverley::agent {
namespace {

protocol::ReceivedCommand received(const nlohmann::json& stored) {
  return protocol::read_command(stored);
}

TEST(CommandDecision, AnUnknownCommandIsIgnoredWithAnEvent) {
  const CommandDecision d =
      decide_command(received({{"seq", 7}, {"command", "dance"}}), Activity::kTransit);
  EXPECT_FALSE(d.apply);
  EXPECT_EQ(d.event,
            nlohmann::json({{"command", "dance"}, {"seq", 7}, {"ignored", "unknown command"}}));
}

TEST(CommandDecision, PauseAndGotoWaitForAReplan) {
  for (const char* name : {"pause", "goto"}) {
    const CommandDecision d =
        decide_command(received({{"seq", 1}, {"command", name}}), Activity::kHoldingForReplan);
    EXPECT_FALSE(d.apply) << name;
    EXPECT_EQ(d.event["ignored"], "holding for a replan") << name;
  }
  const CommandDecision d =
      decide_command(received({{"seq", 1}, {"command", "pause"}}), Activity::kHoldingTask);
  ASSERT_TRUE(d.apply);
  EXPECT_EQ(d.apply->kind, protocol::CommandKind::kPause);
  EXPECT_FALSE(d.event.contains("ignored"));
}

TEST(CommandDecision, GotoCarriesItsTargetIntoTheEvent) {
  const CommandDecision d = decide_command(received({{"seq", 2},
                                                     {"command", "goto"},
                                                     {"x", 10.0},
                                                     {"y", -4.0},
                                                     {"hold_s", -3.0},
                                                     {"lat", 1.0},
                                                     {"lon", 2.0}}),
                                           Activity::kReturningHome);
  ASSERT_TRUE(d.apply);
  EXPECT_EQ(d.apply->kind, protocol::CommandKind::kGoto);
  EXPECT_EQ(d.apply->target_local.east_m, 10.0);
  EXPECT_EQ(d.apply->target_local.north_m, -4.0);
  EXPECT_EQ(d.apply->hold_s, 0.0);  // a negative hold is none
  EXPECT_EQ(d.event, nlohmann::json({{"command", "goto"}, {"seq", 2}, {"x", 10.0}, {"y", -4.0}}));
}

TEST(CommandDecision, ResumeOnlyFromPausedOrGoto) {
  const nlohmann::json resume = {{"seq", 3}, {"command", "resume"}};
  for (Activity a : {Activity::kPaused, Activity::kGoto}) {
    EXPECT_TRUE(decide_command(received(resume), a).apply) << to_string(a);
  }
  for (Activity a : {Activity::kTransit, Activity::kHoldingTask, Activity::kHoldingForReplan,
                     Activity::kReturningHome}) {
    const CommandDecision d = decide_command(received(resume), a);
    EXPECT_FALSE(d.apply) << to_string(a);
    EXPECT_EQ(d.event["ignored"], "not paused") << to_string(a);
  }
}

TEST(CommandDecision, ReturnHomeAppliesWhateverTheActivity) {
  for (Activity a : {Activity::kTransit, Activity::kHoldingTask, Activity::kHoldingForReplan,
                     Activity::kReturningHome, Activity::kPaused, Activity::kGoto}) {
    const CommandDecision d = decide_command(received({{"seq", 4}, {"command", "return_home"}}), a);
    ASSERT_TRUE(d.apply) << to_string(a);
    EXPECT_EQ(d.apply->kind, protocol::CommandKind::kReturnHome);
    EXPECT_EQ(d.event, nlohmann::json({{"command", "return_home"}, {"seq", 4}}));
  }
}

}  // namespace
}  // namespace waverley::agent
