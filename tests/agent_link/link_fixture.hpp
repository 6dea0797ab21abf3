// A real in-process waverley server (tests/server/test_server.hpp) with a planned medium mission
// and a vehicle link to it: the link tests go through HTTP exactly as the vessel would.
#pragma once

#include "../server/test_server.hpp"
#include "waverley/agent/http_link.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>

namespace waverley::agent::testing {

using server::testing::body_json;
using server::testing::kOperatorToken;
using server::testing::kVehicleToken;
using server::testing::TempDb;
using server::testing::TestServer;

// Polls `done` every 10 ms for up to `timeout_s` (wall clock).
inline bool eventually(const std::function<bool()>& done, double timeout_s = 10.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return done();
}

// Waits for a reply from poll() (poll_plan / poll_replan).
template <typename Poll>
std::optional<LinkReply> wait_reply(Poll poll, double timeout_s = 15.0) {
  std::optional<LinkReply> reply;
  eventually(
      [&] {
        reply = poll();
        return reply.has_value();
      },
      timeout_s);
  return reply;
}

inline nlohmann::json sample(double t) {
  return {{"t", t}, {"x", 1.0 * t}, {"y", 0.0}, {"speed_mps", 0.7}, {"mode", "transit"}};
}

class LinkFixture : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<TestServer>(db_.path());
    port_ = server_->port();
    auto op = server_->client();
    auto created =
        op.Post("/v1/missions", server::testing::medium_mission().dump(), "application/json");
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 201) << created->body;
    mission_ = body_json(created)["id"];
    auto ready = op.Get("/v1/missions/" + mission_ + "?wait=30");
    ASSERT_TRUE(ready);
    ASSERT_EQ(body_json(ready)["status"], "ready") << ready->body;
  }

  // Short periods so that the tests run in well under a second per exchange.
  HttpLinkOptions options() const {
    HttpLinkOptions o;
    o.server_url = "http://127.0.0.1:" + std::to_string(port_);
    o.token = kVehicleToken;
    o.mission = mission_;
    o.vehicle = "asv-1";
    o.request_timeout_s = 2.0;
    o.telemetry_period_s = 0.05;
    o.command_poll_period_s = 0.05;
    o.log = [](const std::string&) {};
    return o;
  }

  void stop_server() { server_.reset(); }
  // The same database on the same port: the link keeps its address across the restart.
  void restart_server() {
    server_ = std::make_unique<TestServer>(db_.path(), true, 64,
                                           server::ServerConfig{}.http.max_body_bytes, port_);
  }

  // Every stored telemetry sample of asv-1, ascending t (the operator's view).
  nlohmann::json stored_samples() const {
    auto r =
        server_->client().Get("/v1/missions/" + mission_ + "/vehicles/asv-1/telemetry?limit=10000");
    EXPECT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    return body_json(r)["samples"];
  }

  httplib::Result post_command(const nlohmann::json& command) const {
    return server_->client().Post("/v1/missions/" + mission_ + "/vehicles/asv-1/commands",
                                  command.dump(), "application/json");
  }

  nlohmann::json replan_request(int plan_version, const std::string& request_id) const {
    return {{"request_id", request_id},
            {"plan_version", plan_version},
            {"completed", nlohmann::json::array()},
            {"skipped", nlohmann::json::array()},
            {"location", {{"x", 5.0}, {"y", 5.0}}},
            {"energy_consumed_j", 100.0}};
  }

  TempDb db_;
  std::unique_ptr<TestServer> server_;
  int port_ = 0;
  std::string mission_;
};

}  // namespace waverley::agent::testing
