// A real waverley server on an ephemeral loopback port with a throwaway database, and the
// mission bodies the tests post. No mocks: requests go through httplib over TCP.
#pragma once

#include "waverley/server/server.hpp"

#include "openapi_validator.hpp"

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <tuple>
#include <type_traits>

namespace waverley::server::testing {

inline const std::string kOperatorToken = "operator-token-0123456789";
inline const std::string kVehicleToken = "vehicle-token-asv1-0123456789";
inline const std::string kViewerToken = "viewer-token-0123456789";

inline TokenTable test_tokens() {
  return parse_tokens(
      nlohmann::json{{"tokens",
                      {{{"token", kOperatorToken}, {"role", "operator"}},
                       {{"token", kViewerToken}, {"role", "viewer"}},
                       {{"token", kVehicleToken}, {"role", "vehicle"}, {"vehicle", "asv-1"}}}}}
          .dump());
}

// A server on `db` at an ephemeral port, with the test tokens and its log discarded.
inline ServerConfig quiet_config(const std::string& db) {
  ServerConfig c;
  c.port = 0;
  c.db = db;
  c.tokens = test_tokens();
  c.log = [](const std::string&) {};
  return c;
}

// A fresh database path under the system temp dir, removed (with its WAL files) on destruction.
class TempDb {
 public:
  TempDb() {
    std::random_device rd;
    path_ = (std::filesystem::temp_directory_path() /
             ("waverley-server-test-" + std::to_string(rd()) + std::to_string(rd()) + ".db"))
                .string();
  }
  ~TempDb() {
    for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path_ + suffix);
  }
  TempDb(const TempDb&) = delete;
  TempDb& operator=(const TempDb&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

class TestServer {
 public:
  // port 0: an ephemeral one. A fixed port lets a test restart "the same" server for a client
  // that keeps its address (httplib binds with SO_REUSEADDR).
  explicit TestServer(const std::string& db, bool auth = true, std::size_t queue_capacity = 64,
                      std::size_t max_body_bytes = ServerConfig{}.http.max_body_bytes, int port = 0)
      : TestServer(db, [&](ServerConfig& c) {
          c.queue_capacity = queue_capacity;
          c.http.max_body_bytes = max_body_bytes;
          c.port = port;
          if (!auth) c.tokens.reset();
        }) {}
  // With the test tokens and 4 HTTP threads, after `tweak` has adjusted the configuration.
  template <typename Tweak, typename = std::enable_if_t<std::is_invocable_v<Tweak, ServerConfig&>>>
  TestServer(const std::string& db, Tweak&& tweak) {
    ServerConfig c;
    c.port = 0;
    c.db = db;
    c.http_threads = 4;
    c.tokens = test_tokens();
    tweak(c);
    c.log = [this](const std::string& line) {
      std::lock_guard lock(log_mutex_);
      log_ += line;
    };
    server_ = std::make_unique<Server>(std::move(c));
    server_->start();
    OpenApiValidator::instance().load(server_->port());
  }
  ~TestServer() { server_->stop(); }

  int port() const { return server_->port(); }
  // Stops serving now (the destructor would too): ends event streams, joins the HTTP threads.
  void stop() { server_->stop(); }

  // Every answer this client receives is checked against /openapi.json (openapi_validator.hpp).
  httplib::Client client(const std::string& token = kOperatorToken) const {
    httplib::Client cli("127.0.0.1", server_->port());
    validate_answers(cli, server_->port());
    cli.set_read_timeout(30, 0);
    if (!token.empty()) cli.set_bearer_token_auth(token.c_str());
    return cli;
  }
  std::string log() const {
    std::lock_guard lock(log_mutex_);
    return log_;
  }
  // httplib logs a request after sending its response, so a client may see the answer first.
  bool wait_for_log(const std::string& text) const {
    for (int i = 0; i < 200; ++i) {
      if (log().find(text) != std::string::npos) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  mutable std::mutex log_mutex_;
  std::string log_;
  std::unique_ptr<Server> server_;
};

// The medium example with a small Monte Carlo budget so that planning takes well under a
// second, and replans (each flies its route in route_scenarios worlds) too, also in a
// sanitizer build; without the fill's extra flights (the planner's tests cover the fill).
inline nlohmann::json medium_mission() {
  std::ifstream in(std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-medium.geojson");
  nlohmann::json j = nlohmann::json::parse(in);
  j["planner"] = {{"samples", 500},
                  {"scenarios", 200},
                  {"route_scenarios", 32},
                  {"fill_attempts", 0},
                  {"time_limit_s", 0.3}};
  return j;
}

inline nlohmann::json body_json(const httplib::Result& r) { return nlohmann::json::parse(r->body); }

inline httplib::Result post(httplib::Client& cli, const std::string& path,
                            const nlohmann::json& body) {
  return cli.Post(path, body.dump(), "application/json");
}

// Posts `mission` (without waiting for its plan); returns its id.
inline std::string create_mission(httplib::Client& cli,
                                  const nlohmann::json& mission = medium_mission()) {
  auto created = post(cli, "/v1/missions", mission);
  EXPECT_TRUE(created);
  EXPECT_EQ(created->status, 201) << created->body;
  return body_json(created)["id"];
}
inline std::string create_mission(const TestServer& server,
                                  const nlohmann::json& mission = medium_mission()) {
  httplib::Client cli = server.client();
  return create_mission(cli, mission);
}

// The medium example flown by two identical vehicles.
inline nlohmann::json two_vehicle_mission() {
  nlohmann::json j = medium_mission();
  nlohmann::json second = j["vehicles"][0];
  second["id"] = "asv-2";
  j["vehicles"].push_back(second);
  return j;
}

// Posts `mission`, waits until planning finishes and checks the way there (queued, then ready
// with progress 1 and plan version 1); returns the mission id.
inline std::string post_and_wait(const TestServer& server,
                                 const nlohmann::json& mission = medium_mission()) {
  auto cli = server.client();
  auto created = cli.Post("/v1/missions", mission.dump(), "application/json");
  EXPECT_TRUE(created);
  EXPECT_EQ(created->status, 201) << created->body;
  const auto c = body_json(created);
  EXPECT_EQ(c["status"], "queued");
  const std::string id = c["id"];
  auto status = cli.Get("/v1/missions/" + id + "?wait=30");
  EXPECT_TRUE(status);
  EXPECT_EQ(status->status, 200);
  const auto s = body_json(status);
  EXPECT_EQ(s["status"], "ready") << s.dump();
  EXPECT_EQ(s["progress"], 1.0);
  EXPECT_EQ(s["plan_version"], 1);
  EXPECT_TRUE(s["error"].is_null());
  return id;
}

// Forks a child serving `config` (or a quiet server on `db`) on an ephemeral port (so that a
// SIGKILL is a real one); returns its
// pid and port. Fork only while the test process is single-threaded (earlier tests have joined
// their servers).
inline std::pair<pid_t, int> fork_server(const ServerConfig& config) {
  int fds[2];
  if (pipe(fds) != 0) return {-1, 0};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fds[0]);
    Server server(config);
    server.start();
    const int port = server.port();
    if (write(fds[1], &port, sizeof port) != sizeof port) _exit(1);
    for (;;) pause();  // until SIGKILL
  }
  close(fds[1]);
  int port = 0;
  if (read(fds[0], &port, sizeof port) != sizeof port) port = 0;
  close(fds[0]);
  return {pid, port};
}
inline std::pair<pid_t, int> fork_server(const std::string& db) {
  return fork_server(quiet_config(db));
}

// A server in a forked child (fork_server) and a client for it. kill_hard() is the test's
// SIGKILL; the destructor kills it too, so a failed assertion leaves no stray server.
class ForkedServer {
 public:
  explicit ForkedServer(const std::string& db) {
    std::tie(pid_, port_) = fork_server(db);
    if (started()) OpenApiValidator::instance().load(port_);
  }
  ~ForkedServer() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  ForkedServer(const ForkedServer&) = delete;
  ForkedServer& operator=(const ForkedServer&) = delete;

  bool started() const { return pid_ > 0 && port_ > 0; }
  httplib::Client client() const {
    httplib::Client cli("127.0.0.1", port_);
    validate_answers(cli, port_);
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    cli.set_read_timeout(30, 0);
    return cli;
  }
  // SIGKILL and reap; true when the child was there and died of that signal.
  bool kill_hard() {
    if (pid_ <= 0 || kill(pid_, SIGKILL) != 0) return false;
    int status = 0;
    const bool reaped = waitpid(pid_, &status, 0) == pid_;
    pid_ = -1;
    return reaped && WIFSIGNALED(status);
  }

 private:
  pid_t pid_ = -1;
  int port_ = 0;
};

}  // namespace waverley::server::testing
