// Outcome campaigns (issue 12): POST /v1/campaigns runs `waverley campaign` as a server job;
// status with progress, the list, and the CLI's outputs (summary.json, runs.csv, SVG plots)
// once done. Operator only: a vehicle token gets 403 on all of them. The event stream,
// GET /v1/campaigns/{id}/events, is in routes_events.cpp.
#include "context.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::server {
namespace {

void send_output(ServerContext& ctx, const httplib::Request& req, httplib::Response& res,
                 const std::string& name, const char* type) {
  const std::string id = req.matches[1];
  res.status = 200;
  res.set_content(ctx.campaigns.output(id, name), type);
}

}  // namespace

void add_campaign_routes(ServerContext& ctx) {
  ctx.route("/v1/campaigns", "POST", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    const nlohmann::json status = ctx.campaigns.create(req.body);
    res.set_header("Location", "/v1/campaigns/" + status["id"].get<std::string>());
    send_json(res, 202, status);
  });

  ctx.route("/v1/campaigns", "GET", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    send_json(res, 200, ctx.campaigns.list());
  });

  ctx.route("/v1/campaigns/{id}", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              const auto status = ctx.campaigns.status(id, long_poll_wait(req));
              if (!status) throw Error(ErrorCode::kNotFound, "no campaign " + id);
              send_json(res, 200, *status);
            });

  ctx.route("/v1/campaigns/{id}/summary", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              send_output(ctx, req, res, "summary.json", kJsonType);
            });

  ctx.route("/v1/campaigns/{id}/runs.csv", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              send_output(ctx, req, res, "runs.csv", "text/csv");
            });

  ctx.route("/v1/campaigns/{id}/plots/{name}.svg", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              send_output(ctx, req, res, std::string(req.matches[2]) + ".svg", "image/svg+xml");
            });
}

}  // namespace waverley::server
