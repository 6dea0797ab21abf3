// POST /v1/missions/{id}/vehicles/{vehicle}/replan (issue 4, SPEC §3 "Replan request"): the
// vehicle's new route from where it is with the energy it has left. Runs on the HTTP thread
// (only the legs from the location are simulated; the planning state is cached), serialised
// per mission so that each replan builds on the latest plan version, idempotent on request_id.
#include "context.hpp"
#include "replan_store.hpp"

#include "waverley/planner/replan.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <set>

namespace waverley::server {
namespace {

struct ReplanBody {
  std::string request_id;
  int plan_version = 0;
  std::vector<std::string> completed, skipped;
  std::map<std::string, double> task_energies;
  planner::ReplanRequest request;  // location and energy filled in
};

constexpr double kMaxLocationKm = 50.0;

std::vector<std::string> task_list(protocol::ObjectReader& o, const char* key,
                                   const std::set<std::string>& tasks,
                                   std::set<std::string>& seen) {
  std::vector<std::string> out;
  const protocol::JsonReader list = o.required(key);
  for (const protocol::JsonReader& item : list.elements()) {
    std::string id = item.string();
    if (!tasks.count(id)) item.fail("unknown task \"" + id + "\"");
    if (!seen.insert(id).second) item.fail("task \"" + id + "\" is listed twice");
    out.push_back(std::move(id));
  }
  return out;
}

ReplanBody parse_replan_body(const nlohmann::json& j, const protocol::Mission& mission) {
  const protocol::JsonReader root(j, "");
  protocol::ObjectReader o = root.object();
  ReplanBody b;
  {
    const protocol::JsonReader id = o.required("request_id");
    b.request_id = id.string();
    if (b.request_id.empty() || b.request_id.size() > 128) {
      id.fail("expected a string of 1 to 128 characters");
    }
  }
  {
    // integer(lo, hi) does not check lo for values parsed as unsigned: check here too.
    const protocol::JsonReader version = o.required("plan_version");
    const std::int64_t v = version.integer(1, 1'000'000'000);
    if (v < 1) version.fail("expected an integer in [1, 1000000000]");
    b.plan_version = static_cast<int>(v);
  }
  std::set<std::string> tasks;
  for (const protocol::Task& t : mission.tasks) tasks.insert(t.id);
  std::set<std::string> seen;
  b.completed = task_list(o, "completed", tasks, seen);
  b.skipped = task_list(o, "skipped", tasks, seen);
  if (auto energies = o.optional("task_energies")) {
    const protocol::ObjectReader e = energies->object();
    for (const auto& [id, value] : energies->json().items()) {
      const protocol::JsonReader v(value, e.field_path(id));
      if (!tasks.count(id)) v.fail("unknown task \"" + id + "\"");
      b.task_energies[id] = v.number(protocol::Bound::non_negative());
    }
  }
  {
    const protocol::JsonReader where = o.required("location");
    protocol::ObjectReader l = where.object();
    const protocol::LocalFrame frame(mission.home_geo);
    protocol::LocalPoint local;
    if (l.has("lat") || l.has("lon")) {
      l.exclusive("lat", "x");
      l.exclusive("lon", "y");
      const protocol::LatLon geo{l.number("lat", protocol::Bound::closed(-90, 90)),
                                 l.number("lon", protocol::Bound::closed(-180, 180))};
      b.request.location_geo = geo;
      try {
        local = frame.to_local(geo);
      } catch (const std::exception&) {
        where.fail("the location cannot be projected in the mission's UTM zone");
      }
    } else {
      local = {l.number("x", protocol::Bound::any()), l.number("y", protocol::Bound::any())};
      b.request.location_local = local;
    }
    l.finish();
    if (!(protocol::distance_m(local, {0.0, 0.0}) <= kMaxLocationKm * 1000.0)) {
      where.fail("the location is over " + std::to_string(static_cast<int>(kMaxLocationKm)) +
                 " km from the mission home");
    }
  }
  b.request.energy_consumed_j = o.number("energy_consumed_j", protocol::Bound::non_negative());
  o.finish();
  b.request.completed = b.completed;
  b.request.skipped = b.skipped;
  return b;
}

std::vector<std::string> strings(const nlohmann::json& j, const char* key) {
  std::vector<std::string> out;
  if (j.contains(key) && j[key].is_array()) {
    for (const auto& s : j[key]) out.push_back(s.get<std::string>());
  }
  return out;
}

class ReplanService {
 public:
  explicit ReplanService(ServerContext& ctx) : ctx_(ctx), replans_(ctx.store.database()) {}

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
    const nlohmann::json document = parse_body_json(req.body);
    ReplanBody body = parse_replan_body(document, *mission);
    const std::string canonical = document.dump();

    const std::shared_ptr<std::mutex> lock_ptr = cache.mission_lock(id);
    std::lock_guard lock(*lock_ptr);
    if (const auto stored = replans_.find(id, vehicle, body.request_id)) {
      if (stored->request != canonical) {
        throw Error(
            ErrorCode::kConflict,
            "request_id \"" + body.request_id + "\" was already used with a different request",
            "/request_id");
      }
      res.set_header("Idempotent-Replay", "true");
      res.status = 200;
      res.set_content(stored->answer, kJsonType);
      return;
    }
    const auto current = ctx_.store.mission(id);
    if (!current || current->status != "ready") {
      throw Error(ErrorCode::kConflict, "mission " + id + " is " +
                                            (current ? current->status : "gone") +
                                            ", not ready: no plan to replan yet");
    }
    const auto latest = ctx_.missions.latest_plan(id);
    if (!latest) throw Error(ErrorCode::kConflict, "mission " + id + " has no plan yet");
    nlohmann::json plan = nlohmann::json::parse(latest->json);
    nlohmann::json* part = nullptr;
    std::vector<std::string> unavailable;
    for (auto& v : plan["vehicles"]) {
      if (v["id"] == vehicle) {
        part = &v;
      } else {
        for (const auto* key : {"tasks", "completed"}) {
          for (auto& t : strings(v, key)) unavailable.push_back(std::move(t));
        }
      }
    }
    if (!part) throw Error(ErrorCode::kNotFound, "mission " + id + " has no vehicle " + vehicle);
    const int route_version = part->value("route_version", 0);
    if (body.plan_version < route_version || body.plan_version > latest->version) {
      throw Error(ErrorCode::kConflict,
                  "plan_version " + std::to_string(body.plan_version) +
                      (body.plan_version > latest->version
                           ? " does not exist"
                           : " is stale: the route of " + vehicle + " changed in version " +
                                 std::to_string(route_version)) +
                      "; the current plan version is " + std::to_string(latest->version),
                  "/plan_version");
    }

    // Looked up again under the lock: a replan that waited may find the state the one before
    // it rebuilt, instead of building the matrix a second time.
    planning = cache.get(id);
    if (!planning) planning = MissionPlanning{mission, planner::plan_state_layout(*mission)};
    body.request.vehicle = vehicle;
    body.request.route = strings(*part, "tasks");
    body.request.unavailable = std::move(unavailable);
    body.request.replan_basis_j = part->value("replan_basis_j", part->value("energy_mean_j", 0.0));
    const planner::ReplanOutcome outcome =
        planner::replan_vehicle(*mission, *planning->state, body.request);
    // The state may have grown (a group built after a restart): store it again.
    cache.put(id, *planning);

    nlohmann::json new_part = planner::to_json(outcome.plan);
    new_part["completed"] = body.completed;
    new_part["skipped"] = body.skipped;
    nlohmann::json energies = part->value("task_energies_j", nlohmann::json::object());
    for (const auto& [task, joules] : body.task_energies) energies[task] = joules;
    new_part["task_energies_j"] = energies;
    new_part["return_home"] = outcome.return_home;
    new_part["replan_status"] = outcome.status;
    const double total_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const nlohmann::json replan = {
        {"request_id", body.request_id},
        {"budget_j", outcome.budget_j},
        {"energy_consumed_j", body.request.energy_consumed_j},
        {"replan_basis_j", body.request.replan_basis_j},
        {"status", outcome.status},
        {"return_home", outcome.return_home},
        {"at_node",
         outcome.at_node.empty() ? nlohmann::json(nullptr) : nlohmann::json(outcome.at_node)},
        {"row_samples", outcome.row_samples},
        {"row_s", outcome.row_s},
        {"solve_s", outcome.solve_s},
        {"time_limit_s", outcome.time_limit_s},
        {"total_s", total_s}};

    const StoredReplan stored =
        replans_.commit(id, vehicle, body.request_id, canonical, [&](int version) {
          new_part["route_version"] = version;
          *part = new_part;
          refresh_totals(plan, *mission);
          const nlohmann::json answer = {{"mission", id},
                                         {"plan_version", version},
                                         {"status", plan["status"]},
                                         {"method", plan["method"]},
                                         {"vehicle", new_part},
                                         {"replan", replan}};
          return std::make_pair(plan.dump(), answer.dump());
        });
    ctx_.events.publish(id, "replan",
                        {{"vehicle", vehicle},
                         {"plan_version", stored.plan_version},
                         {"request_id", body.request_id},
                         {"tasks", new_part["tasks"]}});
    ctx_.metrics.record_replan(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    res.status = 200;
    res.set_content(stored.answer, kJsonType);
  }

 private:
  // Plan-wide reward and the tasks no vehicle holds or has done, after a part changed.
  static void refresh_totals(nlohmann::json& plan, const protocol::Mission& mission) {
    std::set<std::string> held;
    double reward = 0.0;
    for (const auto& v : plan["vehicles"]) {
      for (const auto& t : strings(v, "tasks")) held.insert(t);
      for (const auto& t : strings(v, "completed")) held.insert(t);
      reward += v.value("reward", 0.0);
    }
    nlohmann::json unassigned = nlohmann::json::array();
    for (const protocol::Task& t : mission.tasks) {
      if (!held.count(t.id)) unassigned.push_back(t.id);
    }
    plan["unassigned"] = unassigned;
    plan["reward"] = reward;
  }

  ServerContext& ctx_;
  ReplanStore replans_;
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
