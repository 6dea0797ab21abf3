// Mission lifecycle endpoints: create, status (with ?wait), the plan, one vehicle's plan.
#include "context.hpp"

#include "waverley/protocol/plan.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::server {

void add_mission_routes(ServerContext& ctx) {
  ctx.route("/v1/missions", "POST", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    const std::string id = ctx.missions.create(req.body);
    res.set_header("Location", "/v1/missions/" + id);
    send_json(res, 201, {{"id", id}, {"status", "queued"}});
  });

  // The operator page's list: the newest first, at most ?limit (default 100, at most 1000).
  ctx.route("/v1/missions", "GET", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    std::size_t limit = 100;
    if (req.has_param("limit")) {
      const std::string text = req.get_param_value("limit");
      const bool digits =
          !text.empty() && text.size() <= 4 &&
          std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; });
      if (!digits || std::stoul(text) < 1 || std::stoul(text) > 1000) {
        throw Error(ErrorCode::kInvalidField, "limit: expected an integer in [1, 1000]", "?limit");
      }
      limit = std::stoul(text);
    }
    std::vector<MissionRecord> records = ctx.store.recent_missions(limit + 1);
    const bool more = records.size() > limit;
    if (more) records.pop_back();
    nlohmann::json missions = nlohmann::json::array();
    for (const MissionRecord& m : records) {
      missions.push_back(
          {{"id", m.id}, {"name", m.body}, {"status", m.status}, {"created", m.created}});
    }
    send_json(res, 200, {{"missions", missions}, {"more", more}});
  });

  ctx.route("/v1/missions/{id}", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              const auto wait = long_poll_wait(req);
              const auto status = ctx.missions.status(id, wait);
              if (!status) throw Error(ErrorCode::kNotFound, "no mission " + id);
              nlohmann::json body = {{"id", id},
                                     {"status", status->record.status},
                                     {"progress", status->progress},
                                     {"created", status->record.created},
                                     {"error", nullptr},
                                     {"plan_version", nullptr}};
              if (!status->record.error.empty()) {
                body["error"] = nlohmann::json::parse(status->record.error)["error"];
              }
              if (status->plan_version) body["plan_version"] = *status->plan_version;
              send_json(res, 200, body);
            });

  ctx.route("/v1/missions/{id}/plan", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              const auto mission = ctx.store.mission(id);
              if (!mission) throw Error(ErrorCode::kNotFound, "no mission " + id);
              const auto plan = ctx.missions.latest_plan(id);
              if (!plan) {
                throw Error(ErrorCode::kNotFound,
                            "mission " + id + " has no plan yet (status " + mission->status + ")");
              }
              nlohmann::json body = nlohmann::json::parse(plan->json);
              body["plan_version"] = plan->version;
              send_json(res, 200, body);
            });

  ctx.route("/v1/missions/{id}/vehicles/{vehicle}/plan", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              const std::string id = req.matches[1];
              const std::string vehicle = req.matches[2];
              // Checked before the lookup so that a vehicle learns nothing about other
              // vehicles' missions.
              if (!ctx.authorize(req, res, &vehicle)) return;
              const auto plan = ctx.missions.latest_plan(id);
              if (!plan) throw Error(ErrorCode::kNotFound, "no plan for mission " + id);
              const protocol::Plan full = protocol::parse_plan(nlohmann::json::parse(plan->json));
              for (const protocol::VehiclePlan& v : full.vehicles) {
                if (v.vehicle == vehicle) {
                  send_json(res, 200, protocol::vehicle_plan_document(id, plan->version, full, v));
                  return;
                }
              }
              throw Error(ErrorCode::kNotFound, "mission " + id + " has no vehicle " + vehicle);
            });
}

}  // namespace waverley::server
