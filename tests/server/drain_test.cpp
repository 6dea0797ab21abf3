// Graceful shutdown in-process: while draining, a request already in flight finishes normally,
// new requests (health check included) get 503 draining, and the queue survives a restart.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <future>

namespace waverley::server::testing {
namespace {

TEST(ServerDrain, InFlightFinishesNewRequestsGet503) {
  TempDb db;
  Server server(quiet_config(db.path()));
  server.start();
  const auto client = [&] {
    httplib::Client cli("127.0.0.1", server.port());
    validate_answers(cli, server.port());
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    cli.set_read_timeout(60, 0);
    return cli;
  };

  // A request in flight: its body arrives in two chunks, the second only after the drain has
  // begun (httplib reads the body after the server has taken the request).
  const std::string body = medium_mission().dump();
  std::promise<void> first_chunk_sent, drain_begun;
  auto drain_seen = drain_begun.get_future().share();
  auto in_flight = std::async(std::launch::async, [&] {
    bool first = true;
    return client().Post(
        "/v1/missions",
        [&](std::size_t, httplib::DataSink& sink) {
          if (first) {
            first = false;
            sink.write(body.data(), body.size() / 2);
            first_chunk_sent.set_value();
            return true;
          }
          drain_seen.wait();
          sink.write(body.data() + body.size() / 2, body.size() - body.size() / 2);
          sink.done();
          return true;
        },
        "application/json");
  });
  first_chunk_sent.get_future().wait();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));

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
  auto post = client().Post("/v1/missions", body, "application/json");
  ASSERT_TRUE(post);
  EXPECT_EQ(post->status, 503);
  EXPECT_EQ(post->get_header_value("Retry-After"), "5");
  drain_begun.set_value();

  const auto answer = in_flight.get();
  ASSERT_TRUE(answer);
  ASSERT_EQ(answer->status, 201) << answer->body;
  const std::string id = body_json(answer)["id"];
  drained.get();

  // Nothing acknowledged is lost: the mission is served (planned then, or re-queued now).
  TestServer again(db.path());
  auto status = again.client().Get("/v1/missions/" + id + "?wait=30");
  ASSERT_TRUE(status);
  EXPECT_EQ(body_json(status)["status"], "ready") << status->body;
}

}  // namespace
}  // namespace waverley::server::testing
