// Graceful shutdown: in-process, while draining, a request already in flight finishes normally,
// new requests (health check included) get 503 draining, and the queue survives a restart; the
// binary with --drain exits at its deadline, abandoning the running job, without planning the
// queue, and the next start plans both.
#include "server_process.hpp"
#include "test_server.hpp"
#include "waverley/server/store.hpp"

#include <gtest/gtest.h>

#include <future>
#include <iostream>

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

// A planning job of several seconds (the medium mission at 40 times the tests' samples).
nlohmann::json slow_mission() {
  // The most samples the server allows and a long solver budget: seconds of planning on any
  // machine, well past the --drain 0.5 deadline below.
  nlohmann::json m = medium_mission();
  m["planner"]["samples"] = ServerConfig{}.limits.max_samples;
  m["planner"]["time_limit_s"] = 10.0;
  return m;
}

std::string status_of(httplib::Client& cli, const std::string& id) {
  auto r = cli.Get("/v1/missions/" + id);
  return r && r->status == 200 ? body_json(r)["status"].get<std::string>() : "?";
}

TEST(ServerDrain, DeadlineAbandonsTheRunningJobAndLeavesTheQueueQueued) {
  ProcessScratch scratch;
  const std::string db = scratch.path("w.db");
  const std::vector<std::string> args{
      "--port", "0", "--db", db, "--tokens", scratch.path("tokens.json"), "--job-workers", "1"};
  std::vector<std::string> first = args;
  first.insert(first.end(), {"--drain", "0.5"});
  BinaryServer server(first);
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client cli = operator_client(server.port());
  const std::string running = create_mission(cli, slow_mission());
  const std::string queued_1 = create_mission(cli);
  const std::string queued_2 = create_mission(cli);
  for (int i = 0; i < 2000 && status_of(cli, running) != "planning"; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_EQ(status_of(cli, running), "planning");
  // A status wait in flight must not hold the drain until the mission is planned.
  auto waiting = std::async(std::launch::async, [port = server.port(), queued_1] {
    httplib::Client waiter = operator_client(port);
    return waiter.Get("/v1/missions/" + queued_1 + "?wait=60");
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));

  const auto signalled = std::chrono::steady_clock::now();
  EXPECT_EQ(server.wait_exit(SIGTERM), 0) << server.stderr_text();
  const double exit_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
  std::cout << "drain --drain 0.5 with a job running and two queued: exited after " << exit_s
            << " s\n";
  const auto waited = waiting.get();
  ASSERT_TRUE(waited);  // answered (still queued), not cut off at the exit
  if (waited->status == 200) {
    EXPECT_EQ(body_json(waited)["status"], "queued");
  }
  EXPECT_NE(server.stderr_text().find("abandoning the running planning job"), std::string::npos)
      << server.stderr_text();
  {
    // The running job was abandoned at the deadline (not waited for: it is not planned), and
    // the queue was not planned either.
    Store store(db);
    EXPECT_EQ(store.mission(running)->status, "planning");
    EXPECT_EQ(store.mission(queued_1)->status, "queued");
    EXPECT_EQ(store.mission(queued_2)->status, "queued");
    EXPECT_FALSE(store.latest_plan(running));
    EXPECT_FALSE(store.latest_plan(queued_1));
  }

  // The next start plans them all (three workers, so the quick ones need not wait for the slow
  // one); it is SIGKILLed at the end, so the slow job need not finish.
  std::vector<std::string> second = args;
  second[second.size() - 1] = "3";
  BinaryServer again(second);
  ASSERT_GT(again.port(), 0) << again.stderr_text();
  httplib::Client cli2 = operator_client(again.port());
  for (const std::string& id : {queued_1, queued_2}) {
    auto r = cli2.Get("/v1/missions/" + id + "?wait=60");
    ASSERT_TRUE(r);
    EXPECT_EQ(body_json(r)["status"], "ready") << r->body;
  }
  const std::string resumed = status_of(cli2, running);
  EXPECT_TRUE(resumed == "planning" || resumed == "ready") << resumed;
}

}  // namespace
}  // namespace waverley::server::testing
