// HttpShoreLink against the real server over loopback HTTP: plan fetch, replan (and its
// idempotent retry), telemetry delivery, a server outage and restart with nothing lost or
// doubled, operator commands once each, a refused batch, options, and a prompt destructor.
#include "link_fixture.hpp"

#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <set>

namespace waverley::agent::testing {
namespace {

using HttpLink = LinkFixture;

TEST(HttpLinkOptions, IsValidNamesTheField) {
  HttpLinkOptions o;
  o.server_url = "http://127.0.0.1:8080";
  o.token = "t";
  o.mission = "m";
  o.vehicle = "v";
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  const std::vector<std::pair<std::function<void(HttpLinkOptions&)>, std::string>> cases = {
      {[](HttpLinkOptions& x) { x.server_url = "127.0.0.1:8080"; }, "server_url"},
      {[](HttpLinkOptions& x) { x.server_url = "http://h:1/v1"; }, "server_url"},
      {[](HttpLinkOptions& x) { x.token.clear(); }, "token"},
      {[](HttpLinkOptions& x) { x.mission.clear(); }, "mission"},
      {[](HttpLinkOptions& x) { x.vehicle.clear(); }, "vehicle"},
      {[](HttpLinkOptions& x) { x.request_timeout_s = 0; }, "request_timeout_s"},
      {[](HttpLinkOptions& x) { x.telemetry_period_s = -1; }, "telemetry_period_s"},
      {[](HttpLinkOptions& x) { x.command_poll_period_s = std::nan(""); }, "command_poll_period_s"},
      {[](HttpLinkOptions& x) { x.max_batch = 0; }, "max_batch"},
      {[](HttpLinkOptions& x) { x.max_batch = protocol::kMaxTelemetryBatch + 1; }, "max_batch"},
      {[](HttpLinkOptions& x) { x.ca_file = "ca.pem"; }, "ca_file"}};
  for (const auto& [change, field] : cases) {
    HttpLinkOptions bad = o;
    change(bad);
    EXPECT_FALSE(bad.IsValid(&why)) << field;
    EXPECT_EQ(why.rfind(field + ":", 0), 0u) << why;
  }
  HttpLinkOptions bad = o;
  bad.token.clear();
  EXPECT_THROW(HttpShoreLink{bad}, std::invalid_argument);
}

TEST_F(HttpLink, FetchesThePlan) {
  HttpShoreLink link(options());
  EXPECT_FALSE(link.poll_plan());
  link.start_plan_fetch();
  const auto reply = wait_reply([&] { return link.poll_plan(); });
  ASSERT_TRUE(reply);
  ASSERT_EQ(reply->status, LinkStatus::kOk) << reply->error;
  EXPECT_EQ(reply->http_status, 200);
  EXPECT_EQ(reply->body["mission"], mission_);
  EXPECT_EQ(reply->body["plan_version"], 1);
  EXPECT_EQ(reply->body["vehicle"]["id"], "asv-1");
  EXPECT_FALSE(link.poll_plan());  // once
}

TEST_F(HttpLink, ReplanRoundTripAndRetryGetTheSamePlan) {
  HttpShoreLink link(options());
  link.start_replan(replan_request(1, "agent-1"));
  const auto first = wait_reply([&] { return link.poll_replan(); });
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, LinkStatus::kOk) << first->error << " " << first->body.dump();
  EXPECT_EQ(first->body["plan_version"], 2);
  EXPECT_EQ(first->body["replan"]["request_id"], "agent-1");
  EXPECT_FALSE(link.poll_replan());

  // The agent did not see the answer and retries: the same plan version, not a second replan.
  link.start_replan(replan_request(1, "agent-1"));
  const auto retry = wait_reply([&] { return link.poll_replan(); });
  ASSERT_TRUE(retry);
  ASSERT_EQ(retry->status, LinkStatus::kOk) << retry->error;
  EXPECT_EQ(retry->body["plan_version"], 2);
  EXPECT_EQ(retry->body, first->body);

  // A refused request is kRejected with the server's error.
  nlohmann::json bad = replan_request(2, "agent-2");
  bad["surprise"] = 1;
  link.start_replan(bad);
  const auto refused = wait_reply([&] { return link.poll_replan(); });
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, LinkStatus::kRejected);
  EXPECT_EQ(refused->http_status, 400);
  EXPECT_EQ(refused->body["error"]["field"], "/surprise");
  EXPECT_FALSE(refused->error.empty());
}

TEST_F(HttpLink, TelemetryIsDeliveredAndReadable) {
  HttpShoreLink link(options());
  for (int i = 0; i < 25; ++i) link.queue_telemetry(sample(1000.0 + i));
  EXPECT_TRUE(link.flush(10.0));
  EXPECT_EQ(link.telemetry_backlog(), 0u);
  const auto samples = stored_samples();
  ASSERT_EQ(samples.size(), 25u);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i], sample(1000.0 + static_cast<double>(i)));
  }
}

TEST_F(HttpLink, SmallBatchesDrainBackToBack) {
  HttpLinkOptions o = options();
  o.max_batch = 7;
  o.telemetry_period_s = 30;  // only the backlog rule can drain 50 samples in time
  HttpShoreLink link(o);
  for (int i = 0; i < 50; ++i) link.queue_telemetry(sample(i));
  EXPECT_TRUE(link.flush(10.0));
  EXPECT_EQ(stored_samples().size(), 50u);
}

TEST_F(HttpLink, ServerOutageKeepsSamplesThenDeliversEachOnce) {
  HttpShoreLink link(options());
  for (int i = 0; i < 10; ++i) link.queue_telemetry(sample(i));
  ASSERT_TRUE(link.flush(10.0));

  stop_server();
  for (int i = 10; i < 40; ++i) {
    link.queue_telemetry(sample(i));
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // several failed posts
  EXPECT_EQ(link.telemetry_backlog(), 30u);
  EXPECT_FALSE(link.flush(0.2));
  link.start_replan(replan_request(1, "during-outage"));
  const auto unreachable = wait_reply([&] { return link.poll_replan(); });
  ASSERT_TRUE(unreachable);
  EXPECT_EQ(unreachable->status, LinkStatus::kUnreachable);
  EXPECT_EQ(unreachable->http_status, 0);
  EXPECT_FALSE(unreachable->error.empty());

  restart_server();
  EXPECT_TRUE(link.flush(10.0));
  EXPECT_EQ(link.telemetry_backlog(), 0u);
  const auto samples = stored_samples();
  ASSERT_EQ(samples.size(), 40u);
  std::set<double> ts;
  for (const auto& s : samples) ts.insert(s["t"].get<double>());
  EXPECT_EQ(ts.size(), 40u);
  EXPECT_EQ(*ts.begin(), 0.0);
  EXPECT_EQ(*ts.rbegin(), 39.0);
}

TEST_F(HttpLink, UnknownMissionIsRejected) {
  HttpLinkOptions o = options();
  o.mission = "no-such-mission";
  HttpShoreLink link(o);
  link.start_plan_fetch();
  const auto reply = wait_reply([&] { return link.poll_plan(); });
  ASSERT_TRUE(reply);
  EXPECT_EQ(reply->status, LinkStatus::kRejected);
  EXPECT_EQ(reply->http_status, 404);
  EXPECT_EQ(reply->body["error"]["code"], "not_found");
}

// A stand-in server for answers the real one does not give on demand: a 5xx keeps the samples,
// a body that is not JSON keeps the status and says so.
TEST(HttpLinkStub, ServerErrorsKeepSamplesAndNonJsonBodiesKeepTheStatus) {
  httplib::Server stub;
  std::atomic<int> posts{0};
  stub.Post(R"(/v1/missions/m/vehicles/v/telemetry)", [&](const httplib::Request&,
                                                          httplib::Response& res) {
    ++posts;
    res.status = 503;
    res.set_content(R"({"error": {"code": "draining", "message": "later"}})", "application/json");
  });
  stub.Get(R"(/v1/missions/m/vehicles/v/plan)",
           [](const httplib::Request&, httplib::Response& res) {
             res.status = 200;
             res.set_content("<html>captive portal</html>", "text/html");
           });
  const int port = stub.bind_to_any_port("127.0.0.1");
  std::thread serving([&] { stub.listen_after_bind(); });
  {
    HttpLinkOptions o;
    o.server_url = "http://127.0.0.1:" + std::to_string(port);
    o.token = "t";
    o.mission = "m";
    o.vehicle = "v";
    o.telemetry_period_s = 0.02;
    o.command_poll_period_s = 10;
    HttpShoreLink link(o);
    link.queue_telemetry(sample(1));
    link.queue_telemetry(sample(2));
    EXPECT_TRUE(eventually([&] { return posts >= 3; }));
    EXPECT_EQ(link.telemetry_backlog(), 2u);
    EXPECT_FALSE(link.flush(0.1));

    link.start_plan_fetch();
    const auto reply = wait_reply([&] { return link.poll_plan(); });
    ASSERT_TRUE(reply);
    EXPECT_EQ(reply->status, LinkStatus::kOk);
    EXPECT_EQ(reply->http_status, 200);
    EXPECT_TRUE(reply->body.is_null());
    EXPECT_NE(reply->error.find("not JSON"), std::string::npos) << reply->error;
  }
  stub.stop();
  serving.join();
}

TEST_F(HttpLink, ARefusedBatchIsDroppedAndLaterSamplesStillArrive) {
  std::vector<std::string> notes;
  std::mutex notes_mutex;
  HttpLinkOptions o = options();
  o.max_batch = 1;
  o.log = [&](const std::string& line) {
    std::lock_guard lock(notes_mutex);
    notes.push_back(line);
  };
  HttpShoreLink link(o);
  link.queue_telemetry(sample(1));
  nlohmann::json bad = sample(2);
  bad["psi_rad"] = 0.5;  // refused by the server (400)
  link.queue_telemetry(bad);
  link.queue_telemetry(sample(3));
  EXPECT_TRUE(link.flush(10.0));
  EXPECT_EQ(link.rejected_samples(), 1u);
  const auto samples = stored_samples();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0]["t"], 1.0);
  EXPECT_EQ(samples[1]["t"], 3.0);
  std::lock_guard lock(notes_mutex);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("psi_rad"), std::string::npos) << notes[0];
}

TEST_F(HttpLink, OperatorCommandsArriveOnceEach) {
  HttpShoreLink link(options());
  ASSERT_EQ(post_command({{"command", "pause"}})->status, 201);
  ASSERT_EQ(post_command({{"command", "goto"}, {"x", 20.0}, {"y", 10.0}})->status, 201);
  ASSERT_EQ(post_command({{"command", "resume"}})->status, 201);
  std::vector<nlohmann::json> got;
  ASSERT_TRUE(eventually([&] {
    for (auto& c : link.take_commands()) got.push_back(std::move(c));
    return got.size() >= 3;
  }));
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0]["seq"], 1);
  EXPECT_EQ(got[0]["command"], "pause");
  EXPECT_EQ(got[1]["command"], "goto");
  EXPECT_DOUBLE_EQ(got[1]["x"].get<double>(), 20.0);
  EXPECT_TRUE(got[1].contains("lat"));
  EXPECT_EQ(got[2]["seq"], 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // several more polls
  EXPECT_TRUE(link.take_commands().empty());

  ASSERT_EQ(post_command({{"command", "return_home"}})->status, 201);
  std::vector<nlohmann::json> later;
  ASSERT_TRUE(eventually([&] {
    later = link.take_commands();
    return !later.empty();
  }));
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0]["seq"], 4);
  EXPECT_EQ(later[0]["command"], "return_home");
}

TEST_F(HttpLink, DestructorReturnsPromptlyWithTheServerDown) {
  stop_server();
  HttpLinkOptions o = options();
  o.request_timeout_s = 5.0;
  auto link = std::make_unique<HttpShoreLink>(o);
  for (int i = 0; i < 100; ++i) link->queue_telemetry(sample(i));
  link->start_replan(replan_request(1, "never-answered"));
  link->start_plan_fetch();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const auto start = std::chrono::steady_clock::now();
  link.reset();
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(took, 2.0);
}

// A server that accepts connections (the kernel's backlog does) and never answers: a request is in
// flight, blocked on its read, when the link is destroyed, and is cut rather than waited out.
TEST(HttpLinkHung, DestructorCutsARequestInFlight) {
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(listener, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(listen(listener, 16), 0);
  socklen_t len = sizeof addr;
  ASSERT_EQ(getsockname(listener, reinterpret_cast<sockaddr*>(&addr), &len), 0);
  HttpLinkOptions o;
  o.server_url = "http://127.0.0.1:" + std::to_string(ntohs(addr.sin_port));
  o.token = "t";
  o.mission = "m";
  o.vehicle = "v";
  o.request_timeout_s = 30.0;
  auto link = std::make_unique<HttpShoreLink>(o);
  link->start_plan_fetch();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // connected, waiting to read
  const auto start = std::chrono::steady_clock::now();
  link.reset();
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  close(listener);
}

}  // namespace
}  // namespace waverley::agent::testing
