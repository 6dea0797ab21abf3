// Plan exports: GeoJSON of the whole plan and a QGroundControl .plan per vehicle. The
// conversions are pure (plan_export.hpp); here only access, version choice and lookups.
#include "context.hpp"
#include "waverley/server/json_text.hpp"
#include "waverley/server/plan_export.hpp"

#include <charconv>
#include <limits>

namespace waverley::server {
namespace {

// The plan version to export: the latest, or ?version=N (a positive integer).
PlanRecord plan_to_export(ServerContext& ctx, const httplib::Request& req, const std::string& id) {
  if (!req.has_param("version")) {
    auto plan = ctx.missions.latest_plan(id);
    if (!plan) throw Error(ErrorCode::kNotFound, "mission " + id + " has no plan yet");
    return *plan;
  }
  const std::string text = req.get_param_value("version");
  std::int64_t version = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), version);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || version < 1) {
    throw Error(ErrorCode::kInvalidField, "version: expected a plan version >= 1", "?version");
  }
  auto plan = version <= std::numeric_limits<int>::max()
                  ? ctx.store.plan(id, static_cast<int>(version))
                  : std::nullopt;
  if (!plan) {
    throw Error(ErrorCode::kNotFound,
                "mission " + id + " has no plan version " + std::to_string(version), "?version");
  }
  return *plan;
}

protocol::Mission stored_mission(ServerContext& ctx, const std::string& id) {
  const auto record = ctx.store.mission(id);
  if (!record) throw Error(ErrorCode::kNotFound, "no mission " + id);
  return parse_mission_body(record->body);
}

// File names from client-chosen ids: keep them to a safe character set.
std::string file_stem(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    out += ok ? c : '_';
  }
  return out;
}

void send_document(httplib::Response& res, const nlohmann::ordered_json& doc, const char* type,
                   const std::string& filename) {
  res.status = 200;
  res.set_header("Content-Disposition", "attachment; filename=\"" + filename + "\"");
  res.set_content(json_text(doc, 1), type);
}

}  // namespace

void add_export_routes(ServerContext& ctx) {
  ctx.route("/v1/missions/{id}/plan.geojson", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              const protocol::Mission mission = stored_mission(ctx, id);
              const PlanRecord plan = plan_to_export(ctx, req, id);
              nlohmann::ordered_json doc = plan_geojson(mission, nlohmann::json::parse(plan.json));
              doc["mission"] = id;  // foreign members (RFC 7946 section 6.1)
              doc["plan_version"] = plan.version;
              send_document(res, doc, "application/geo+json",
                            file_stem(id) + "-v" + std::to_string(plan.version) + ".geojson");
            });

  ctx.route("/v1/missions/{id}/vehicles/{vehicle}/mission.plan", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              const std::string id = req.matches[1];
              const std::string vehicle = req.matches[2];
              // Before any lookup, as for the vehicle's plan: a vehicle token learns nothing
              // about missions of other vehicles.
              if (!ctx.authorize(req, res, &vehicle)) return;
              const protocol::Mission mission = stored_mission(ctx, id);
              const PlanRecord plan = plan_to_export(ctx, req, id);
              try {
                send_document(res, qgc_plan(mission, nlohmann::json::parse(plan.json), vehicle),
                              kJsonType,
                              file_stem(id) + "-" + file_stem(vehicle) + "-v" +
                                  std::to_string(plan.version) + ".plan");
              } catch (const Error& e) {
                if (e.code() != ErrorCode::kNotFound) throw;
                throw Error(ErrorCode::kNotFound, "mission " + id + " has no vehicle " + vehicle);
              }
            });
}

}  // namespace waverley::server
