// Outcome campaigns (issue 12): POST /v1/campaigns runs `waverley campaign` as a server job;
// status with progress, the list, and the CLI's outputs (summary.json, runs.csv, SVG plots)
// once done. Operator only: a vehicle token gets 403 on all of them. The event stream,
// GET /v1/campaigns/{id}/events, is in routes_events.cpp.
#include "context.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::server {
namespace {

// Bounds ?wait as the mission status does, so that a client cannot pin an HTTP thread.
constexpr double kCampaignMaxWaitSeconds = 60.0;

std::chrono::milliseconds campaign_wait(const httplib::Request& req) {
  if (!req.has_param("wait")) return {};
  const std::string text = req.get_param_value("wait");
  double wait_s = 0.0;
  try {
    std::size_t used = 0;
    wait_s = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(wait_s) || wait_s < 0) throw std::exception();
  } catch (const std::exception&) {
    throw Error(ErrorCode::kInvalidField, "wait: expected a number of seconds >= 0", "?wait");
  }
  return std::chrono::milliseconds(
      static_cast<long>(std::min(wait_s, kCampaignMaxWaitSeconds) * 1000.0));
}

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
              const auto status = ctx.campaigns.status(id, campaign_wait(req));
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
