// The whole auth matrix, driven by the server's own route table so that a new endpoint is
// covered the day it is added: every route x {no token, wrong token, operator, viewer, this
// vehicle, another vehicle}. Public routes answer without a token; /v1/session any valid token;
// routes about one vehicle ({vehicle} in the path) admit that vehicle's token and no other;
// everything else is the operator's, and the viewer's where it only reads (GET). Only the status
// line is read (streams are cut after their headers), and an authorised caller may still get any
// non-auth error (400 for the empty body, 404, 409...).
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <map>
#include <regex>
#include <set>

namespace waverley::server::testing {
namespace {

const std::set<std::string> kPublic = {"/healthz", "/openapi.json"};
const std::set<std::string> kAnyToken = {"/v1/session"};
// Routes about one vehicle that are still the operator's alone: commands override the plan, so
// the vehicle may read its own but not give itself any.
const std::set<std::pair<std::string, std::string>> kOperatorOnly = {
    {"POST", "/v1/missions/{id}/vehicles/{vehicle}/commands"}};
// Bodies for routes where "{}" would stop at validation: the operator then gets the real answer.
const std::map<std::pair<std::string, std::string>, std::string> kBodies = {
    {{"POST", "/v1/missions/{id}/vehicles/{vehicle}/commands"}, R"({"command": "pause"})"}};

class AuthMatrix : public ::testing::Test {
 protected:
  void SetUp() override {
    server_ = std::make_unique<Server>(quiet_config(db_.path()));
    server_->start();
    auto mission = medium_mission();
    mission["vehicles"].push_back(mission["vehicles"][0]);
    mission["vehicles"][1]["id"] = "asv-2";
    auto created = request("POST", "/v1/missions", kOperatorToken, mission.dump());
    ASSERT_EQ(created.status, 201);
    mission_id_ = nlohmann::json::parse(created.body)["id"];
    ASSERT_EQ(request("GET", "/v1/missions/" + mission_id_ + "?wait=30", kOperatorToken).status,
              200);
  }
  void TearDown() override { server_->stop(); }

  struct Answer {
    int status = 0;  // 0: no HTTP answer
    std::string body;
  };

  // Reads the status (and a first piece of the body); streams are not read to their end.
  Answer request(const std::string& method, const std::string& path, const std::string& token,
                 const std::string& body = {}) {
    httplib::Client cli("127.0.0.1", server_->port());
    cli.set_read_timeout(30, 0);
    httplib::Request req;
    req.method = method;
    req.path = path;
    if (!token.empty()) req.headers.emplace("Authorization", "Bearer " + token);
    if (method == "POST") {
      req.body = body.empty() ? "{}" : body;
      req.headers.emplace("Content-Type", "application/json");
    }
    Answer answer;
    req.response_handler = [&answer](const httplib::Response& res) {
      answer.status = res.status;
      return true;
    };
    req.content_receiver = [&answer](const char* data, std::size_t size, std::uint64_t,
                                     std::uint64_t) {
      answer.body.append(data, size);
      return answer.body.size() < 64 * 1024 && answer.body.find("\n\n") == std::string::npos;
    };
    cli.send(req);
    return answer;
  }

  std::string path_for(const std::string& route, const std::string& vehicle) const {
    std::string p = std::regex_replace(route, std::regex(R"(\{id\})"), mission_id_);
    p = std::regex_replace(p, std::regex(R"(\{vehicle\})"), vehicle);
    return std::regex_replace(p, std::regex(R"(\{[^}]+\})"), "x");
  }

  TempDb db_;
  std::unique_ptr<Server> server_;
  std::string mission_id_;
};

TEST_F(AuthMatrix, EveryRouteEveryRole) {
  const auto routes = server_->routes();
  ASSERT_GE(routes.size(), 5u);
  for (const RouteInfo& route : routes) {
    const std::string where = route.method + " " + route.path;
    const bool is_public = kPublic.count(route.path) > 0;
    const bool about_vehicle = route.path.find("{vehicle}") != std::string::npos &&
                               !kOperatorOnly.contains({route.method, route.path});
    const std::string own = path_for(route.path, "asv-1");
    const std::string other = path_for(route.path, "asv-2");
    const auto body_it = kBodies.find({route.method, route.path});
    const std::string body = body_it == kBodies.end() ? std::string() : body_it->second;

    const Answer anonymous = request(route.method, own, "", body);
    const Answer wrong = request(route.method, own, "not-a-token-but-long-enough", body);
    const Answer as_operator = request(route.method, other, kOperatorToken, body);
    const Answer as_vehicle = request(route.method, own, kVehicleToken, body);
    const Answer other_vehicle = request(route.method, other, kVehicleToken, body);
    const Answer as_viewer = request(route.method, other, kViewerToken, body);
    if (body_it != kBodies.end()) {
      EXPECT_LT(as_operator.status, 300) << where << ": " << as_operator.body;
    }
    ASSERT_NE(as_operator.status, 0) << where;
    EXPECT_NE(as_operator.status, 401) << where << ": " << as_operator.body;
    EXPECT_NE(as_operator.status, 403) << where << ": " << as_operator.body;
    if (is_public) {
      EXPECT_NE(anonymous.status, 401) << where;
      continue;
    }
    EXPECT_EQ(anonymous.status, 401) << where << ": " << anonymous.body;
    EXPECT_EQ(wrong.status, 401) << where << ": " << wrong.body;
    EXPECT_NE(anonymous.body.find("unauthorized"), std::string::npos) << where;
    if (route.method == "GET") {
      EXPECT_NE(as_viewer.status, 401) << where << ": " << as_viewer.body;
      EXPECT_NE(as_viewer.status, 403) << where << ": " << as_viewer.body;
    } else {
      EXPECT_EQ(as_viewer.status, 403) << where << ": " << as_viewer.body;
    }
    if (kAnyToken.contains(route.path)) {
      EXPECT_EQ(as_vehicle.status, 200) << where << ": " << as_vehicle.body;
    } else if (about_vehicle) {
      EXPECT_NE(as_vehicle.status, 401) << where << ": " << as_vehicle.body;
      EXPECT_NE(as_vehicle.status, 403) << where << ": " << as_vehicle.body;
      EXPECT_EQ(other_vehicle.status, 403) << where << ": " << other_vehicle.body;
    } else {
      EXPECT_EQ(as_vehicle.status, 403) << where << ": " << as_vehicle.body;
      EXPECT_NE(as_vehicle.body.find("forbidden"), std::string::npos) << where;
    }
  }
}

// A vehicle token learns nothing about a mission it is not in: the same 403 whether or not
// the mission exists.
TEST_F(AuthMatrix, VehicleCannotProbeMissionIds) {
  const std::string real = "/v1/missions/" + mission_id_ + "/vehicles/asv-2/plan";
  const std::string fake = "/v1/missions/0000/vehicles/asv-2/plan";
  const Answer a = request("GET", real, kVehicleToken);
  const Answer b = request("GET", fake, kVehicleToken);
  EXPECT_EQ(a.status, 403);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.body, b.body);
}

}  // namespace
}  // namespace waverley::server::testing
