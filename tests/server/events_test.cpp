// Server-sent events over real HTTP: a live stream sees the mission's status and plan events and
// then telemetry posted while it is open; Last-Event-ID / ?since resume; the stream cap; the
// stream ends when the server stops.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <sstream>
#include <thread>

namespace waverley::server::testing {
namespace {

struct SseEvent {
  std::uint64_t id = 0;
  std::string type;
  nlohmann::json data;
};

// Parses complete events ("id: N\nevent: T\ndata: J\n\n"); comment lines (": ...") and the
// retry field are skipped.
std::vector<SseEvent> parse_sse(const std::string& text) {
  std::vector<SseEvent> out;
  std::size_t start = 0;
  for (std::size_t end; (end = text.find("\n\n", start)) != std::string::npos; start = end + 2) {
    std::istringstream block(text.substr(start, end - start));
    SseEvent e;
    bool has_data = false;
    for (std::string line; std::getline(block, line);) {
      if (line.rfind("id: ", 0) == 0) e.id = std::stoull(line.substr(4));
      if (line.rfind("event: ", 0) == 0) e.type = line.substr(7);
      if (line.rfind("data: ", 0) == 0) {
        e.data = nlohmann::json::parse(line.substr(6));
        has_data = true;
      }
    }
    if (has_data) out.push_back(std::move(e));
  }
  return out;
}

// An event stream read on its own thread by a real httplib client.
class StreamReader {
 public:
  StreamReader(const TestServer& server, const std::string& path,
               const httplib::Headers& headers = {})
      : client_(server.client()), thread_([this, path, headers] {
          client_.set_read_timeout(60, 0);
          auto r = client_.Get(path, headers, [this](const char* data, std::size_t n) {
            std::lock_guard lock(mutex_);
            text_.append(data, n);
            changed_.notify_all();
            return true;
          });
          std::lock_guard lock(mutex_);
          ended_ = true;
          status_ = r ? r->status : -1;
          changed_.notify_all();
        }) {}
  // The client goes away: its socket is shut down under the blocked read.
  ~StreamReader() {
    client_.stop();
    thread_.join();
  }
  StreamReader(const StreamReader&) = delete;
  StreamReader& operator=(const StreamReader&) = delete;

  // Waits (up to 30 s) until `done(text so far)` holds or the stream has ended.
  bool wait_for(const std::function<bool(const std::string&)>& done) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, std::chrono::seconds(30), [&] {
      return done(text_) || ended_;
    }) && done(text_);
  }
  bool wait_for_event(const std::string& type) {
    return wait_for([&](const std::string& text) {
      for (const auto& e : parse_sse(text)) {
        if (e.type == type) return true;
      }
      return false;
    });
  }
  bool wait_until_ended() {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, std::chrono::seconds(30), [&] { return ended_; });
  }
  std::string text() const {
    std::lock_guard lock(mutex_);
    return text_;
  }
  int status() const {
    std::lock_guard lock(mutex_);
    return status_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::string text_;
  bool ended_ = false;
  int status_ = 0;
  httplib::Client client_;
  std::thread thread_;  // last: started once the members it uses exist
};

void wait_ready(const TestServer& server, const std::string& id) {
  auto r = server.client().Get("/v1/missions/" + id + "?wait=30");
  ASSERT_TRUE(r);
  ASSERT_EQ(body_json(r)["status"], "ready") << r->body;
}

std::vector<SseEvent> once(const TestServer& server, const std::string& id,
                           const std::string& extra = "", const httplib::Headers& headers = {}) {
  auto r = server.client().Get("/v1/missions/" + id + "/events?once=1" + extra, headers);
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "text/event-stream");
  return parse_sse(r->body);
}

TEST(ServerEvents, StreamReceivesStatusPlanAndTelemetryLive) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = create_mission(server);
  {
    StreamReader stream(server, "/v1/missions/" + id + "/events");
    // "ready" is announced right after the plan.
    ASSERT_TRUE(stream.wait_for([](const std::string& text) {
      for (const auto& e : parse_sse(text)) {
        if (e.type == "status" && e.data["status"] == "ready") return true;
      }
      return false;
    })) << stream.text();
    const std::vector<SseEvent> seen = parse_sse(stream.text());
    bool planning = false;
    bool plan = false;
    for (const auto& e : seen) {
      if (e.type == "status" && e.data["status"] == "planning") planning = true;
      if (e.type == "plan") {
        plan = true;
        EXPECT_EQ(e.data["plan_version"], 1);
        EXPECT_EQ(e.data["id"], id);
      }
    }
    EXPECT_TRUE(planning) << stream.text();
    EXPECT_TRUE(plan) << stream.text();
    // Ids increase along the stream.
    for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GT(seen[i].id, seen[i - 1].id);

    // Posted while the stream is open: it arrives live.
    const nlohmann::json batch = {
        {"samples",
         {{{"t", 10.0}, {"lat", -41.431}, {"lon", 147.1885}, {"mode", "transit"}},
          {{"t", 11.0}, {"events", {{{"kind", "obstacle"}, {"range_m", 3.0}}}}}}}};
    auto posted = server.client(kVehicleToken)
                      .Post("/v1/missions/" + id + "/vehicles/asv-1/telemetry", batch.dump(),
                            "application/json");
    ASSERT_TRUE(posted);
    ASSERT_EQ(posted->status, 200) << posted->body;
    ASSERT_TRUE(stream.wait_for_event("telemetry")) << stream.text();
    ASSERT_TRUE(stream.wait_for_event("vehicle_event")) << stream.text();
    for (const auto& e : parse_sse(stream.text())) {
      if (e.type == "vehicle_event") {
        EXPECT_EQ(e.data["vehicle"], "asv-1");
        EXPECT_EQ(e.data["kind"], "obstacle");
        EXPECT_EQ(e.data["t"], 11.0);
        EXPECT_EQ(e.data["range_m"], 3.0);
      }
      if (e.type == "telemetry") {
        EXPECT_EQ(e.data["vehicle"], "asv-1");
        EXPECT_EQ(e.data["t"], 11.0);  // the latest sample of the batch
      }
    }
    EXPECT_EQ(stream.status(), 0);  // still open
  }                                 // the client goes away; the server keeps serving
  auto health = server.client("").Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(ServerEvents, StreamEndsWhenTheServerStops) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = create_mission(server);
  wait_ready(server, id);
  StreamReader stream(server, "/v1/missions/" + id + "/events");
  ASSERT_TRUE(stream.wait_for_event("plan")) << stream.text();
  server.stop();
  // Ended by the server within wait_until_ended's 30 s, before the client's 60 s read timeout
  // and with no heartbeat due. (Whether the last chunk made it out depends on where the
  // stream's thread was when httplib stopped, so the status is not asserted.)
  ASSERT_TRUE(stream.wait_until_ended());
}

TEST(ServerEvents, ResumeFromLastEventIdOrSince) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = create_mission(server);
  wait_ready(server, id);
  // The store says ready a moment before the bus announces it (under the sanitizers that moment
  // can be seen): asked again until the announcement is there.
  auto all = once(server, id);
  for (int i = 0; i < 100 && all.size() < 3; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    all = once(server, id);
  }
  ASSERT_GE(all.size(), 3u);  // planning, plan, ready at least
  const std::uint64_t first = all.front().id;

  const auto by_header = once(server, id, "", {{"Last-Event-ID", std::to_string(first)}});
  ASSERT_EQ(by_header.size(), all.size() - 1);
  EXPECT_EQ(by_header.front().id, all[1].id);
  const auto by_query = once(server, id, "&since=" + std::to_string(all[1].id));
  ASSERT_EQ(by_query.size(), all.size() - 2);
  EXPECT_EQ(by_query.front().id, all[2].id);
  // The header (a reconnecting EventSource) wins over the URL's since.
  const auto both =
      once(server, id, "&since=0", {{"Last-Event-ID", std::to_string(all.back().id)}});
  EXPECT_TRUE(both.empty());

  // A live stream resumed after the last event gets only what comes next.
  StreamReader stream(server, "/v1/missions/" + id + "/events",
                      {{"Last-Event-ID", std::to_string(all.back().id)}});
  ASSERT_TRUE(stream.wait_for(
      [](const std::string& text) { return text.find(": open") != std::string::npos; }));
  auto posted = server.client().Post("/v1/missions/" + id + "/vehicles/asv-1/telemetry",
                                     R"({"samples": [{"t": 5}]})", "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 200) << posted->body;
  ASSERT_TRUE(stream.wait_for_event("telemetry")) << stream.text();
  const auto live = parse_sse(stream.text());
  ASSERT_EQ(live.size(), 1u) << stream.text();
  EXPECT_GT(live[0].id, all.back().id);

  for (const char* bad : {"?once=1&since=abc", "?once=1&since=-1", "?once=maybe", "?since=1x"}) {
    auto r = server.client().Get("/v1/missions/" + id + "/events" + std::string(bad));
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 400) << bad;
  }
}

TEST(ServerEvents, AuthLookupAndStreamCap) {
  TempDb db;
  TestServer server(db.path(), [](ServerConfig& c) { c.http.max_event_streams = 2; });
  const std::string id = create_mission(server);
  auto vehicle = server.client(kVehicleToken).Get("/v1/missions/" + id + "/events?once=1");
  ASSERT_TRUE(vehicle);
  EXPECT_EQ(vehicle->status, 403);
  auto none = server.client("").Get("/v1/missions/" + id + "/events?once=1");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  auto unknown = server.client().Get("/v1/missions/0123456789abcdef/events");
  ASSERT_TRUE(unknown);
  EXPECT_EQ(unknown->status, 404);
  EXPECT_EQ(body_json(unknown)["error"]["code"], "not_found");

  const auto opened = [](const std::string& text) {
    return text.find(": open") != std::string::npos;
  };
  StreamReader a(server, "/v1/missions/" + id + "/events");
  StreamReader b(server, "/v1/missions/" + id + "/events");
  ASSERT_TRUE(a.wait_for(opened));
  ASSERT_TRUE(b.wait_for(opened));
  auto third = server.client().Get("/v1/missions/" + id + "/events");
  ASSERT_TRUE(third);
  EXPECT_EQ(third->status, 503);
  EXPECT_EQ(body_json(third)["error"]["code"], "queue_full");
  EXPECT_FALSE(third->get_header_value("Retry-After").empty());
  // ?once does not hold a stream, so it still answers.
  auto snapshot = server.client().Get("/v1/missions/" + id + "/events?once=1");
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->status, 200);
  server.stop();  // ends both streams
  EXPECT_TRUE(a.wait_until_ended());
  EXPECT_TRUE(b.wait_until_ended());
}

}  // namespace
}  // namespace waverley::server::testing
