// POST /v1/missions/{id}/vehicles/{vehicle}/replan (issue 4, SPEC §3 "Replan request"): the
// vehicle's new route from where it is with the energy it has left. Runs on the HTTP thread
// (only the legs from the location are simulated; the planning state is cached), serialised
// per mission so that each replan builds on the latest plan version, idempotent on request_id.
#include "context.hpp"
#include "database.hpp"
#include "replan_store.hpp"
#include "vehicle_rate_limit.hpp"

#include "waverley/planner/replan.hpp"
#include "waverley/protocol/json_text.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/protocol/replan.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <utility>

namespace waverley::server {
namespace {

using protocol::json_text;

class ReplanService {
 public:
  explicit ReplanService(ServerContext& ctx)
      : ctx_(ctx),
        replans_(ctx.store.database(), ctx.config.retention),
        limiter_(ctx.config.rate_limits.replan) {}

  void handle(const httplib::Request& req, httplib::Response& res) {
    const auto start = std::chrono::steady_clock::now();
    const std::string id = req.matches[1];
    const std::string vehicle = req.matches[2];
    // Checked before any lookup so that a vehicle learns nothing about other vehicles' missions.
    if (!ctx_.authorize(req, res, &vehicle)) return;
    const auto record = ctx_.store.mission(id);
    if (!record) throw Error(ErrorCode::kNotFound, "no mission " + id);
    PlanStateCache& cache = ctx_.missions.plan_states();
    auto planning = cache.get(id);
    const std::shared_ptr<const protocol::Mission> mission =
        planning ? planning->mission
                 : std::make_shared<const protocol::Mission>(parse_mission_body(record->body));
    if (std::none_of(mission->vehicles.begin(), mission->vehicles.end(),
                     [&](const protocol::Vehicle& v) { return v.id == vehicle; })) {
      throw Error(ErrorCode::kNotFound, "mission " + id + " has no vehicle " + vehicle);
    }
    take_or_throw(limiter_, id, vehicle, "replans", res);
    const nlohmann::json document = parse_body_json(req.body);
    const protocol::ReplanRequest report = protocol::parse_replan_request(document, *mission);
    const std::string canonical = document.dump();

    const std::shared_ptr<std::mutex> lock_ptr = cache.mission_lock(id);
    std::lock_guard lock(*lock_ptr);
    // The lock serialises this process's replans of the mission, the turn those of every
    // replica, so that none prepares on a version another is replacing. Should one commit
    // first all the same (the turn is the database's: lost with its connection), this one
    // prepares again on the version that one made.
    const SharedTurn turn(ctx_.store.database(), "replans/" + id);
    for (int attempt = 1;; ++attempt) {
      if (const auto stored = replans_.find(id, vehicle, report.request_id)) {
        replay(*stored, canonical, report.request_id, res);
        return;
      }
      if (attempt > kAttempts) {
        throw Error(ErrorCode::kConflict, "mission " + id + "'s plan changed " +
                                              std::to_string(kAttempts) +
                                              " times while this replan was prepared; retry");
      }
      if (try_replan(id, vehicle, mission, report, canonical, start, res)) return;
    }
  }

 private:
  static constexpr int kAttempts = 5;

  static void replay(const StoredReplan& stored, const std::string& canonical,
                     const std::string& request_id, httplib::Response& res) {
    if (stored.request != canonical) {
      throw Error(ErrorCode::kConflict,
                  "request_id \"" + request_id + "\" was already used with a different request",
                  "/request_id");
    }
    res.set_header("Idempotent-Replay", "true");
    res.status = 200;
    res.set_content(stored.answer, kJsonType);
  }

  // One attempt on the latest plan version; false when another replica's replan committed a
  // newer one first (nothing stored).
  bool try_replan(const std::string& id, const std::string& vehicle,
                  const std::shared_ptr<const protocol::Mission>& mission,
                  const protocol::ReplanRequest& report, const std::string& canonical,
                  std::chrono::steady_clock::time_point start, httplib::Response& res) {
    PlanStateCache& cache = ctx_.missions.plan_states();
    const std::pair<PlanRecord, protocol::Plan> current = current_plan(id);
    const protocol::Plan& plan = current.second;
    // Looked up again under the lock: a replan that waited may find the state the one before
    // it rebuilt, instead of building the matrix a second time.
    auto planning = cache.get(id);
    if (!planning) planning = MissionPlanning{mission, planner::plan_state_layout(*mission)};
    const planner::PreparedReplan replan = planner::prepare_replan(
        *mission, *planning->state, plan, current.first.version, vehicle, report);
    // The state may have grown (a group built after a restart): store it again.
    cache.put(id, *planning);

    const nlohmann::json summary =
        protocol::to_json(planner::replan_summary(replan, report.request_id, seconds_since(start)));
    const std::optional<StoredReplan> committed = replans_.commit(
        id, vehicle, report.request_id, canonical, current.first.version, [&](int version) {
          protocol::Plan next = plan;
          planner::apply_replan(*mission, next, replan, version);
          nlohmann::json answer =
              protocol::vehicle_plan_document(id, version, next, next.vehicles[replan.vehicle]);
          answer["replan"] = summary;
          return std::make_pair(json_text(protocol::to_json(next)), json_text(answer));
        });
    if (!committed) return false;
    if (committed->replayed) {
      replay(*committed, canonical, report.request_id, res);
      return true;
    }
    const StoredReplan& stored = *committed;
    ctx_.events.publish(id, "replan",
                        {{"vehicle", vehicle},
                         {"plan_version", stored.plan_version},
                         {"request_id", report.request_id},
                         {"tasks", replan.part.tasks}});
    ctx_.metrics.record_replan(seconds_since(start));
    res.status = 200;
    res.set_content(stored.answer, kJsonType);
    return true;
  }

  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  // The latest plan of a mission that is ready; kConflict before there is one.
  std::pair<PlanRecord, protocol::Plan> current_plan(const std::string& id) {
    const auto current = ctx_.store.mission(id);
    if (!current || current->status != "ready") {
      throw Error(ErrorCode::kConflict, "mission " + id + " is " +
                                            (current ? current->status : "gone") +
                                            ", not ready: no plan to replan yet");
    }
    auto latest = ctx_.missions.latest_plan(id);
    if (!latest) throw Error(ErrorCode::kConflict, "mission " + id + " has no plan yet");
    protocol::Plan plan = protocol::parse_plan(nlohmann::json::parse(latest->json));
    return {std::move(*latest), std::move(plan)};
  }

  ServerContext& ctx_;
  ReplanStore replans_;
  RateLimiter limiter_;
};

}  // namespace

void add_replan_routes(ServerContext& ctx) {
  auto service = std::make_shared<ReplanService>(ctx);
  ctx.route("/v1/missions/{id}/vehicles/{vehicle}/replan", "POST",
            [service](const httplib::Request& req, httplib::Response& res) {
              service->handle(req, res);
            });
}

}  // namespace waverley::server
