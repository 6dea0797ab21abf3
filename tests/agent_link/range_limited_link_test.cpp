// RangeLimitedLink: out of range nothing reaches the inner link (replans answer kUnreachable at
// once), telemetry is held and handed over in order once back in range, commands wait; through
// the real server and against a recording inner link.
#include "waverley/agent/range_limited_link.hpp"
#include "link_fixture.hpp"

#include <deque>

namespace waverley::agent::testing {
namespace {

// An inner link that records what it is given and answers nothing on its own.
class RecordingLink : public ShoreLink {
 public:
  void start_plan_fetch() override { ++plan_fetches; }
  std::optional<LinkReply> poll_plan() override { return std::nullopt; }
  void start_replan(const nlohmann::json&) override { ++replans; }
  std::optional<LinkReply> poll_replan() override { return std::nullopt; }
  void queue_telemetry(nlohmann::json sample) override { queued.push_back(std::move(sample)); }
  std::size_t telemetry_backlog() const override { return queued.size(); }
  std::vector<nlohmann::json> take_commands() override { return std::exchange(commands, {}); }
  bool flush(double) override { return queued.empty(); }
  void set_position(const Eigen::Vector2d& p) override { last_position = p; }

  int plan_fetches = 0, replans = 0;
  std::vector<nlohmann::json> queued, commands;
  Eigen::Vector2d last_position{0, 0};
};

TEST(RangeLimitedLink, OutOfRangeTouchesNothingAndHandsOverInOrder) {
  RecordingLink inner;
  RangeLimitedLink link(inner, {10.0, 0.0}, 50.0);
  EXPECT_TRUE(link.in_range());  // until the first position
  link.queue_telemetry(sample(1));
  link.set_position({70.0, 0.0});  // 60 m from the station
  EXPECT_FALSE(link.in_range());
  EXPECT_EQ(inner.last_position.x(), 70.0);  // forwarded either way

  link.start_replan({{"request_id", "r"}});
  const auto replan = link.poll_replan();
  ASSERT_TRUE(replan);
  EXPECT_EQ(replan->status, LinkStatus::kUnreachable);
  EXPECT_EQ(replan->error, "out of range");
  EXPECT_FALSE(link.poll_replan());
  link.start_plan_fetch();
  const auto plan = link.poll_plan();
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, LinkStatus::kUnreachable);
  EXPECT_EQ(inner.replans, 0);
  EXPECT_EQ(inner.plan_fetches, 0);

  for (int t = 2; t <= 4; ++t) link.queue_telemetry(sample(t));
  EXPECT_EQ(inner.queued.size(), 1u);
  EXPECT_EQ(link.telemetry_backlog(), 4u);  // both queues
  EXPECT_FALSE(link.flush(0.0));            // the held ones are not done
  inner.commands = {{{"seq", 1}, {"command", "pause"}}};
  EXPECT_TRUE(link.take_commands().empty());

  link.set_position({55.0, 0.0});  // 45 m: back in range
  EXPECT_TRUE(link.in_range());
  link.queue_telemetry(sample(5));
  ASSERT_EQ(inner.queued.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(inner.queued[i]["t"], 1.0 + static_cast<double>(i));
  const auto commands = link.take_commands();
  ASSERT_EQ(commands.size(), 1u);
  EXPECT_EQ(commands[0]["command"], "pause");
  link.start_replan({{"request_id", "r"}});
  EXPECT_EQ(inner.replans, 1);
  EXPECT_FALSE(link.poll_replan());  // the inner link's answer, not a stale local one
}

TEST(RangeLimitedLink, ZeroRangeIsUnlimited) {
  RecordingLink inner;
  RangeLimitedLink link(inner, {0.0, 0.0}, 0.0);
  link.set_position({1e5, 1e5});
  EXPECT_TRUE(link.in_range());
  link.queue_telemetry(sample(1));
  EXPECT_EQ(inner.queued.size(), 1u);
}

using RangeLimitedHttp = LinkFixture;

TEST_F(RangeLimitedHttp, HoldsThenDeliversThroughTheServer) {
  // The replan at the end is a real flight-mode replan from between tasks: seconds under the
  // sanitizers on a loaded machine, more than the fixture's 2 s. This test is about range.
  HttpLinkOptions o = options();
  o.request_timeout_s = 30.0;
  HttpShoreLink http(o);
  RangeLimitedLink link(http, {0.0, 0.0}, 55.0);
  link.set_position({80.0, 0.0});
  const auto start = std::chrono::steady_clock::now();
  link.start_replan(replan_request(1, "far"));
  const auto replan = link.poll_replan();  // at once, no network
  ASSERT_TRUE(replan);
  EXPECT_EQ(replan->status, LinkStatus::kUnreachable);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 0.1);

  for (int t = 0; t < 20; ++t) link.queue_telemetry(sample(t));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(link.telemetry_backlog(), 20u);
  EXPECT_TRUE(stored_samples().empty());
  ASSERT_EQ(post_command({{"command", "return_home"}})->status, 201);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the HTTP link has polled it
  EXPECT_TRUE(link.take_commands().empty());

  link.set_position({30.0, 20.0});
  EXPECT_TRUE(link.flush(10.0));
  EXPECT_EQ(link.telemetry_backlog(), 0u);
  const auto samples = stored_samples();
  ASSERT_EQ(samples.size(), 20u);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i]["t"], static_cast<double>(i));
  }
  std::vector<nlohmann::json> commands;
  ASSERT_TRUE(eventually([&] {
    commands = link.take_commands();
    return !commands.empty();
  }));
  EXPECT_EQ(commands[0]["command"], "return_home");

  link.start_replan(replan_request(1, "near"));
  const auto near = wait_reply([&] { return link.poll_replan(); }, 60.0);
  ASSERT_TRUE(near);
  EXPECT_EQ(near->status, LinkStatus::kOk) << near->error;
}

}  // namespace
}  // namespace waverley::agent::testing
