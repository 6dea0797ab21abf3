// CampaignOptions::cancel: a campaign stops at the next run boundary once the flag is set (the
// server's campaign jobs set it when the server stops), and returns nothing rather than a
// partial campaign.
#include "waverley/campaign/campaign.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

namespace waverley::campaign {
namespace {

std::vector<NamedMission> cancel_test_missions() {
  return {{"close", protocol::read_mission_file(std::string(WAVERLEY_SOURCE_DIR) +
                                                "/examples/missions/waverley-close.geojson")}};
}

CampaignOptions cancel_test_options(const std::atomic<bool>* cancel) {
  CampaignOptions o;
  o.runs = 6;
  o.seed = 7;
  o.threads = 1;  // one run at a time: the flag set after run 1 stops the rest
  o.policies = {Policy::kFixedMargin};
  o.cancel = cancel;
  return o;
}

TEST(CampaignCancel, StopsAtTheNextRunBoundaryAndReturnsNothing) {
  std::atomic<bool> cancel{false};
  std::vector<std::size_t> seen;
  const auto result = run_campaign(cancel_test_missions(), cancel_test_options(&cancel),
                                   [&](std::size_t done, std::size_t total) {
                                     seen.push_back(done);
                                     EXPECT_EQ(total, 6u);
                                     cancel = true;
                                   });
  EXPECT_TRUE(result.empty());
  EXPECT_EQ(seen, std::vector<std::size_t>{1});  // runs 2-6 never flew
}

TEST(CampaignCancel, ASetFlagFliesNothingAndAClearOneEverything) {
  std::atomic<bool> cancel{true};
  std::size_t calls = 0;
  EXPECT_TRUE(run_campaign(cancel_test_missions(), cancel_test_options(&cancel),
                           [&](std::size_t, std::size_t) { ++calls; })
                  .empty());
  EXPECT_EQ(calls, 0u);
  cancel = false;
  CampaignOptions o = cancel_test_options(&cancel);
  o.runs = 2;
  const auto result = run_campaign(cancel_test_missions(), o);
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].runs.size(), 2u);
}

}  // namespace
}  // namespace waverley::campaign
