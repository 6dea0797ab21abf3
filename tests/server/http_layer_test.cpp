// The HTTP layer under idle, slow, half-open and streaming clients (issue 11): none of them may
// stop health checks, plan reads or replans from being answered, and each limit answers with
// the one error shape.
#include "raw_http.hpp"
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace waverley::server::testing {
namespace {

using std::chrono::milliseconds;

void expect_healthy(const TestServer& server) {
  auto r = server.client().Get("/healthz");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 200);
}

std::string error_code(const std::string& answer) {
  const auto j = nlohmann::json::parse(answer_body(answer), nullptr, false);
  return j.is_object() && j.contains("error") ? j["error"].value("code", "") : "";
}

std::vector<std::unique_ptr<RawConnection>> open_connections(int port, int count) {
  std::vector<std::unique_ptr<RawConnection>> out;
  for (int i = 0; i < count; ++i) out.push_back(std::make_unique<RawConnection>(port));
  return out;
}

TEST(HttpLayer, IdleAndSlowConnectionsDoNotTakeTheWorkers) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http_threads = 2; });
  auto idle = open_connections(server.port(), 100);
  auto slow = open_connections(server.port(), 30);
  for (auto& c : slow) c->send("GET /healthz HTTP/1.1\r\nHost: a\r\nX-Slow: ");
  for (auto& c : idle) ASSERT_TRUE(c->connected());
  // 130 connections on 2 workers: each answer below still comes (no timing asserted).
  expect_healthy(server);
  auto created =
      post(*std::make_unique<httplib::Client>(server.client()), "/v1/missions", medium_mission());
  ASSERT_TRUE(created);
  EXPECT_EQ(created->status, 201);
  expect_healthy(server);
}

TEST(HttpLayer, AHeadSentByteByByteGetsATimeoutAnswer) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.head_timeout = milliseconds(300); });
  RawConnection c(server.port());
  // Each byte would reset a per-byte timeout; the whole-head deadline still ends it.
  for (const char ch : std::string("GET /healthz HTTP/1.1\r\nX-Slow: abc")) {
    c.send(std::string(1, ch));
    std::this_thread::sleep_for(milliseconds(20));
  }
  const std::string answer = c.read_answer();
  EXPECT_EQ(answer_status(answer), 408) << answer;
  EXPECT_EQ(error_code(answer), "timeout");
  EXPECT_TRUE(c.closed_within(std::chrono::seconds(5)));
}

TEST(HttpLayer, ABodyThatStopsGetsATimeoutAnswer) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.body_timeout = milliseconds(300); });
  RawConnection c(server.port());
  c.send(
      "POST /v1/missions HTTP/1.1\r\nContent-Type: application/json\r\nContent-Length: 100\r\n"
      "\r\n{\"version\":");
  const std::string answer = c.read_answer();
  EXPECT_EQ(answer_status(answer), 408) << answer;
  EXPECT_EQ(error_code(answer), "timeout");
}

TEST(HttpLayer, AnIdleConnectionIsClosed) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.idle_timeout = milliseconds(200); });
  RawConnection c(server.port());
  EXPECT_TRUE(c.closed_within(std::chrono::seconds(5)));
  expect_healthy(server);
}

TEST(HttpLayer, OneClientPastItsConnectionCapGets429WithRetryAfter) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.max_connections_per_client = 4; });
  auto held = open_connections(server.port(), 4);
  RawConnection extra(server.port());
  extra.send("GET /healthz HTTP/1.1\r\n\r\n");
  const std::string answer = extra.read_answer();
  EXPECT_EQ(answer_status(answer), 429) << answer;
  EXPECT_EQ(error_code(answer), "rate_limited");
  EXPECT_NE(answer.find("Retry-After: "), std::string::npos) << answer;
  held.clear();  // freed: the client may connect again
  for (int i = 0; i < 100; ++i) {
    RawConnection again(server.port());
    again.send("GET /healthz HTTP/1.1\r\n\r\n");
    if (answer_status(again.read_answer()) == 200) return;
    std::this_thread::sleep_for(milliseconds(20));
  }
  ADD_FAILURE() << "connections were never freed";
}

TEST(HttpLayer, ConcurrentLargeBodiesBeyondTheBudgetGet503WithRetryAfter) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) {
    c.http.max_body_bytes = 1u << 20;
    c.http.body_budget_bytes = (1u << 20) + 1000;
  });
  const std::string head =
      "POST /v1/missions HTTP/1.1\r\nContent-Type: application/json\r\n"
      "Content-Length: 1000000\r\n\r\n";
  RawConnection first(server.port());
  first.send(head + "[");  // its body is announced, and held while it arrives
  std::this_thread::sleep_for(milliseconds(100));
  RawConnection second(server.port());
  second.send(head);
  const std::string answer = second.read_answer();
  EXPECT_EQ(answer_status(answer), 503) << answer;
  EXPECT_EQ(error_code(answer), "queue_full");
  EXPECT_NE(answer.find("Retry-After: "), std::string::npos) << answer;
  expect_healthy(server);  // small requests still pass
}

TEST(HttpLayer, EventStreamsDoNotTakeTheWorkers) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http_threads = 2; });
  auto cli = server.client();
  auto created = post(cli, "/v1/missions", medium_mission());
  ASSERT_TRUE(created);
  const std::string id = body_json(created)["id"];
  auto streams = open_connections(server.port(), 12);
  for (auto& s : streams) {
    s->send("GET /v1/missions/" + id + "/events HTTP/1.1\r\nAuthorization: Bearer " +
            kOperatorToken + "\r\n\r\n");
  }
  for (auto& s : streams) {
    const std::string head = s->read_answer(std::chrono::seconds(10));
    EXPECT_EQ(answer_status(head), 200) << head;
    EXPECT_NE(head.find("text/event-stream"), std::string::npos) << head;
  }
  expect_healthy(server);
  auto status = cli.Get("/v1/missions/" + id);
  ASSERT_TRUE(status);
  EXPECT_EQ(status->status, 200);
}

TEST(HttpLayer, AStreamWhoseClientLeftFreesItsPlace) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.max_event_streams = 1; });
  auto cli = server.client();
  auto created = post(cli, "/v1/missions", medium_mission());
  ASSERT_TRUE(created);
  const std::string request = "GET /v1/missions/" + std::string(body_json(created)["id"]) +
                              "/events HTTP/1.1\r\nAuthorization: Bearer " + kOperatorToken +
                              "\r\n\r\n";
  {
    RawConnection first(server.port());
    first.send(request);
    ASSERT_EQ(answer_status(first.read_answer()), 200);
    RawConnection second(server.port());
    second.send(request);
    EXPECT_EQ(answer_status(second.read_answer()), 503);  // the cap
  }
  // Both gone: a new stream opens, long before a heartbeat would have noticed.
  for (int i = 0; i < 100; ++i) {
    RawConnection again(server.port());
    again.send(request);
    if (answer_status(again.read_answer()) == 200) return;
    std::this_thread::sleep_for(milliseconds(100));
  }
  ADD_FAILURE() << "the stream's place was never freed";
}

TEST(HttpLayer, KeepAliveEndsAfterItsRequestLimit) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.keepalive_max_requests = 2; });
  RawConnection c(server.port());
  c.send("GET /healthz HTTP/1.1\r\n\r\nGET /healthz HTTP/1.1\r\n\r\n");  // pipelined
  const std::string first = c.read_answer();
  const std::string second = c.read_answer();
  EXPECT_EQ(answer_status(first), 200);
  EXPECT_NE(first.find("Connection: keep-alive"), std::string::npos) << first;
  EXPECT_EQ(answer_status(second), 200);
  EXPECT_NE(second.find("Connection: close"), std::string::npos) << second;
  EXPECT_TRUE(c.closed_within(std::chrono::seconds(5)));
}

TEST(HttpLayer, HeadAnswersTheHeadersOfGet) {
  TempDb db;
  TestServer server(db.path());
  RawConnection c(server.port());
  c.send("HEAD /healthz HTTP/1.1\r\nConnection: close\r\n\r\n");
  const std::string answer = c.read_until_close();
  EXPECT_EQ(answer_status(answer), 200) << answer;
  EXPECT_NE(answer.find("Content-Length: "), std::string::npos);
  EXPECT_EQ(answer_body(answer), "");
}

TEST(HttpLayer, ExpectContinueGetsAnInterimAnswerBeforeTheBody) {
  TempDb db;
  TestServer server(db.path());
  const std::string mission = medium_mission().dump();
  RawConnection c(server.port());
  c.send("POST /v1/missions HTTP/1.1\r\nAuthorization: Bearer " + kOperatorToken +
         "\r\nContent-Type: application/json\r\nExpect: 100-continue\r\nContent-Length: " +
         std::to_string(mission.size()) + "\r\n\r\n");
  EXPECT_EQ(answer_status(c.read_answer()), 100);
  c.send(mission);
  EXPECT_EQ(answer_status(c.read_answer()), 201);
}

}  // namespace
}  // namespace waverley::server::testing

namespace waverley::server::testing {
namespace {

// The fuzz harness's way in (fuzz/fuzz_http_request.cpp): the same parser, limits and dispatch.
TEST(HttpLayer, AnswerRawServesRequestsInProcess) {
  TempDb db;
  Server server(quiet_config(db.path()));
  const std::string two = server.answer_raw(
      "GET /healthz HTTP/1.1\r\n\r\nGET /v1/missions/x HTTP/1.1\r\nAuthorization: Bearer " +
      kOperatorToken + "\r\n\r\n");
  EXPECT_EQ(answer_status(two), 200) << two;
  EXPECT_NE(two.find("HTTP/1.1 404 "), std::string::npos) << two;
  const std::string refused =
      server.answer_raw("GET /" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n");
  EXPECT_EQ(answer_status(refused), 414) << refused;
  const std::string text = server.answer_raw(
      "POST /v1/missions HTTP/1.1\r\nContent-Type: text/plain\r\nContent-Length: 2\r\n\r\n{}");
  EXPECT_EQ(answer_status(text), 415) << text;
  EXPECT_EQ(server.answer_raw(""), "");
}

}  // namespace
}  // namespace waverley::server::testing
