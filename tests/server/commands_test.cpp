// Operator commands over real HTTP into the real SQLite store: post/get round trip in seq order
// with ?after, field-named validation errors, who may post and read, seqs surviving a restart,
// and the `command` event on the mission's stream.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::server::testing {
namespace {

std::string commands_path(const std::string& mission, const std::string& vehicle = "asv-1") {
  return "/v1/missions/" + mission + "/vehicles/" + vehicle + "/commands";
}

class Commands : public ::testing::Test {
 protected:
  TempDb db;
  std::unique_ptr<TestServer> server = std::make_unique<TestServer>(db.path());
  httplib::Client op = server->client();
  httplib::Client vehicle = server->client(kVehicleToken);
  // A second vehicle, so that "another vehicle of the same mission" exists.
  std::string id = create_mission(op, two_vehicle_mission());

  // The error of a 400, checked to name `field`.
  void expect_invalid(const nlohmann::json& body, const std::string& field) {
    auto r = post(op, commands_path(id), body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << body.dump() << " -> " << r->body;
    const auto error = body_json(r)["error"];
    EXPECT_EQ(error["field"], field) << body.dump() << " -> " << r->body;
    EXPECT_FALSE(error["message"].get<std::string>().empty());
  }
};

TEST_F(Commands, PostThenGetInSeqOrderWithAfter) {
  const std::vector<nlohmann::json> bodies = {
      {{"command", "pause"}},
      {{"command", "goto"}, {"x", 30.0}, {"y", -20.0}, {"hold_s", 15.0}},
      {{"command", "resume"}},
      {{"command", "goto"}, {"lat", -41.4305}, {"lon", 147.1890}},
      {{"command", "return_home"}}};
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    auto r = post(op, commands_path(id), bodies[i]);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
    const auto stored = body_json(r);
    EXPECT_EQ(stored["seq"], i + 1);
    EXPECT_EQ(stored["command"], bodies[i]["command"]);
    EXPECT_TRUE(stored["created_at"].is_number_integer());
  }
  // Another vehicle's sequence is its own.
  auto other = post(op, commands_path(id, "asv-2"), {{"command", "pause"}});
  ASSERT_TRUE(other);
  ASSERT_EQ(other->status, 201) << other->body;
  EXPECT_EQ(body_json(other)["seq"], 1);

  auto got = vehicle.Get(commands_path(id));
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200) << got->body;
  const auto commands = body_json(got)["commands"];
  ASSERT_EQ(commands.size(), bodies.size());
  EXPECT_FALSE(body_json(got)["more"].get<bool>());
  for (std::size_t i = 0; i < commands.size(); ++i) {
    EXPECT_EQ(commands[i]["seq"], i + 1);
    EXPECT_EQ(commands[i]["command"], bodies[i]["command"]);
  }
  // A goto carries both pairs, whichever was sent, and they agree.
  const auto& local = commands[1];
  EXPECT_DOUBLE_EQ(local["x"].get<double>(), 30.0);
  EXPECT_DOUBLE_EQ(local["y"].get<double>(), -20.0);
  EXPECT_DOUBLE_EQ(local["hold_s"].get<double>(), 15.0);
  EXPECT_TRUE(local["lat"].is_number());
  EXPECT_TRUE(local["lon"].is_number());
  const auto& geo = commands[3];
  EXPECT_DOUBLE_EQ(geo["lat"].get<double>(), -41.4305);
  EXPECT_DOUBLE_EQ(geo["lon"].get<double>(), 147.1890);
  EXPECT_TRUE(geo["x"].is_number());
  EXPECT_LT(std::hypot(geo["x"].get<double>(), geo["y"].get<double>()), 5000.0);
  EXPECT_FALSE(commands[0].contains("x"));

  auto after = vehicle.Get(commands_path(id) + "?after=3");
  ASSERT_TRUE(after);
  ASSERT_EQ(after->status, 200) << after->body;
  const auto rest = body_json(after)["commands"];
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0]["seq"], 4);
  EXPECT_EQ(rest[1]["seq"], 5);
  auto none = vehicle.Get(commands_path(id) + "?after=5");
  ASSERT_TRUE(none);
  EXPECT_TRUE(body_json(none)["commands"].empty());

  for (const char* bad : {"?after=-1", "?after=x", "?after=1.5"}) {
    auto e = vehicle.Get(commands_path(id) + bad);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->status, 400) << bad;
    EXPECT_EQ(body_json(e)["error"]["field"], "?after") << bad;
  }
}

TEST_F(Commands, PagesOfAHundred) {
  for (int i = 0; i < 105; ++i) {
    auto r = post(op, commands_path(id), {{"command", i % 2 ? "resume" : "pause"}});
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 201) << r->body;
  }
  auto first = vehicle.Get(commands_path(id));
  ASSERT_TRUE(first);
  const auto page = body_json(first);
  ASSERT_EQ(page["commands"].size(), 100u);
  EXPECT_TRUE(page["more"].get<bool>());
  EXPECT_EQ(page["commands"][99]["seq"], 100);
  auto second = vehicle.Get(commands_path(id) + "?after=100");
  ASSERT_TRUE(second);
  EXPECT_EQ(body_json(second)["commands"].size(), 5u);
  EXPECT_FALSE(body_json(second)["more"].get<bool>());
}

TEST_F(Commands, ValidationErrorsNameTheField) {
  expect_invalid({{"command", "dance"}}, "/command");
  expect_invalid({{"command", 3}}, "/command");
  expect_invalid(nlohmann::json::object(), "/command");
  expect_invalid({{"command", "goto"}}, "/lat");
  expect_invalid({{"command", "goto"}, {"hold_s", 5.0}}, "/lat");
  expect_invalid({{"command", "goto"}, {"lat", -41.43}, {"lon", 147.19}, {"x", 1.0}, {"y", 2.0}},
                 "/x");
  expect_invalid({{"command", "goto"}, {"lat", 95.0}, {"lon", 147.19}}, "/lat");
  expect_invalid({{"command", "goto"}, {"lat", -41.43}}, "/lon");
  expect_invalid({{"command", "goto"}, {"x", 1.0}}, "/y");
  expect_invalid({{"command", "goto"}, {"x", 60000.0}, {"y", 0.0}}, "/x");
  expect_invalid({{"command", "goto"}, {"x", 1.0}, {"y", 2.0}, {"hold_s", -1.0}}, "/hold_s");
  expect_invalid({{"command", "goto"}, {"x", 1.0}, {"y", 2.0}, {"speed", 1.0}}, "/speed");
  expect_invalid({{"command", "pause"}, {"x", 1.0}, {"y", 2.0}}, "/x");
  expect_invalid({{"command", "resume"}, {"extra", true}}, "/extra");
  auto r = op.Post(commands_path(id), "{not json", "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 400);
  // Nothing was stored by any of them.
  auto got = op.Get(commands_path(id));
  ASSERT_TRUE(got);
  EXPECT_TRUE(body_json(got)["commands"].empty());
}

TEST_F(Commands, WhoMayPostAndRead) {
  auto by_vehicle = post(vehicle, commands_path(id), {{"command", "pause"}});
  ASSERT_TRUE(by_vehicle);
  EXPECT_EQ(by_vehicle->status, 403) << by_vehicle->body;
  ASSERT_EQ(post(op, commands_path(id, "asv-2"), {{"command", "pause"}})->status, 201);
  auto other = vehicle.Get(commands_path(id, "asv-2"));
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 403) << other->body;
  auto as_operator = op.Get(commands_path(id, "asv-2"));
  ASSERT_TRUE(as_operator);
  EXPECT_EQ(as_operator->status, 200);
  EXPECT_EQ(body_json(as_operator)["commands"].size(), 1u);

  auto unknown_mission = post(op, commands_path("0000"), {{"command", "pause"}});
  ASSERT_TRUE(unknown_mission);
  EXPECT_EQ(unknown_mission->status, 404);
  auto unknown_vehicle = post(op, commands_path(id, "asv-9"), {{"command", "pause"}});
  ASSERT_TRUE(unknown_vehicle);
  EXPECT_EQ(unknown_vehicle->status, 404);
  auto read_unknown = op.Get(commands_path(id, "asv-9"));
  ASSERT_TRUE(read_unknown);
  EXPECT_EQ(read_unknown->status, 404);
}

TEST_F(Commands, SurviveARestart) {
  ASSERT_EQ(post(op, commands_path(id), {{"command", "pause"}})->status, 201);
  ASSERT_EQ(post(op, commands_path(id), {{"command", "resume"}})->status, 201);
  server.reset();
  server = std::make_unique<TestServer>(db.path());
  httplib::Client op2 = server->client();
  auto got = op2.Get(commands_path(id));
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200) << got->body;
  EXPECT_EQ(body_json(got)["commands"].size(), 2u);
  // The sequence goes on from the stored one.
  auto next = post(op2, commands_path(id), {{"command", "return_home"}});
  ASSERT_TRUE(next);
  ASSERT_EQ(next->status, 201) << next->body;
  EXPECT_EQ(body_json(next)["seq"], 3);
}

TEST_F(Commands, AnnouncedOnTheEventStream) {
  auto r = post(op, commands_path(id), {{"command", "goto"}, {"x", 10.0}, {"y", 5.0}});
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  auto events = op.Get("/v1/missions/" + id + "/events?once=1");
  ASSERT_TRUE(events);
  ASSERT_EQ(events->status, 200);
  const std::string& text = events->body;
  const auto at = text.find("event: command\ndata: ");
  ASSERT_NE(at, std::string::npos) << text;
  const auto start = at + std::string("event: command\ndata: ").size();
  const auto data = nlohmann::json::parse(text.substr(start, text.find('\n', start) - start));
  EXPECT_EQ(data["vehicle"], "asv-1");
  EXPECT_EQ(data["seq"], 1);
  EXPECT_EQ(data["command"], "goto");
  EXPECT_DOUBLE_EQ(data["x"].get<double>(), 10.0);
}

}  // namespace
}  // namespace waverley::server::testing
