// The HTTP server: routes, authentication, the one error shape and request logging, over the
// mission service. Runs in-process (tests start it on an ephemeral port) or from main.cpp.
#pragma once

#include "waverley/server/auth.hpp"
#include "waverley/server/http_limits.hpp"
#include "waverley/server/missions.hpp"
#include "waverley/server/rate_limit.hpp"
#include "waverley/server/store.hpp"

#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace waverley::server {

// One served (method, path) pair; `path` in OpenAPI form, e.g. /v1/missions/{id}/plan.
struct RouteInfo {
  std::string method;
  std::string path;
};

struct ServerConfig {
  std::string host = "127.0.0.1";
  int port = 8080;  // 0: any free port (see Server::port)
  // A SQLite file ("sqlite:" prefix optional) or a PostgreSQL libpq URI (postgresql://...),
  // which replicas share (server/README.md "Replicas").
  std::string db = "waverley.db";
  // Who this process is when it claims jobs: unique among the replicas of one database; a
  // replica restarted under the same id takes its own abandoned jobs back at once. Empty: a
  // random one per process (abandoned jobs then wait for their lease).
  std::string replica_id;
  // Seconds a claimed job stays this replica's without a renewal (renewed 3 times a lease):
  // how long a dead replica's jobs wait before another takes them over.
  int job_lease_s = 15;
  std::size_t http_threads = 8;
  // Workers of replans alone: replans of one mission queue behind each other on its lock, and
  // on workers of their own they never hold the threads that answer health checks, telemetry
  // and plan fetches.
  std::size_t replan_threads = 4;
  std::size_t job_workers = 1;  // planning jobs at a time; each already uses every core
  std::size_t queue_capacity = 64;
  // Deadlines and limits of the HTTP layer (request size, connections, event streams).
  HttpLimits http;
  MissionLimits limits;
  // Outcome campaigns (POST /v1/campaigns; server/README.md "Campaigns"): a job pool of their
  // own (--campaign-workers, --campaign-queue), each campaign flying on campaign_threads
  // threads (--campaign-threads), at most max_campaign_runs runs per mission
  // (--max-campaign-runs) and max_campaign_missions missions (--max-campaign-missions).
  std::size_t campaign_workers = 1;
  std::size_t campaign_queue = 16;
  std::size_t campaign_threads = 2;
  int max_campaign_runs = 10000;
  std::size_t max_campaign_missions = 8;
  // Stored vessel profiles (POST /v1/vessels) at most: each is a few kB, kept for good.
  std::size_t max_vessel_profiles = 1000;
  // TLS when both are given (PEM files); plain HTTP otherwise.
  std::string tls_cert, tls_key;
  // Static files served at / (the operator page); empty: none.
  std::string web_dir;
  // CORS, opt-in: empty sends no CORS headers at all; "*" or an origin
  // (https://ops.example.org) is sent as Access-Control-Allow-Origin on every answer and
  // preflight, so that a page served from elsewhere may call the API.
  std::string cors_origin;
  // Retention and rate limits (issue 11; server/README.md "Storage and retention"): history
  // kept per mission and vehicle (--keep-plan-versions, --keep-replans, --keep-telemetry) and
  // per-vehicle token buckets on replans and telemetry posts (--replan-rate, --replan-burst,
  // --telemetry-rate, --telemetry-burst; 429 rate_limited with Retry-After beyond).
  RetentionPolicy retention;
  RateLimits rate_limits;
  // Nothing means no authentication at all; only main.cpp's explicit --insecure-no-auth sets it.
  std::optional<TokenTable> tokens;
  // Receives each log line (one per request, with its newline), from HTTP threads
  // concurrently; empty: std::cerr.
  std::function<void(const std::string&)> log;

  // Throws Error(kInvalidField) naming the first bad field by its waverley-server option
  // (e.g. "--threads"). Server's constructor calls it, and main.cpp after parsing the flags.
  void validate() const;
};

class Server {
 public:
  // Opens the store, resumes unfinished missions and binds the socket (throws on failure).
  explicit Server(ServerConfig config);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const;
  // Every route the server serves, in registration order (/openapi.json must list exactly these).
  std::vector<RouteInfo> routes() const;
  // Serves on a background thread until stop().
  void start();
  // Blocks the calling thread serving requests until stop() from elsewhere.
  void run();
  // Graceful shutdown (SIGTERM): new requests get 503 draining at once, requests in flight get
  // up to `grace` to finish, then stop(). Queued planning jobs stay queued in the store and the
  // next start resumes them.
  void drain(std::chrono::milliseconds grace);
  // Immediate: stops listening, lets the running planning job finish, keeps the queue stored.
  void stop();

  // Answers raw HTTP/1.1 request bytes in process, with no socket: the same request parser and
  // limits, and the same dispatch, as a request that came over the network (streamed answers
  // are not streamed). Returns the answers' bytes, in order. For the fuzz harness and tools.
  std::string answer_raw(std::string_view request_bytes);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace waverley::server
