// Issue 11 part 7: the agent flies a real mission (the onboard agent, the simulated plant, the
// HTTP link, a real server on loopback) through a fault-injecting TCP proxy
// (tests/support/fault_proxy.hpp; this machine has no netem) with 30 % loss, 500 ms latency each
// way, or a 10 s blackout mid-mission. Paced at 100x real time, as the acceptance scenarios are,
// so that the link's wall-clock periods and the agent's clock keep their proportions. Checked:
//  - the control loop never waits on the network: it keeps ticking while nothing answers;
//  - every telemetry sample the agent produced is stored once, in order, nothing missing;
//  - each replan request_id made one plan version at most, however often it was sent: every
//    plan version after the first belongs to exactly one of the agent's request_ids.
#include "../support/fault_proxy.hpp"
#include "link_fixture.hpp"
#include "waverley/agent/agent.hpp"
#include "waverley/agent/agent_runner.hpp"
#include "waverley/agent/onboard_plan.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/plant.hpp"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <thread>

namespace waverley::agent::testing {
namespace {

using waverley::testing::Direction;
using waverley::testing::FaultProxy;
using waverley::testing::LossOptions;

constexpr double kSpeedup = 100.0;

// Passes everything to the HTTP link and keeps what the agent gave it: the telemetry t's in
// order, every replan body sent (retries included), and the ticks (set_position is called once
// a tick). Calls come from the agent's thread; the counters are read from the test's.
class TapLink : public ShoreLink {
 public:
  explicit TapLink(ShoreLink& inner) : inner_(inner) {}

  void set_position(const Eigen::Vector2d& p) override {
    ++ticks;
    inner_.set_position(p);
  }
  void start_plan_fetch() override { inner_.start_plan_fetch(); }
  std::optional<LinkReply> poll_plan() override { return inner_.poll_plan(); }
  void start_replan(const nlohmann::json& request) override {
    {
      std::lock_guard lock(mutex_);
      replans_.push_back(request);
    }
    if (on_replan) on_replan();
    inner_.start_replan(request);
  }
  std::optional<LinkReply> poll_replan() override { return inner_.poll_replan(); }
  void queue_telemetry(nlohmann::json sample) override {
    {
      std::lock_guard lock(mutex_);
      sample_ts_.push_back(sample.at("t").get<double>());
    }
    inner_.queue_telemetry(std::move(sample));
  }
  std::size_t telemetry_backlog() const override { return inner_.telemetry_backlog(); }
  std::vector<nlohmann::json> take_commands() override { return inner_.take_commands(); }
  bool flush(double timeout_s) override { return inner_.flush(timeout_s); }

  std::vector<double> sample_ts() const {
    std::lock_guard lock(mutex_);
    return sample_ts_;
  }
  std::vector<nlohmann::json> replans() const {
    std::lock_guard lock(mutex_);
    return replans_;
  }

  std::atomic<std::uint64_t> ticks{0};
  std::function<void()> on_replan;  // on the agent's thread, before the request goes out

 private:
  ShoreLink& inner_;
  mutable std::mutex mutex_;
  std::vector<double> sample_ts_;
  std::vector<nlohmann::json> replans_;
};

class LinkFaults : public ::testing::Test {
 protected:
  // The medium example planned as the trial's (paper mode), flown in gusts with delta_p 0.85:
  // the supervisor asks for a replan mid-mission (acceptance scenario B).
  void SetUp() override {
    server_ = std::make_unique<TestServer>(db_.path());
    std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) +
                     "/examples/missions/waverley-medium.geojson");
    nlohmann::json m = nlohmann::json::parse(in);
    m["planner"] = {{"mode", "paper"},
                    {"samples", 1000},
                    {"scenarios", 500},
                    {"route_scenarios", 48},
                    {"time_limit_s", 0.5}};
    mission_ = server::testing::post_and_wait(*server_, m);
    ASSERT_FALSE(HasFailure());
    proxy_ = std::make_unique<FaultProxy>(server_->port(), 11);
  }

  HttpLinkOptions link_options() const {
    HttpLinkOptions o;
    o.server_url = proxy_->url();
    o.token = kVehicleToken;
    o.mission = mission_;
    o.vehicle = "asv-1";
    o.request_timeout_s = request_timeout_s_;
    o.telemetry_period_s = 1.0 / kSpeedup;
    o.command_poll_period_s = 0.05;
    o.log = [](const std::string& line) { std::cerr << "link: " << line << "\n"; };
    return o;
  }

  static AgentOptions agent_options() {
    AgentOptions o;
    o.delta_p = 0.85;
    // Agent seconds: 30 s of wall time at 100x, so that a replan is retried through the faults
    // (a 10 s blackout included) rather than given up.
    o.replan_timeout_s = 3000.0;
    return o;
  }

  struct Flight {
    AgentSummary summary;
    std::vector<double> sent_ts;
    std::vector<nlohmann::json> replans;  // every attempt, retries included
    double wall_s = 0.0;
    std::uint64_t ticks = 0;
    bool flushed = false;
  };

  // Flies the vehicle's plan to the end through the proxy. `during(tap, done)` runs on this
  // thread while the agent flies on another; `done` turns true when the run is over. `on_replan`
  // runs on the agent's thread as each replan attempt goes out.
  Flight fly(const std::function<void(TapLink&, const std::atomic<bool>&)>& during = {},
             std::function<void()> on_replan = {}) {
    const protocol::Vessel vessel =
        protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
    auto fetched =
        server_->client(kVehicleToken).Get("/v1/missions/" + mission_ + "/vehicles/asv-1/plan");
    EXPECT_TRUE(fetched);
    const nlohmann::json document = body_json(fetched);
    HttpShoreLink http(link_options());
    TapLink tap(http);
    tap.on_replan = std::move(on_replan);  // before the agent's thread reads it
    const OnboardPlan plan = parse_onboard_plan(document);
    const Eigen::Vector3d pose = launch_pose(plan);
    simulation::PlantOptions po;
    po.seed = 5;
    po.weather.wind_speed_mps = 5.0;
    po.weather.wind_from_deg = 250.0;
    po.weather.gust_std_mps = 1.5;
    po.initial_x_m = pose.x();
    po.initial_y_m = pose.y();
    po.initial_psi_rad = pose.z();
    simulation::SimulatedPlant plant(vessel, po);
    AgentOptions ao = agent_options();
    ao.shore_range_m = 0.0;  // the faults are the proxy's, not the range model's
    Agent onboard(vessel, document, plant, tap, ao);
    RunOptions run;
    run.speedup = kSpeedup;
    run.max_duration_s = 3600;
    std::atomic<bool> done{false};
    const auto start = std::chrono::steady_clock::now();
    std::thread flying([&] {
      run_agent(onboard, run);
      done = true;
    });
    if (during) during(tap, done);
    flying.join();
    Flight f;
    f.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The faults stay on: delivery after the mission goes through them too.
    f.flushed = tap.flush(60.0);
    f.summary = onboard.summary();
    f.sent_ts = tap.sample_ts();
    f.replans = tap.replans();
    f.ticks = tap.ticks;
    return f;
  }

  std::vector<double> stored_ts() const {
    auto r = server_->client().Get("/v1/missions/" + mission_ +
                                   "/vehicles/asv-1/telemetry?limit=100000");
    EXPECT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    std::vector<double> out;
    const nlohmann::json page = body_json(r);  // kept: the loop below reads into it
    EXPECT_FALSE(page["more"].get<bool>());
    for (const auto& s : page["samples"]) out.push_back(s.at("t").get<double>());
    return out;
  }

  void expect_every_sample_once(const Flight& f) const {
    EXPECT_TRUE(f.flushed) << "telemetry not delivered after the mission";
    EXPECT_EQ(f.summary.telemetry_samples, f.sent_ts.size());
    const std::vector<double> stored = stored_ts();
    // Stored ascending by t; the agent's t's ascend too: equal lists mean no gap, no double.
    EXPECT_EQ(stored.size(), f.sent_ts.size());
    EXPECT_TRUE(stored == f.sent_ts) << "stored " << stored.size() << ", sent " << f.sent_ts.size();
  }

  // The latest plan version V, then each distinct request the agent sent, sent again directly:
  // one the server has seen is answered from its store (Idempotent-Replay) with the version it
  // made. Those versions must be 2..V, each once: no request_id made two versions, and no version
  // came from anywhere else. Returns request_id -> version.
  std::map<std::string, int> expect_one_version_per_request(const Flight& f) const {
    auto status = server_->client().Get("/v1/missions/" + mission_);
    EXPECT_TRUE(status);
    const int latest = body_json(status)["plan_version"].get<int>();
    std::map<std::string, nlohmann::json> distinct;
    for (const auto& r : f.replans) {
      const std::string id = r.at("request_id");
      if (const auto it = distinct.find(id); it != distinct.end()) {
        EXPECT_EQ(it->second, r) << "a retry changed the request " << id;
      }
      distinct.emplace(id, r);
    }
    std::map<std::string, int> version_of;
    std::multiset<int> versions;
    auto vehicle = server_->client(kVehicleToken);
    for (const auto& [id, body] : distinct) {
      auto r = vehicle.Post("/v1/missions/" + mission_ + "/vehicles/asv-1/replan", body.dump(),
                            "application/json");
      EXPECT_TRUE(r);
      if (!r) continue;
      EXPECT_EQ(r->status, 200) << r->body;
      if (r->get_header_value("Idempotent-Replay") != "true") continue;  // never reached it
      const int v = body_json(r)["plan_version"].get<int>();
      version_of[id] = v;
      versions.insert(v);
    }
    std::multiset<int> expected;
    for (int v = 2; v <= latest; ++v) expected.insert(v);
    EXPECT_EQ(versions, expected) << "latest plan version " << latest << ", " << distinct.size()
                                  << " request_ids";
    return version_of;
  }

  // What the run did, in the test's XML output (for the record, not asserted).
  void record(const Flight& f) const {
    const auto c = proxy_->counters();
    RecordProperty("wall_s", std::to_string(f.wall_s));
    RecordProperty("agent_s", std::to_string(f.summary.duration_s));
    RecordProperty("ticks", std::to_string(f.ticks));
    RecordProperty("samples", std::to_string(f.sent_ts.size()));
    RecordProperty("replan_attempts", std::to_string(f.replans.size()));
    RecordProperty("replans_received", std::to_string(f.summary.replans));
    RecordProperty("proxy", "connections " + std::to_string(c.connections) + ", chunks " +
                                std::to_string(c.chunks) + ", delayed " +
                                std::to_string(c.chunks_delayed) + ", resets " +
                                std::to_string(c.resets) + ", in blackout " +
                                std::to_string(c.blackout_connections));
  }

  TempDb db_;
  std::unique_ptr<TestServer> server_;
  std::unique_ptr<FaultProxy> proxy_;
  std::string mission_;
  // Longer than a 500 ms-each-way round trip, and than a few retransmission timeouts.
  double request_timeout_s_ = 3.0;
};

TEST_F(LinkFaults, ThirtyPercentLoss) {
  proxy_->set_loss({0.3, 0.01});
  // Shorter than a run of retransmission timeouts (0.2 + 0.4 + 0.8 s): some requests time out
  // at the link while the server still gets them, and are sent again (replans and telemetry
  // batches alike), which is what the once-only checks are about.
  request_timeout_s_ = 1.0;
  const Flight f = fly();
  const auto c = proxy_->counters();
  record(f);
  EXPECT_GT(c.chunks_delayed, 0u);
  EXPECT_GT(c.chunks, c.chunks_delayed);
  EXPECT_TRUE(f.summary.returned_home) << f.summary.to_json().dump();
  // A loop that waited out the stalls would tick a few times per wall second; it ticks ~2000.
  EXPECT_GT(static_cast<double>(f.ticks) / f.wall_s, 200.0)
      << f.ticks << " ticks in " << f.wall_s << " s";
  expect_every_sample_once(f);
  ASSERT_FALSE(f.replans.empty()) << "no replan asked: the scenario no longer exercises one";
  expect_one_version_per_request(f);
}

TEST_F(LinkFaults, FiveHundredMillisecondsEachWay) {
  proxy_->set_latency(500.0);
  const Flight f = fly();
  record(f);
  EXPECT_TRUE(f.summary.returned_home) << f.summary.to_json().dump();
  // Every exchange takes at least a second here: a loop that waited for its telemetry posts
  // (one per 20 ticks) would tick at most ~20 times per wall second; it ticks ~2000.
  EXPECT_GT(static_cast<double>(f.ticks) / f.wall_s, 200.0)
      << f.ticks << " ticks in " << f.wall_s << " s";
  expect_every_sample_once(f);
  ASSERT_FALSE(f.replans.empty());
  expect_one_version_per_request(f);
}

TEST_F(LinkFaults, TenSecondBlackoutWhenTheReplanGoesOut) {
  std::atomic<bool> dark{false};
  std::uint64_t ticks_before = 0, ticks_after = 0;
  bool ended_in_blackout = false;
  // The link goes dead as the first replan request leaves: the request and its retries are
  // held, then delivered together when the link comes back.
  std::atomic<bool> asked{false};
  const auto go_dark = [&] {
    if (asked.exchange(true)) return;
    proxy_->blackout(10.0);
    dark = true;  // after: the test thread sees the blackout on once it sees this
  };
  const Flight f = fly(
      [&](TapLink& tap, const std::atomic<bool>& done) {
        ASSERT_TRUE(eventually([&] { return dark.load() || done.load(); }, 60.0));
        if (!dark) return;
        ticks_before = tap.ticks;
        eventually([&] { return !proxy_->in_blackout(); }, 15.0);
        ticks_after = tap.ticks;
        ended_in_blackout = done;
      },
      go_dark);
  const auto c = proxy_->counters();
  record(f);
  RecordProperty("ticks_in_blackout", std::to_string(ticks_after - ticks_before));
  ASSERT_TRUE(dark) << "no replan asked: the scenario no longer exercises one";
  EXPECT_EQ(c.blackouts, 1u);
  EXPECT_GT(c.blackout_connections, 0u);  // the link kept trying
  // 10 s at 100x is 20000 ticks; a loop that waited for the link even once per telemetry
  // period would manage about 200.
  if (!ended_in_blackout) {
    EXPECT_GT(ticks_after - ticks_before, 1000u) << ticks_before << " -> " << ticks_after;
  }
  EXPECT_FALSE(f.summary.stranded) << f.summary.to_json().dump();
  expect_every_sample_once(f);
  const std::map<std::string, int> versions = expect_one_version_per_request(f);
  // The first request was sent again while the link was dead, and made one version.
  const std::string first = f.replans.front().at("request_id");
  const auto sent = std::count_if(f.replans.begin(), f.replans.end(),
                                  [&](const auto& r) { return r.at("request_id") == first; });
  EXPECT_GE(sent, 2) << "not retried through the blackout";
  EXPECT_EQ(versions.count(first), 1u) << "the request held in the blackout never arrived";
}

// The proxy on its own, through the real server: what it forwards is byte-exact in order under
// loss and latency, and a connection made in a blackout gets nothing until it ends.
TEST_F(LinkFaults, ProxyForwardsExactlyAndHoldsInABlackout) {
  auto direct = server_->client().Get("/openapi.json");
  ASSERT_TRUE(direct);
  proxy_->set_loss({0.3, 0.0, 10.0, 40.0});
  proxy_->set_latency(20.0, Direction::kToClient);
  httplib::Client through(proxy_->url());
  through.set_read_timeout(10, 0);
  for (int i = 0; i < 3; ++i) {
    auto r = through.Get("/openapi.json");
    ASSERT_TRUE(r) << httplib::to_string(r.error());
    EXPECT_EQ(r->status, 200);
    EXPECT_TRUE(r->body == direct->body) << "the body changed on the way";
  }
  EXPECT_GT(proxy_->counters().chunks_delayed, 0u);
  // The proxy counts a chunk after sending it, so the client may read it first.
  EXPECT_TRUE(
      eventually([&] { return proxy_->counters().bytes_to_client > 3 * direct->body.size(); }, 5.0))
      << proxy_->counters().bytes_to_client;

  proxy_->set_loss({});
  proxy_->set_latency(0.0);
  proxy_->blackout(1.0);
  httplib::Client dead(proxy_->url());
  dead.set_read_timeout(0, 300000);
  auto lost = dead.Get("/healthz");
  EXPECT_FALSE(lost);  // connected (accepted), then no answer
  if (!lost) {
    EXPECT_EQ(lost.error(), httplib::Error::Read) << httplib::to_string(lost.error());
  }
  EXPECT_EQ(proxy_->counters().blackout_connections, 1u);
  EXPECT_THROW(proxy_->set_loss({1.5}), std::invalid_argument);
  EXPECT_THROW(proxy_->set_latency(-1.0), std::invalid_argument);
  EXPECT_THROW(proxy_->blackout(std::nan("")), std::invalid_argument);
  ASSERT_TRUE(eventually([&] { return !proxy_->in_blackout(); }, 5.0));
  auto back = through.Get("/healthz");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->status, 200);
}

}  // namespace
}  // namespace waverley::agent::testing
