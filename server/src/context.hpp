// What every route file shares: the configuration, the store, the services, and the helpers
// that give every endpoint the same authentication, error shape and method handling. Each
// route file registers its endpoints through ServerContext::route in an add_*_routes function;
// Server::Impl calls them all once and then installs the routes into httplib.
#pragma once

#include "waverley/protocol/error.hpp"
#include "waverley/server/events.hpp"
#include "waverley/server/metrics.hpp"
#include "waverley/server/missions.hpp"
#include "waverley/server/server.hpp"
#include "waverley/server/store.hpp"

#include "campaigns.hpp"
#include "postgres_events.hpp"
#include "vessel_profiles.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <regex>
#include <string>
#include <vector>

namespace waverley::server {

inline constexpr const char* kJsonType = "application/json";

void send_error(httplib::Response& res, ErrorCode code, const std::string& message,
                const std::string& field = {});
void send_json(httplib::Response& res, int status, const nlohmann::json& body);

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;

struct ServerContext {
  explicit ServerContext(ServerConfig c);

  ServerConfig config;
  Store store;
  std::string replica;     // config.replica_id, or a random one
  VesselProfiles vessels;  // before missions, which resolves vessel names through it
  EventBus events;
  // Replicas on PostgreSQL: every replica's events into `events` (before the services, which
  // publish until they are stopped).
  std::unique_ptr<PostgresEventFeed> event_feed;
  Metrics metrics;
  MissionService missions;
  CampaignService campaigns;  // after missions: it reads stored missions through the store
  std::atomic<bool> draining{false};
  // When the drain began (steady_clock ticks): requests that started before it are served.
  std::atomic<std::chrono::steady_clock::rep> drain_started{0};

  void log(const std::string& line);

  // True when the caller may go on; otherwise the 401/403 is already written. Operators may do
  // everything, viewers every GET an operator may; a vehicle token only what concerns its own
  // vehicle (`vehicle`, when the endpoint is about one).
  bool authorize(const httplib::Request& req, httplib::Response& res,
                 const std::string* vehicle = nullptr);
  bool require_operator(const httplib::Request& req, httplib::Response& res) {
    return authorize(req, res);
  }
  // Who the token is (none: --insecure-no-auth, or no valid token).
  std::optional<Principal> principal(const httplib::Request& req) const {
    if (!config.tokens) return Principal{};
    return config.tokens->authenticate(req.get_header_value("Authorization"));
  }

  // Registers `handler` for `method` on `path` (OpenAPI form: each {name} matches one path
  // segment, captured in order into req.matches[1..]). Every waverley::Error the handler throws
  // becomes the one error shape; methods a path does not serve get 405 with Allow.
  void route(const std::string& path, const std::string& method, Handler handler);
  // Resolves vehicles[].vessel names to stored profiles, for mission parsing.
  VesselLookup vessel_lookup() {
    return [this](const std::string& name) { return vessels.document(name); };
  }

  // Every registered route, in registration order (for /openapi.json and its test).
  const std::vector<RouteInfo>& routes() const { return routes_; }
  // Compiles the registered routes (once, after every add_*_routes).
  void install_routes();
  // Answers one request (on an HTTP worker): the draining check, the route (405 with Allow for
  // a method it does not serve, OPTIONS on every path), the operator page's files, 404; then
  // CORS, the log line and metrics.
  // `started`: when the request's first byte came.
  void dispatch(httplib::Request& req, httplib::Response& res,
                std::chrono::steady_clock::time_point started);
  // The answer the HTTP layer gives by itself (a limit or a deadline), logged and counted.
  void reject(const std::string& method, ErrorCode code, const std::string& message,
              httplib::Response& res);

 private:
  struct CompiledRoute {
    std::regex pattern;
    std::string path;
    std::map<std::string, Handler> methods;
    Handler options;
    std::string allow;
  };
  void finish(const httplib::Request& req, httplib::Response& res);

  std::vector<RouteInfo> routes_;
  std::map<std::string, std::map<std::string, Handler>> handlers_;  // path -> method -> handler
  std::vector<CompiledRoute> compiled_;
};

// OPTIONS on a registered path: 204 with `Allow` (its methods and OPTIONS); with CORS on, the
// preflight's Access-Control-Allow-Methods/-Headers too (http_options.cpp).
Handler options_handler(const std::string& allow, const std::string& cors_origin);
// With CORS on (a non-empty origin), the headers every answer carries (http_options.cpp).
void add_cors_headers(const std::string& cors_origin, httplib::Response& res);

// The route pattern of the request being served on this thread, for metrics labels
// ("unmatched" when no route took it).
const std::string& current_route();

// One per route file.
void add_mission_routes(ServerContext& ctx);    // routes_missions.cpp
void add_replan_routes(ServerContext& ctx);     // routes_replan.cpp
void add_telemetry_routes(ServerContext& ctx);  // routes_telemetry.cpp (telemetry, events)
void add_tool_routes(ServerContext& ctx);       // routes_tools.cpp (/v1/energy, /v1/solve)
void add_vessel_routes(ServerContext& ctx);     // routes_vessels.cpp (stored vessel profiles)
void add_export_routes(ServerContext& ctx);     // routes_exports.cpp (plan.geojson, .plan)
void add_command_routes(ServerContext& ctx);    // routes_commands.cpp (operator commands)
void add_ops_routes(ServerContext& ctx);        // routes_ops.cpp (healthz, metrics, openapi)
void add_campaign_routes(ServerContext& ctx);   // routes_campaigns.cpp (outcome campaigns)

// The ?wait=S of a long poll (GET /v1/missions/{id}, /v1/campaigns/{id}): 0 when absent,
// at most 60 s so that a client cannot pin a worker; kInvalidField naming ?wait unless a
// number >= 0.
std::chrono::milliseconds long_poll_wait(const httplib::Request& req);

}  // namespace waverley::server
