// Graceful shutdown in-process: while draining, a request already in flight finishes normally,
// new requests (health check included) get 503 draining, and the queue survives a restart.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <future>

namespace waverley::server::testing {
namespace {

TEST(ServerDrain, InFlightFinishesNewRequestsGet503) {
  TempDb db;
  ServerConfig c;
  c.port = 0;
  c.db = db.path();
  c.tokens = test_tokens();
  c.log = [](const std::string&) {};
  Server server(std::move(c));
  server.start();
  const auto client = [&] {
    httplib::Client cli("127.0.0.1", server.port());
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    cli.set_read_timeout(60, 0);
    return cli;
  };

  // The solver runs its whole time limit on 30 tasks, so the wait below is in flight for
  // seconds.
  auto mission = medium_mission();
  mission["planner"]["time_limit_s"] = 3.0;
  auto created = client().Post("/v1/missions", mission.dump(), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201);
  const std::string id = body_json(created)["id"];
  auto in_flight = std::async(std::launch::async,
                              [&] { return client().Get("/v1/missions/" + id + "?wait=20"); });
  // Until the server has the request, a drain could finish before it arrives.
  for (int i = 0; i < 500; ++i) {
    auto s = client().Get("/v1/missions/" + id);
    if (s && body_json(s)["status"] == "planning") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  auto drained =
      std::async(std::launch::async, [&] { server.drain(std::chrono::milliseconds(30000)); });
  auto refused = client().Get("/healthz");
  for (int i = 0; i < 500 && refused && refused->status != 503; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    refused = client().Get("/healthz");
  }
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 503);
  EXPECT_EQ(body_json(refused)["error"]["code"], "draining");
  auto post = client().Post("/v1/missions", mission.dump(), "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 503);
  EXPECT_EQ(post->get_header_value("Retry-After"), "5");

  const auto answer = in_flight.get();
  ASSERT_TRUE(answer);
  EXPECT_EQ(answer->status, 200) << answer->body;
  drained.get();

  // Nothing acknowledged is lost: the mission is served (planned then, or re-queued now).
  TestServer again(db.path());
  auto status = again.client().Get("/v1/missions/" + id + "?wait=30");
  ASSERT_TRUE(status);
  EXPECT_EQ(body_json(status)["status"], "ready") << status->body;
}

}  // namespace
}  // namespace waverley::server::testing
