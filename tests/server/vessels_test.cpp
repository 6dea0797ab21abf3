// Stored vessel profiles: POST /v1/vessels validates a vessel document as any vessel file and
// stores it under a name that never changes meaning; GET lists and returns them; missions name
// them in vehicles[].vessel as they name presets.
#include "test_server.hpp"

#include <gtest/gtest.h>

namespace waverley::server::testing {
namespace {

using nlohmann::json;

json preset(const std::string& name) {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/vessels/" + name + ".json");
  return json::parse(in);
}

// The trial ASV as identification might leave it: another name, a heavier hotel load and a
// joint uncertainty block.
json identified_asv() {
  json v = preset("waverley-asv");
  v["name"] = "asv-identified";
  v["hotel"]["mean_w"] = 43.78;
  v["uncertainty"]["identified"] = {{"parameters", {"hotel_w", "power_scale"}},
                                    {"covariance", {{1e-4, 0.0}, {0.0, 4e-4}}}};
  return v;
}

TEST(Vessels, StoreListAndGet) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  auto posted = cli.Post("/v1/vessels", identified_asv().dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 201) << posted->body;
  EXPECT_EQ(posted->get_header_value("Location"), "/v1/vessels/asv-identified");
  EXPECT_EQ(body_json(posted)["status"], "stored");

  auto list = cli.Get("/v1/vessels");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200);
  std::map<std::string, std::string> sources;
  const json listed = body_json(list);  // kept: a loop over a temporary's member dangles
  for (const auto& v : listed["vessels"]) {
    sources[v.at("name").get<std::string>()] = v.at("source").get<std::string>();
  }
  EXPECT_EQ(sources["waverley-asv"], "preset");
  EXPECT_EQ(sources["otter"], "preset");
  EXPECT_EQ(sources["asv-identified"], "stored");

  auto one = cli.Get("/v1/vessels/asv-identified");
  ASSERT_TRUE(one);
  ASSERT_EQ(one->status, 200);
  const json stored = body_json(one);
  EXPECT_EQ(stored["hotel"]["mean_w"], 43.78);
  EXPECT_EQ(stored["uncertainty"]["identified"], identified_asv()["uncertainty"]["identified"]);
  EXPECT_EQ(body_json(cli.Get("/v1/vessels/otter"))["name"], "otter");
  auto missing = cli.Get("/v1/vessels/no-such-vessel");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
  EXPECT_EQ(body_json(missing)["error"]["code"], "not_found");
}

TEST(Vessels, ANameNeverChangesWhatItMeans) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  ASSERT_EQ(
      cli.Post("/v1/vessels?name=boat-1", identified_asv().dump(), "application/json")->status,
      201);
  // The same vessel again: nothing changes.
  auto again = cli.Post("/v1/vessels?name=boat-1", identified_asv().dump(), "application/json");
  EXPECT_EQ(again->status, 200) << again->body;
  EXPECT_EQ(body_json(again)["status"], "unchanged");
  // Another vessel under the name, or a preset's name: conflicts.
  json other = identified_asv();
  other["hotel"]["mean_w"] = 30.0;
  auto taken = cli.Post("/v1/vessels?name=boat-1", other.dump(), "application/json");
  EXPECT_EQ(taken->status, 409) << taken->body;
  EXPECT_EQ(body_json(taken)["error"]["field"], "?name");
  auto preset_name = cli.Post("/v1/vessels?name=otter", other.dump(), "application/json");
  EXPECT_EQ(preset_name->status, 409) << preset_name->body;
  // The stored copy carries the profile's name.
  EXPECT_EQ(body_json(cli.Get("/v1/vessels/boat-1"))["name"], "boat-1");
}

TEST(Vessels, InvalidDocumentsNameTheField) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  struct Case {
    std::string path;
    json body;
    int status;
    std::string field;
  };
  json bad_mass = identified_asv();
  bad_mass["hull"]["mass_kg"] = "15";
  json bad_block = identified_asv();
  bad_block["uncertainty"]["identified"]["covariance"][1][0] = 1e-5;
  json no_thrusters = identified_asv();
  no_thrusters["thrusters"] = json::array();
  for (const Case& c :
       {Case{"/v1/vessels", bad_mass, 400, "/hull/mass_kg"},
        Case{"/v1/vessels", bad_block, 400, "/uncertainty/identified/covariance/1/0"},
        Case{"/v1/vessels", no_thrusters, 400, "/thrusters"},
        Case{"/v1/vessels?name=../etc/passwd", identified_asv(), 400, "?name"},
        Case{"/v1/vessels", json::array(), 400, ""}}) {
    auto r = cli.Post(c.path, c.body.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, c.status) << c.path << " " << r->body;
    if (!c.field.empty()) {
      EXPECT_EQ(body_json(r)["error"]["field"], c.field) << r->body;
    }
  }
  // Nothing was stored.
  EXPECT_EQ(body_json(cli.Get("/v1/vessels"))["vessels"].size(), 2u);
}

TEST(Vessels, MissionsNameAStoredProfile) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  ASSERT_EQ(cli.Post("/v1/vessels", identified_asv().dump(), "application/json")->status, 201);
  json mission = medium_mission();
  mission["vehicles"][0]["vessel"] = "asv-identified";
  const std::string id = post_and_wait(server, mission);
  auto plan = cli.Get("/v1/missions/" + id + "/plan");
  ASSERT_TRUE(plan);
  EXPECT_EQ(plan->status, 200) << plan->body;

  // The stateless matrix sees the profile too: 20 W more hotel load on every leg.
  json with_preset = medium_mission();
  auto a = cli.Post("/v1/energy", with_preset.dump(), "application/json");
  auto b = cli.Post("/v1/energy", mission.dump(), "application/json");
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->status, 200) << a->body;
  ASSERT_EQ(b->status, 200) << b->body;
  EXPECT_GT(body_json(b)["mean_j"][0][1].get<double>(), body_json(a)["mean_j"][0][1].get<double>());

  // An unknown name says what the server accepts.
  mission["vehicles"][0]["vessel"] = "asv-unknown";
  auto unknown = cli.Post("/v1/missions", mission.dump(), "application/json");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404) << unknown->body;
  EXPECT_NE(unknown->body.find("stored vessel profiles"), std::string::npos) << unknown->body;
  EXPECT_EQ(body_json(unknown)["error"]["field"], "/vehicles/0/vessel");
}

TEST(Vessels, TheProfileCountIsLimitedBeforeAnythingIsStored) {
  TempDb db;
  ServerConfig c = quiet_config(db.path());
  c.max_vessel_profiles = 1;
  Server server(std::move(c));
  server.start();
  httplib::Client cli("127.0.0.1", server.port());
  validate_answers(cli, server.port());
  cli.set_bearer_token_auth(kOperatorToken.c_str());
  ASSERT_EQ(cli.Post("/v1/vessels?name=one", identified_asv().dump(), "application/json")->status,
            201);
  auto second = cli.Post("/v1/vessels?name=two", identified_asv().dump(), "application/json");
  ASSERT_TRUE(second);
  EXPECT_EQ(second->status, 413) << second->body;
  EXPECT_EQ(cli.Get("/v1/vessels/two")->status, 404);
  server.stop();
}

}  // namespace
}  // namespace waverley::server::testing
