// Vehicle telemetry over real HTTP into the real SQLite store: roundtrip, since/limit paging,
// idempotent re-sends, the auth and lookup errors, field-named validation errors, the batch
// limit, and acknowledged samples surviving a SIGKILL.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace waverley::server::testing {
namespace {

std::string telemetry_path(const std::string& mission, const std::string& vehicle = "asv-1") {
  return "/v1/missions/" + mission + "/vehicles/" + vehicle + "/telemetry";
}

nlohmann::json sample(double t) {
  const double since_start = std::fmod(t, 1000.0);
  return {{"t", t},
          {"lat", -41.431043 + 1e-6 * since_start},
          {"lon", 147.188485},
          {"x", 0.0},
          {"y", 0.7 * since_start},
          {"heading_deg", 0.0},
          {"speed_mps", 0.7},
          {"power_w", 115.0},
          {"energy_j", 115.0 * since_start},
          {"voltage_v", 24.8},
          {"forecast",
           {{"horizon_s", 30.0}, {"energy_j", 3450.0}, {"low_j", 3100.0}, {"high_j", 3900.0}}},
          {"survival", {{"b", 0.99}, {"p", 0.97}, {"t", nullptr}}},
          {"mode", "transit"},
          {"task", "m1"}};
}

nlohmann::json batch(double from, int n) {
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i < n; ++i) samples.push_back(sample(from + i));
  return {{"samples", samples}};
}

class Telemetry : public ::testing::Test {
 protected:
  TempDb db;
  TestServer server{db.path()};
  httplib::Client op = server.client();
  httplib::Client vehicle = server.client(kVehicleToken);
  std::string id = create_mission(op);
};

TEST_F(Telemetry, PostThenGetRoundtrip) {
  nlohmann::json body = batch(1'700'000'000.0, 3);
  body["samples"][1]["events"] = {{{"kind", "obstacle"}, {"range_m", 4.5}}};
  auto r = post(vehicle, telemetry_path(id), body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  const auto ack = body_json(r);
  EXPECT_EQ(ack["accepted"], 3);
  EXPECT_EQ(ack["duplicates"], 0);
  EXPECT_EQ(ack["last_t"], 1'700'000'002.0);

  auto got = op.Get(telemetry_path(id));
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200) << got->body;
  const auto page = body_json(got);
  ASSERT_EQ(page["samples"].size(), 3u);
  EXPECT_FALSE(page["more"].get<bool>());
  // Served exactly as validated, events included.
  EXPECT_EQ(page["samples"][0], body["samples"][0]);
  EXPECT_EQ(page["samples"][1], body["samples"][1]);
  EXPECT_EQ(page["samples"][1]["events"][0]["range_m"], 4.5);
  EXPECT_TRUE(page["samples"][0]["survival"]["t"].is_null());

  // The vehicle reads its own telemetry too.
  auto own = vehicle.Get(telemetry_path(id));
  ASSERT_TRUE(own);
  EXPECT_EQ(own->status, 200);
}

TEST_F(Telemetry, SinceFiltersAndLimitBounds) {
  // Posted out of order: the store serves ascending t.
  nlohmann::json body = batch(100.0, 10);
  std::reverse(body["samples"].begin(), body["samples"].end());
  auto r = post(op, telemetry_path(id), body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(body_json(r)["last_t"], 109.0);

  auto after = op.Get(telemetry_path(id) + "?since=104");
  ASSERT_TRUE(after);
  ASSERT_EQ(after->status, 200) << after->body;
  const auto samples = body_json(after)["samples"];
  ASSERT_EQ(samples.size(), 5u);  // strictly after 104
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i]["t"], 105.0 + static_cast<double>(i));
  }

  auto limited = op.Get(telemetry_path(id) + "?since=100.5&limit=3");
  ASSERT_TRUE(limited);
  const auto page = body_json(limited);
  ASSERT_EQ(page["samples"].size(), 3u);
  EXPECT_EQ(page["samples"][0]["t"], 101.0);
  EXPECT_EQ(page["samples"][2]["t"], 103.0);
  EXPECT_TRUE(page["more"].get<bool>());
  // Paging on the last t reaches the end.
  auto rest = op.Get(telemetry_path(id) + "?since=103&limit=100");
  ASSERT_TRUE(rest);
  EXPECT_EQ(body_json(rest)["samples"].size(), 6u);
  EXPECT_FALSE(body_json(rest)["more"].get<bool>());

  for (const char* bad : {"?since=abc", "?since=", "?limit=0", "?limit=-3", "?limit=2x"}) {
    auto e = op.Get(telemetry_path(id) + bad);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->status, 400) << bad;
    const std::string field = body_json(e)["error"]["field"];
    EXPECT_EQ(field[0], '?') << bad;
  }
}

TEST_F(Telemetry, ResentBatchIsIdempotent) {
  const nlohmann::json body = batch(500.0, 20);
  auto first = post(vehicle, telemetry_path(id), body);
  ASSERT_TRUE(first);
  ASSERT_EQ(first->status, 200) << first->body;
  EXPECT_EQ(body_json(first)["accepted"], 20);

  // The vehicle lost the answer and sends the buffer again, now with 5 newer samples.
  nlohmann::json again = batch(500.0, 25);
  again["samples"][3]["mode"] = "changed";  // the first copy of a t wins
  auto second = post(vehicle, telemetry_path(id), again);
  ASSERT_TRUE(second);
  ASSERT_EQ(second->status, 200) << second->body;
  const auto ack = body_json(second);
  EXPECT_EQ(ack["accepted"], 5);
  EXPECT_EQ(ack["duplicates"], 20);
  EXPECT_EQ(ack["last_t"], 524.0);

  auto got = op.Get(telemetry_path(id) + "?limit=10000");
  ASSERT_TRUE(got);
  const auto samples = body_json(got)["samples"];
  ASSERT_EQ(samples.size(), 25u);
  EXPECT_EQ(samples[3]["mode"], "transit");
}

TEST_F(Telemetry, AuthAndLookups) {
  const nlohmann::json body = batch(1.0, 1);
  // Another vehicle's path with asv-1's token: 403, whether or not that vehicle or mission
  // exists (checked before any lookup).
  for (const std::string& path :
       {telemetry_path(id, "asv-2"), telemetry_path("no-such-mission", "asv-2")}) {
    auto r = post(vehicle, path, body);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 403) << path;
    auto g = vehicle.Get(path);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->status, 403) << path;
  }
  auto no_token = server.client("");
  auto r401 = post(no_token, telemetry_path(id), body);
  ASSERT_TRUE(r401);
  EXPECT_EQ(r401->status, 401);

  auto unknown_mission = post(vehicle, telemetry_path("0123456789abcdef"), body);
  ASSERT_TRUE(unknown_mission);
  EXPECT_EQ(unknown_mission->status, 404);
  EXPECT_EQ(body_json(unknown_mission)["error"]["code"], "not_found");
  auto unknown_vehicle = post(op, telemetry_path(id, "asv-9"), body);
  ASSERT_TRUE(unknown_vehicle);
  EXPECT_EQ(unknown_vehicle->status, 404);
  auto get_unknown = op.Get(telemetry_path(id, "asv-9"));
  ASSERT_TRUE(get_unknown);
  EXPECT_EQ(get_unknown->status, 404);

  auto put = op.Put(telemetry_path(id), body.dump(), "application/json");
  ASSERT_TRUE(put);
  EXPECT_EQ(put->status, 405);
}

TEST_F(Telemetry, BadSamplesNameTheField) {
  struct Case {
    std::string what;
    std::function<void(nlohmann::json&)> edit;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"t missing", [](auto& b) { b["samples"][2].erase("t"); }, "/samples/2/t"},
      {"t a string", [](auto& b) { b["samples"][3]["t"] = "now"; }, "/samples/3/t"},
      {"t negative", [](auto& b) { b["samples"][0]["t"] = -1; }, "/samples/0/t"},
      {"lat over 90", [](auto& b) { b["samples"][1]["lat"] = 91.0; }, "/samples/1/lat"},
      {"lon over 180", [](auto& b) { b["samples"][1]["lon"] = -180.5; }, "/samples/1/lon"},
      {"lat without lon", [](auto& b) { b["samples"][0].erase("lon"); }, "/samples/0/lon"},
      {"y without x", [](auto& b) { b["samples"][0].erase("x"); }, "/samples/0/x"},
      {"survival over 1", [](auto& b) { b["samples"][1]["survival"]["b"] = 1.5; },
       "/samples/1/survival/b"},
      {"survival unknown key", [](auto& b) { b["samples"][1]["survival"]["q"] = 0.5; },
       "/samples/1/survival/q"},
      {"negative energy", [](auto& b) { b["samples"][2]["energy_j"] = -3.0; },
       "/samples/2/energy_j"},
      {"voltage over 1000", [](auto& b) { b["samples"][2]["voltage_v"] = 1e4; },
       "/samples/2/voltage_v"},
      {"forecast without horizon", [](auto& b) { b["samples"][1]["forecast"].erase("horizon_s"); },
       "/samples/1/forecast/horizon_s"},
      {"forecast horizon 0", [](auto& b) { b["samples"][1]["forecast"]["horizon_s"] = 0.0; },
       "/samples/1/forecast/horizon_s"},
      {"forecast low without high", [](auto& b) { b["samples"][1]["forecast"].erase("high_j"); },
       "/samples/1/forecast/high_j"},
      {"forecast band upside down", [](auto& b) { b["samples"][1]["forecast"]["low_j"] = 4e3; },
       "/samples/1/forecast/low_j"},
      {"negative speed", [](auto& b) { b["samples"][2]["speed_mps"] = -0.1; },
       "/samples/2/speed_mps"},
      {"heading over 360", [](auto& b) { b["samples"][2]["heading_deg"] = 400; },
       "/samples/2/heading_deg"},
      {"psi_rad refused", [](auto& b) { b["samples"][2]["psi_rad"] = 1.0; }, "/samples/2/psi_rad"},
      {"misspelt key", [](auto& b) { b["samples"][3]["speed_mp"] = 1.0; }, "/samples/3/speed_mp"},
      {"mode a number", [](auto& b) { b["samples"][0]["mode"] = 3; }, "/samples/0/mode"},
      {"task empty", [](auto& b) { b["samples"][0]["task"] = ""; }, "/samples/0/task"},
      {"event without kind",
       [](auto& b) {
         b["samples"][1]["events"] = {{{"x", 1}}};
       },
       "/samples/1/events/0/kind"},
      {"event not an object",
       [](auto& b) {
         b["samples"][1]["events"] = {{{"kind", "a"}}, 5};
       },
       "/samples/1/events/1"},
      {"event with reserved key",
       [](auto& b) {
         b["samples"][1]["events"] = {{{"kind", "a"}, {"vehicle", "asv-2"}}};
       },
       "/samples/1/events/0/vehicle"},
      {"sample not an object", [](auto& b) { b["samples"][2] = 17; }, "/samples/2"},
      {"samples not an array",
       [](auto& b) {
         b["samples"] = {{"t", 1}};
       },
       "/samples"},
      {"samples missing", [](auto& b) { b.erase("samples"); }, "/samples"},
      {"unknown top-level key", [](auto& b) { b["vehicle"] = "asv-1"; }, "/vehicle"},
  };
  for (const Case& c : cases) {
    nlohmann::json body = batch(10.0, 4);
    c.edit(body);
    auto r = post(vehicle, telemetry_path(id), body);
    ASSERT_TRUE(r) << c.what;
    EXPECT_EQ(r->status, 400) << c.what << ": " << r->body;
    const auto e = body_json(r)["error"];
    EXPECT_EQ(e["field"], c.field) << c.what << ": " << r->body;
    EXPECT_FALSE(e["message"].get<std::string>().empty()) << c.what;
  }
  auto not_json = vehicle.Post(telemetry_path(id), "{\"samples\": [", "application/json");
  ASSERT_TRUE(not_json);
  EXPECT_EQ(not_json->status, 400);
  EXPECT_EQ(body_json(not_json)["error"]["code"], "parse_error");

  // A rejected batch stores nothing, not even its valid samples.
  auto got = op.Get(telemetry_path(id));
  ASSERT_TRUE(got);
  EXPECT_TRUE(body_json(got)["samples"].empty()) << got->body;

  // Optional fields really are optional, and an empty batch is a no-op.
  auto minimal = post(vehicle, telemetry_path(id), {{"samples", {{{"t", 0}}}}});
  ASSERT_TRUE(minimal);
  EXPECT_EQ(minimal->status, 200) << minimal->body;
  auto empty = post(vehicle, telemetry_path(id), {{"samples", nlohmann::json::array()}});
  ASSERT_TRUE(empty);
  ASSERT_EQ(empty->status, 200) << empty->body;
  EXPECT_EQ(body_json(empty)["accepted"], 0);
  EXPECT_TRUE(body_json(empty)["last_t"].is_null());
}

TEST_F(Telemetry, OversizeBatchIs413AndServerKeepsServing) {
  nlohmann::json samples = nlohmann::json::array();
  for (int i = 0; i < 3601; ++i) samples.push_back({{"t", i}});
  auto r = post(vehicle, telemetry_path(id), {{"samples", samples}});
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_EQ(body_json(r)["error"]["code"], "too_large");
  EXPECT_EQ(body_json(r)["error"]["field"], "/samples");

  // Events: at most 100 per sample, 1000 per batch, 4096 bytes each.
  const nlohmann::json event = {{"kind", "note"}};
  nlohmann::json many = batch(0.0, 11);
  for (auto& s : many["samples"]) s["events"] = nlohmann::json::array();
  for (int i = 0; i < 101; ++i) many["samples"][0]["events"].push_back(event);
  auto per_sample = post(vehicle, telemetry_path(id), many);
  ASSERT_TRUE(per_sample);
  EXPECT_EQ(per_sample->status, 413);
  EXPECT_EQ(body_json(per_sample)["error"]["field"], "/samples/0/events");
  many["samples"][0]["events"].erase(100);
  for (int k = 1; k < 11; ++k) {
    for (int i = 0; i < 100; ++i) many["samples"][k]["events"].push_back(event);
  }
  auto per_batch = post(vehicle, telemetry_path(id), many);
  ASSERT_TRUE(per_batch);
  EXPECT_EQ(per_batch->status, 413);
  EXPECT_EQ(body_json(per_batch)["error"]["field"], "/samples/10/events");
  nlohmann::json big = batch(0.0, 1);
  big["samples"][0]["events"] = {{{"kind", "blob"}, {"text", std::string(5000, 'x')}}};
  auto too_big = post(vehicle, telemetry_path(id), big);
  ASSERT_TRUE(too_big);
  EXPECT_EQ(too_big->status, 413);
  EXPECT_EQ(body_json(too_big)["error"]["field"], "/samples/0/events/0");

  samples.erase(samples.begin());  // 3600 is the limit itself
  auto ok = post(vehicle, telemetry_path(id), {{"samples", samples}});
  ASSERT_TRUE(ok);
  ASSERT_EQ(ok->status, 200) << ok->body;
  EXPECT_EQ(body_json(ok)["accepted"], 3600);
}

TEST_F(Telemetry, EventsAnnounceNewSamplesOnly) {
  nlohmann::json body = batch(200.0, 3);
  body["samples"][0]["events"] = {{{"kind", "low_battery"}, {"level", 0.2}}};
  auto r = post(vehicle, telemetry_path(id), body);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  // Re-sent: nothing new to announce. An older buffer: no "telemetry" event either.
  ASSERT_EQ(post(vehicle, telemetry_path(id), body)->status, 200);
  ASSERT_EQ(post(vehicle, telemetry_path(id), batch(50.0, 2))->status, 200);

  auto events = op.Get("/v1/missions/" + id + "/events?once=1");
  ASSERT_TRUE(events);
  ASSERT_EQ(events->status, 200);
  const std::string& text = events->body;
  std::size_t vehicle_events = 0;
  std::size_t telemetry_events = 0;
  for (std::size_t pos = 0; (pos = text.find("event: ", pos)) != std::string::npos; ++pos) {
    const std::string type = text.substr(pos + 7, text.find('\n', pos) - pos - 7);
    if (type == "vehicle_event") ++vehicle_events;
    if (type == "telemetry") ++telemetry_events;
  }
  EXPECT_EQ(vehicle_events, 1u) << text;
  EXPECT_EQ(telemetry_events, 1u) << text;
  EXPECT_NE(text.find(R"("kind":"low_battery")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("t":200.0,"vehicle":"asv-1")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("t":202.0)"), std::string::npos) << text;
}

TEST(TelemetrySigkill, AcknowledgedSamplesSurviveARestart) {
  TempDb db;
  ForkedServer child(db.path());
  ASSERT_TRUE(child.started());
  httplib::Client cli = child.client();
  const std::string id = create_mission(cli);
  std::size_t acknowledged = 0;
  for (int b = 0; b < 5; ++b) {
    auto r = post(cli, telemetry_path(id), batch(1000.0 + 100.0 * b, 50));
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    acknowledged += body_json(r)["accepted"].get<std::size_t>();
  }
  ASSERT_EQ(acknowledged, 250u);

  ASSERT_TRUE(child.kill_hard());

  TestServer again(db.path());
  auto got = again.client().Get(telemetry_path(id) + "?limit=10000");
  ASSERT_TRUE(got);
  ASSERT_EQ(got->status, 200) << got->body;
  const auto samples = body_json(got)["samples"];
  ASSERT_EQ(samples.size(), acknowledged);
  EXPECT_EQ(samples[0], sample(1000.0));
  EXPECT_EQ(samples.back(), sample(1449.0));
  // Deduplication holds across the restart too.
  auto vehicle = again.client(kVehicleToken);
  auto resent = post(vehicle, telemetry_path(id), batch(1400.0, 50));
  ASSERT_TRUE(resent);
  EXPECT_EQ(body_json(resent)["duplicates"], 50);
}

}  // namespace
}  // namespace waverley::server::testing
