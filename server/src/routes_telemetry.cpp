// Vehicle telemetry: POST a batch (validated, stored durably, deduplicated on t, announced on
// the event bus), GET the samples after a time. The event stream is in routes_events.cpp.
#include "context.hpp"
#include "mission_vehicles.hpp"
#include "telemetry.hpp"
#include "telemetry_store.hpp"
#include "vehicle_rate_limit.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <mutex>
#include <set>

namespace waverley::server {
namespace {

double since_param(const httplib::Request& req, const char* name) {
  const std::string text = req.get_param_value(name);
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): answered below
  }
  throw Error(ErrorCode::kInvalidField, std::string(name) + ": expected a number of unix seconds",
              std::string("?") + name);
}

std::size_t limit_param(const httplib::Request& req) {
  if (!req.has_param("limit")) return kDefaultTelemetryPage;
  const std::string text = req.get_param_value("limit");
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size() && v >= 1) {
      return std::min(static_cast<std::size_t>(v), kMaxTelemetryPage);
    }
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): answered below
  }
  throw Error(ErrorCode::kInvalidField, "limit: expected an integer >= 1", "?limit");
}

// Vehicle events (new samples only, so a re-sent batch announces nothing twice) and the
// vehicle's latest sample when the batch moved it forward in time.
void announce(ServerContext& ctx, const std::string& mission, const std::string& vehicle,
              const std::vector<TelemetryRecord>& samples, const TelemetryInsert& result) {
  std::vector<std::size_t> fresh;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    if (result.inserted[i]) fresh.push_back(i);
  }
  std::stable_sort(fresh.begin(), fresh.end(),
                   [&](std::size_t a, std::size_t b) { return samples[a].t < samples[b].t; });
  for (const std::size_t i : fresh) {
    for (const auto& event : samples[i].events) {
      nlohmann::json data = event;
      data["vehicle"] = vehicle;
      data["t"] = samples[i].t;
      ctx.events.publish(mission, "vehicle_event", data);
    }
  }
  if (fresh.empty()) return;
  const TelemetryRecord& latest = samples[fresh.back()];
  if (result.previous_last_t && latest.t <= *result.previous_last_t) return;  // an old buffer
  nlohmann::json data = latest.json;
  data.erase("events");
  data["vehicle"] = vehicle;
  ctx.events.publish(mission, "telemetry", data);
}

}  // namespace

void add_telemetry_routes(ServerContext& ctx) {
  auto store = std::make_shared<TelemetryStore>(ctx.store.database(),
                                                ctx.config.retention.telemetry_samples);
  auto vehicles = std::make_shared<MissionVehicles>(ctx.store);
  auto limiter = std::make_shared<RateLimiter>(ctx.config.rate_limits.telemetry);

  ctx.route(
      "/v1/missions/{id}/vehicles/{vehicle}/telemetry", "POST",
      [&ctx, store, vehicles, limiter](const httplib::Request& req, httplib::Response& res) {
        const std::string id = req.matches[1];
        const std::string vehicle = req.matches[2];
        // Before any lookup: a vehicle learns nothing about other vehicles' missions.
        if (!ctx.authorize(req, res, &vehicle)) return;
        vehicles->require(id, vehicle);
        take_or_throw(*limiter, id, vehicle, "telemetry posts", res);
        const std::vector<TelemetryRecord> samples =
            protocol::parse_telemetry_batch(parse_body_json(req.body));
        std::vector<TelemetryRow> rows;
        rows.reserve(samples.size());
        for (const auto& s : samples) {
          rows.push_back({s.t, json_text(s.json)});
        }
        // Returns after COMMIT: the answer below is the acknowledgement of durability.
        const TelemetryInsert result = store->insert(id, vehicle, rows);
        announce(ctx, id, vehicle, samples, result);
        nlohmann::json last_t = nullptr;
        if (!samples.empty()) {
          last_t =
              std::max_element(samples.begin(), samples.end(), [](const auto& a, const auto& b) {
                return a.t < b.t;
              })->t;
        }
        send_json(
            res, 200,
            {{"accepted", result.accepted}, {"duplicates", result.duplicates}, {"last_t", last_t}});
      });

  ctx.route("/v1/missions/{id}/vehicles/{vehicle}/telemetry", "GET",
            [&ctx, store, vehicles](const httplib::Request& req, httplib::Response& res) {
              const std::string id = req.matches[1];
              const std::string vehicle = req.matches[2];
              if (!ctx.authorize(req, res, &vehicle)) return;
              vehicles->require(id, vehicle);
              std::optional<double> since;
              if (req.has_param("since")) since = since_param(req, "since");
              const TelemetryPage page = store->since(id, vehicle, since, limit_param(req));
              // The stored samples are already compact JSON: joined, not re-parsed.
              std::string body = "{\"samples\":[";
              for (std::size_t i = 0; i < page.samples.size(); ++i) {
                if (i) body += ',';
                body += page.samples[i];
              }
              body += "],\"more\":";
              body += page.more ? "true" : "false";
              body += '}';
              res.status = 200;
              res.set_content(body, kJsonType);
            });

  add_event_routes(ctx);
}

}  // namespace waverley::server
