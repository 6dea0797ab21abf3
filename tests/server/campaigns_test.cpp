// POST /v1/campaigns and the campaign endpoints, through the real server and HTTP client: a
// tiny campaign (the close example, inline and as a stored mission, 2 runs, fixed-margin and
// waverley) runs to done and serves the CLI's outputs, also after a restart; bad bodies are
// refused naming the field; vehicle tokens get 403; a full queue 503; stopping the server ends
// a long campaign at a run boundary and the next start queues it again. Every answer is checked
// against /openapi.json by the test client.
#include "test_server.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace waverley::server::testing {
namespace {

using CampaignJson = nlohmann::json;

// The close example with a small Monte Carlo budget, so that the waverley policy's plan takes
// well under a second (also under a sanitizer).
CampaignJson close_campaign_mission() {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-close.geojson");
  CampaignJson j = CampaignJson::parse(in);
  j["planner"] = {{"samples", 300},
                  {"scenarios", 100},
                  {"route_scenarios", 16},
                  {"fill_attempts", 0},
                  {"time_limit_s", 0.2}};
  return j;
}

CampaignJson tiny_campaign(CampaignJson missions) {
  return {{"missions", std::move(missions)},
          {"runs", 2},
          {"policies", {"fixed-margin", "waverley"}},
          {"seed", 3}};
}

// Polls the status (each poll waits up to 30 s server-side) until the campaign is done or
// failed; the last status.
CampaignJson campaign_wait_finished(httplib::Client& cli, const std::string& id) {
  CampaignJson last;
  for (int i = 0; i < 20; ++i) {
    auto r = cli.Get("/v1/campaigns/" + id + "?wait=30");
    if (!r || r->status != 200) {
      ADD_FAILURE() << "status poll failed";
      return last;
    }
    last = CampaignJson::parse(r->body);
    if (last["status"] == "done" || last["status"] == "failed") return last;
  }
  return last;
}

std::vector<std::string> csv_lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) out.push_back(line);
  }
  return out;
}

// The error answer's field, checking the status on the way.
std::string campaign_refusal_field(httplib::Client& cli, const CampaignJson& body, int status) {
  auto r = post(cli, "/v1/campaigns", body);
  if (!r) return "(no answer)";
  EXPECT_EQ(r->status, status) << body.dump().substr(0, 200) << " -> " << r->body;
  return CampaignJson::parse(r->body)["error"].value("field", "(none)");
}

TEST(CampaignApi, RunsATinyCampaignAndServesItsOutputsAlsoAfterARestart) {
  TempDb db;
  std::string id;
  std::vector<std::string> plots;
  std::string summary_before;
  {
    TestServer server(db.path());
    auto cli = server.client();
    const std::string stored = create_mission(cli, close_campaign_mission());
    CampaignJson body = tiny_campaign({close_campaign_mission(), {{"mission_id", stored}}});
    body["forecaster"] = "physics";  // the waverley policy's, as waverley campaign --forecaster
    auto created = post(cli, "/v1/campaigns", body);
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 202) << created->body;
    const CampaignJson c = CampaignJson::parse(created->body);
    id = c["id"];
    EXPECT_EQ(created->get_header_value("Location"), "/v1/campaigns/" + id);
    EXPECT_EQ(c["status"], "queued");
    EXPECT_EQ(c["runs_total"], 4);  // 2 missions x 2 runs
    // Both are the close example: the second gets a unique name.
    EXPECT_EQ(c["missions"], CampaignJson({"waverley-close", "waverley-close-2"}));

    const CampaignJson done = campaign_wait_finished(cli, id);
    ASSERT_EQ(done["status"], "done") << done.dump();
    EXPECT_EQ(done["progress"], 1.0);
    EXPECT_EQ(done["runs_done"], 4);
    EXPECT_TRUE(done["finished"].is_number());
    EXPECT_TRUE(done["error"].is_null());
    plots = done["plots"].get<std::vector<std::string>>();
    EXPECT_EQ(plots.size(), 4u);  // reward and stranded, per mission
    EXPECT_NE(std::find(plots.begin(), plots.end(), "waverley-close-2-stranded"), plots.end());

    auto summary = cli.Get("/v1/campaigns/" + id + "/summary");
    ASSERT_TRUE(summary);
    ASSERT_EQ(summary->status, 200);
    summary_before = summary->body;
    const CampaignJson s = CampaignJson::parse(summary->body);
    EXPECT_EQ(s["runs"], 2);
    EXPECT_EQ(s["seed"], 3);
    EXPECT_EQ(s["forecaster"], "physics");
    ASSERT_EQ(s["missions"].size(), 2u);
    for (const CampaignJson& m : s["missions"]) {
      ASSERT_EQ(m["policies"].size(), 2u);
      EXPECT_EQ(m["policies"][0]["policy"], "fixed-margin");
      EXPECT_EQ(m["policies"][1]["policy"], "waverley");
      EXPECT_EQ(m["policies"][1]["runs"], 2);
    }

    auto csv = cli.Get("/v1/campaigns/" + id + "/runs.csv");
    ASSERT_TRUE(csv);
    ASSERT_EQ(csv->status, 200);
    EXPECT_EQ(csv->get_header_value("Content-Type"), "text/csv");
    // A header, then runs x policies rows per mission.
    EXPECT_EQ(csv_lines(csv->body).size(), 1u + 2 * 2 * 2);

    for (const std::string& plot : plots) {
      auto svg = cli.Get("/v1/campaigns/" + id + "/plots/" + plot + ".svg");
      ASSERT_TRUE(svg);
      ASSERT_EQ(svg->status, 200) << plot;
      EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml");
      EXPECT_NE(svg->body.find("<svg"), std::string::npos) << plot;
    }
    auto unknown_plot = cli.Get("/v1/campaigns/" + id + "/plots/nothing.svg");
    ASSERT_TRUE(unknown_plot);
    EXPECT_EQ(unknown_plot->status, 404);

    auto events = cli.Get("/v1/campaigns/" + id + "/events?once=1");
    ASSERT_TRUE(events);
    ASSERT_EQ(events->status, 200);
    EXPECT_NE(events->body.find("event: progress"), std::string::npos);
    EXPECT_NE(events->body.find("\"status\":\"done\""), std::string::npos);
  }
  // Stored in SQLite: the next process serves the same outputs.
  TestServer again(db.path());
  auto cli = again.client();
  auto list = cli.Get("/v1/campaigns");
  ASSERT_TRUE(list);
  ASSERT_EQ(list->status, 200);
  const CampaignJson l = CampaignJson::parse(list->body);
  ASSERT_EQ(l["campaigns"].size(), 1u);
  EXPECT_EQ(l["campaigns"][0]["id"], id);
  EXPECT_EQ(l["campaigns"][0]["status"], "done");
  auto summary = cli.Get("/v1/campaigns/" + id + "/summary");
  ASSERT_TRUE(summary);
  EXPECT_EQ(summary->body, summary_before);
  auto svg = cli.Get("/v1/campaigns/" + id + "/plots/" + plots.front() + ".svg");
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200);
}

TEST(CampaignApi, RefusesBadBodiesNamingTheField) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) {
    c.max_campaign_runs = 5;
    c.max_campaign_missions = 2;
  });
  auto cli = server.client();
  const CampaignJson mission = close_campaign_mission();
  const auto with = [&](const std::string& key, CampaignJson value) {
    CampaignJson body = tiny_campaign({mission});
    body[key] = std::move(value);
    return body;
  };
  EXPECT_EQ(campaign_refusal_field(cli, with("policies", {"waverley", "optimal"}), 400),
            "/policies/1");
  EXPECT_EQ(campaign_refusal_field(cli, with("policies", {"paper", "paper"}), 400), "/policies/1");
  EXPECT_EQ(campaign_refusal_field(cli, with("policies", CampaignJson::array()), 400), "/policies");
  EXPECT_EQ(campaign_refusal_field(cli, with("runs", 0), 400), "/runs");
  EXPECT_EQ(campaign_refusal_field(cli, with("runs", 1.5), 400), "/runs");
  EXPECT_EQ(campaign_refusal_field(cli, with("runs", 6), 413), "/runs");  // over the cap of 5
  EXPECT_EQ(campaign_refusal_field(cli, with("weather", "stormy"), 400), "/weather");
  EXPECT_EQ(campaign_refusal_field(cli, with("seed", -1), 400), "/seed");
  EXPECT_EQ(campaign_refusal_field(cli, with("battery_margin", -0.1), 400), "/battery_margin");
  // Within the bound but more than the battery holds: the close mission's budget is a fourteenth
  // of a full battery.
  EXPECT_EQ(campaign_refusal_field(cli, with("battery_margin", 14), 400), "/battery_margin");
  // An environment block is parsed as a mission's, under /weather.
  EXPECT_EQ(campaign_refusal_field(cli, with("weather", {{"wind", {{"speed_mps", -1}}}}), 400),
            "/weather/wind/speed_mps");
  EXPECT_EQ(campaign_refusal_field(cli, with("forecaster", "/etc/model.json"), 400), "/forecaster");
  EXPECT_EQ(campaign_refusal_field(cli, with("rnus", 2), 400), "/rnus");
  EXPECT_EQ(campaign_refusal_field(cli, with("missions", CampaignJson::array()), 400), "/missions");
  EXPECT_EQ(campaign_refusal_field(cli, with("missions", {mission, mission, mission}), 413),
            "/missions");
  EXPECT_EQ(
      campaign_refusal_field(cli, with("missions", {{{"mission_id", "no-such-mission"}}}), 404),
      "/missions/0/mission_id");
  CampaignJson broken = mission;
  broken["features"][1]["properties"]["reward"] = -1;
  EXPECT_EQ(campaign_refusal_field(cli, with("missions", {mission, broken}), 400),
            "/missions/1/features/1/properties/reward");
  CampaignJson no_runs = tiny_campaign({mission});
  no_runs.erase("runs");
  EXPECT_EQ(campaign_refusal_field(cli, no_runs, 400), "/runs");
  // Nothing was stored.
  auto list = cli.Get("/v1/campaigns");
  ASSERT_TRUE(list);
  EXPECT_EQ(CampaignJson::parse(list->body)["campaigns"].size(), 0u);
  auto unknown = cli.Get("/v1/campaigns/nope");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  auto unknown_summary = cli.Get("/v1/campaigns/nope/summary");
  ASSERT_TRUE(unknown_summary);
  EXPECT_EQ(unknown_summary->status, 404);
}

TEST(CampaignApi, VehicleTokensGet403Everywhere) {
  TempDb db;
  TestServer server(db.path());
  auto vehicle = server.client(kVehicleToken);
  auto create = post(vehicle, "/v1/campaigns", tiny_campaign({close_campaign_mission()}));
  ASSERT_TRUE(create);
  EXPECT_EQ(create->status, 403);
  for (const char* path :
       {"/v1/campaigns", "/v1/campaigns/x", "/v1/campaigns/x/summary", "/v1/campaigns/x/runs.csv",
        "/v1/campaigns/x/plots/x-reward.svg", "/v1/campaigns/x/events?once=1"}) {
    auto r = vehicle.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 403) << path;
  }
  auto list = server.client().Get("/v1/campaigns");
  ASSERT_TRUE(list);
  EXPECT_EQ(CampaignJson::parse(list->body)["campaigns"].size(),
            0u);  // the vehicle's POST stored nothing
}

TEST(CampaignApi, AFullQueueIs503WithRetryAfter) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.campaign_queue = 0; });
  auto cli = server.client();
  auto r = post(cli, "/v1/campaigns", tiny_campaign({close_campaign_mission()}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 503);
  EXPECT_EQ(CampaignJson::parse(r->body)["error"]["code"], "queue_full");
  EXPECT_FALSE(r->get_header_value("Retry-After").empty());
}

// CampaignOptions::cancel at work: stop() returns after the run in flight, not after 1000.
TEST(CampaignApi, StoppingTheServerEndsALongCampaignAndTheNextStartQueuesItAgain) {
  TempDb db;
  const auto one_thread = [](ServerConfig& c) { c.campaign_threads = 1; };
  CampaignJson body = tiny_campaign({close_campaign_mission()});
  body["runs"] = 1000;
  body["policies"] = {"fixed-margin"};
  std::string id;
  {
    TestServer server(db.path(), one_thread);
    auto cli = server.client();
    auto created = post(cli, "/v1/campaigns", body);
    ASSERT_TRUE(created);
    ASSERT_EQ(created->status, 202) << created->body;
    id = CampaignJson::parse(created->body)["id"];
    CampaignJson status;
    for (int i = 0; i < 6000; ++i) {
      auto r = cli.Get("/v1/campaigns/" + id);
      ASSERT_TRUE(r);
      status = CampaignJson::parse(r->body);
      if (status["runs_done"].get<int>() >= 1) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    ASSERT_EQ(status["status"], "running") << status.dump();
    server.stop();  // would fly the other runs first without the cancel hook
  }
  TestServer again(db.path(), one_thread);
  auto cli = again.client();
  auto r = cli.Get("/v1/campaigns/" + id);
  ASSERT_TRUE(r);
  const CampaignJson status = CampaignJson::parse(r->body);
  // Queued again on start (and maybe started), from its first run: never done.
  EXPECT_TRUE(status["status"] == "queued" || status["status"] == "running") << status.dump();
  EXPECT_LT(status["runs_done"].get<int>(), 1000);
  EXPECT_TRUE(status["finished"].is_null());
}

// The new options are checked with the others (ServerConfig::validate), named by their flag.
TEST(CampaignApi, BadCampaignOptionsAreRefusedNamingTheFlag) {
  const auto refused = [](void (*tweak)(ServerConfig&)) -> std::string {
    ServerConfig c;
    tweak(c);
    try {
      c.validate();
    } catch (const Error& e) {
      return e.field();
    }
    return "(accepted)";
  };
  EXPECT_EQ(refused([](ServerConfig& c) { c.campaign_workers = 0; }), "--campaign-workers");
  EXPECT_EQ(refused([](ServerConfig& c) { c.campaign_threads = 0; }), "--campaign-threads");
  EXPECT_EQ(refused([](ServerConfig& c) { c.max_campaign_runs = 0; }), "--max-campaign-runs");
  EXPECT_EQ(refused([](ServerConfig& c) { c.max_campaign_missions = 0; }),
            "--max-campaign-missions");
  EXPECT_EQ(refused([](ServerConfig& c) { c.campaign_queue = 0; }), "(accepted)");
}

}  // namespace
}  // namespace waverley::server::testing
