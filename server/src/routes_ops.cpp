// Operations endpoints: health check, metrics, the API description.
#include "context.hpp"
#include "waverley/server/json_text.hpp"
#include "waverley/server/openapi.hpp"

namespace waverley::server {

void add_ops_routes(ServerContext& ctx) {
  // Cheap on purpose (no store access, no solve): load balancers poll it.
  ctx.route("/healthz", "GET", [&ctx](const httplib::Request&, httplib::Response& res) {
    if (ctx.draining) {
      send_error(res, ErrorCode::kDraining, "the server is shutting down");
      return;
    }
    // A replica whose database is out of reach can answer nothing useful: 503 `unavailable`
    // (thrown by the store), so that a monitor or a proxy takes it out.
    if (ctx.store.shared()) ctx.store.ping();
    send_json(res, 200, {{"status", "ok"}});
  });

  // Prometheus scrapes with the operator token (scrape_config authorization: type Bearer).
  ctx.route("/metrics", "GET", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    res.status = 200;
    res.set_content(
        ctx.metrics.prometheus_text(ctx.missions.jobs_queued(), ctx.missions.jobs_running()),
        "text/plain; version=0.0.4; charset=utf-8");
  });

  // Who the token is, for the operator page to show what the role allows.
  ctx.route("/v1/session", "GET", [&ctx](const httplib::Request& req, httplib::Response& res) {
    const auto who = ctx.principal(req);
    if (!who) {
      res.set_header("WWW-Authenticate", "Bearer");
      send_error(res, ErrorCode::kUnauthorized, "a valid Bearer token is required");
      return;
    }
    static constexpr const char* kRoles[] = {"operator", "viewer", "vehicle"};
    nlohmann::json body = {{"role", kRoles[static_cast<int>(who->role)]},
                           {"authenticated", ctx.config.tokens.has_value()}};
    if (who->role == Role::kVehicle) body["vehicle"] = who->vehicle;
    send_json(res, 200, body);
  });

  // No token: it describes the API and reveals no data. Built once.
  ctx.route(
      "/openapi.json", "GET",
      [text = json_text(openapi_document(), 1)](const httplib::Request&, httplib::Response& res) {
        res.status = 200;
        res.set_content(text, kJsonType);
      });
}

}  // namespace waverley::server
