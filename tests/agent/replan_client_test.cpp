// The replan client against a scripted link: the request on the wire, the back-off, the timeout
// and a refusal (both: go home), a retry with the same request id.
#include "waverley/agent/replan_client.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <set>
#include <vector>

namespace waverley::agent {
namespace {

// Answers each replan attempt with the next scripted reply (none left: no answer yet).
class ScriptedLink : public ShoreLink {
 public:
  void start_plan_fetch() override {}
  std::optional<LinkReply> poll_plan() override { return std::nullopt; }
  void start_replan(const nlohmann::json& request) override { sent.push_back(request); }
  std::optional<LinkReply> poll_replan() override {
    if (replies.empty()) return std::nullopt;
    LinkReply r = replies.front();
    replies.pop_front();
    return r;
  }
  void queue_telemetry(nlohmann::json) override {}
  std::size_t telemetry_backlog() const override { return 0; }
  std::vector<nlohmann::json> take_commands() override { return {}; }
  bool flush(double) override { return true; }

  std::vector<nlohmann::json> sent;
  std::deque<LinkReply> replies;
};

LinkReply scripted_reply(LinkStatus status, int http_status = 0) {
  LinkReply r;
  r.status = status;
  r.http_status = http_status;
  r.error = "scripted";
  return r;
}

protocol::ReplanRequest sample_request() {
  protocol::ReplanRequest r;
  r.plan_version = 3;
  r.completed = {"T1"};
  r.skipped = {"T2"};
  r.task_energies_j = {{"T1", 1234.5}};
  r.location_local = {12.0, -7.5};
  r.energy_consumed_j = 5000.0;
  return r;
}

ReplanClientOptions client_options() { return {100.0, 1.0, 4.0}; }

TEST(ReplanClient, SendsTheTypedRequestWithANewIdEachTime) {
  ScriptedLink link;
  ReplanClient client(link, client_options(), "abc");
  client.request("asv1", sample_request(), 10.0);
  client.request("asv1", sample_request(), 20.0);
  ASSERT_EQ(link.sent.size(), 2u);
  const nlohmann::json& j = link.sent[0];
  EXPECT_EQ(j["request_id"], "asv1-abc-1");
  EXPECT_EQ(link.sent[1]["request_id"], "asv1-abc-2");
  EXPECT_EQ(j["plan_version"], 3);
  EXPECT_EQ(j["completed"], nlohmann::json({"T1"}));
  EXPECT_EQ(j["skipped"], nlohmann::json({"T2"}));
  EXPECT_EQ(j["task_energies"], nlohmann::json({{"T1", 1234.5}}));
  EXPECT_EQ(j["location"], nlohmann::json({{"x", 12.0}, {"y", -7.5}}));
  EXPECT_EQ(j["energy_consumed_j"], 5000.0);
  std::set<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.insert(key);
  EXPECT_EQ(keys, (std::set<std::string>{"request_id", "plan_version", "completed", "skipped",
                                         "task_energies", "location", "energy_consumed_j"}));
  EXPECT_EQ(client.asked_s(), 20.0);
}

TEST(ReplanClient, BackOffDoublesUpToTheMax) {
  ScriptedLink link;
  ReplanClient client(link, client_options(), "abc");
  client.request("asv1", sample_request(), 0.0);
  std::vector<double> delays;
  double t = 0.0;
  for (int attempt = 0; attempt < 5; ++attempt) {
    link.replies.push_back(scripted_reply(LinkStatus::kUnreachable));
    const ReplanPoll p = client.poll(t);
    ASSERT_EQ(p.kind, ReplanPoll::Kind::kUnanswered);
    EXPECT_EQ(p.fields["status"], "unreachable");
    delays.push_back(p.fields["retry_in_s"].get<double>());
    // Not due before the delay; due at it.
    EXPECT_EQ(client.poll(t + delays.back() - 0.05).kind, ReplanPoll::Kind::kWaiting);
    t += delays.back();
    EXPECT_EQ(client.poll(t).kind, ReplanPoll::Kind::kRetry);
  }
  EXPECT_EQ(delays, (std::vector<double>{1.0, 2.0, 4.0, 4.0, 4.0}));
  EXPECT_EQ(link.sent.size(), 6u);  // the request and five retries
}

TEST(ReplanClient, RetrySendsTheSameRequestId) {
  ScriptedLink link;
  ReplanClient client(link, client_options(), "abc");
  client.request("asv1", sample_request(), 0.0);
  link.replies.push_back(scripted_reply(LinkStatus::kServerError, 503));
  EXPECT_EQ(client.poll(0.0).kind, ReplanPoll::Kind::kUnanswered);
  const ReplanPoll retry = client.poll(1.0);
  ASSERT_EQ(retry.kind, ReplanPoll::Kind::kRetry);
  EXPECT_EQ(retry.fields["request_id"], "asv1-abc-1");
  ASSERT_EQ(link.sent.size(), 2u);
  EXPECT_EQ(link.sent[1], link.sent[0]);  // the whole request, not only its id
}

TEST(ReplanClient, NoAnswerPastTheTimeoutGoesHome) {
  ScriptedLink link;
  ReplanClient client(link, {10.0, 1.0, 8.0}, "abc");
  client.request("asv1", sample_request(), 5.0);
  link.replies.push_back(scripted_reply(LinkStatus::kUnreachable));
  EXPECT_EQ(client.poll(6.0).kind, ReplanPoll::Kind::kUnanswered);
  // The link never answers again: retries until the timeout, then gives up.
  ReplanPoll p;
  double t = 6.0;
  for (; t < 30.0; t += 0.5) {
    p = client.poll(t);
    if (p.kind == ReplanPoll::Kind::kFailed) break;
    if (p.kind == ReplanPoll::Kind::kRetry)
      link.replies.push_back(scripted_reply(LinkStatus::kUnreachable));
  }
  ASSERT_EQ(p.kind, ReplanPoll::Kind::kFailed);
  EXPECT_GT(t - 5.0, 10.0);
  EXPECT_EQ(p.home_reason, "shore unreachable");
  EXPECT_EQ(p.fields["reason"], "no answer within the timeout");
}

TEST(ReplanClient, RefusalGoesHomeAtOnce) {
  ScriptedLink link;
  ReplanClient client(link, client_options(), "abc");
  client.request("asv1", sample_request(), 0.0);
  link.replies.push_back(scripted_reply(LinkStatus::kRejected, 409));
  const ReplanPoll p = client.poll(0.1);
  ASSERT_EQ(p.kind, ReplanPoll::Kind::kFailed);
  EXPECT_EQ(p.home_reason, "replan refused");
  EXPECT_EQ(p.fields["reason"], "refused by the shore");
  EXPECT_EQ(p.fields["http_status"], 409);
  EXPECT_EQ(p.fields["error"], "scripted");
  EXPECT_EQ(link.sent.size(), 1u);  // no retry
}

TEST(ReplanClient, AnAnswerIsThePlan) {
  ScriptedLink link;
  ReplanClient client(link, client_options(), "abc");
  client.request("asv1", sample_request(), 0.0);
  EXPECT_EQ(client.poll(0.05).kind, ReplanPoll::Kind::kWaiting);
  LinkReply ok = scripted_reply(LinkStatus::kOk, 200);
  ok.body = {{"plan_version", 4}};
  link.replies.push_back(ok);
  const ReplanPoll p = client.poll(0.1);
  ASSERT_EQ(p.kind, ReplanPoll::Kind::kPlan);
  EXPECT_EQ(p.plan["plan_version"], 4);
}

TEST(ReplanClient, RequestPrefixesAreRandomHex) {
  const std::string a = random_request_prefix();
  const std::string b = random_request_prefix();
  EXPECT_EQ(a.size(), 16u);
  EXPECT_EQ(a.find_first_not_of("0123456789abcdef"), std::string::npos);
  EXPECT_NE(a, b);
}

}  // namespace
}  // namespace waverley::agent
