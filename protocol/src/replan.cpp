#include "waverley/protocol/replan.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"

#include <set>

namespace waverley::protocol {
namespace {

std::vector<std::string> task_list(ObjectReader& o, const char* key,
                                   const std::set<std::string>& tasks,
                                   std::set<std::string>& seen) {
  std::vector<std::string> out;
  const JsonReader list = o.required(key);
  for (const JsonReader& item : list.elements()) {
    std::string id = item.string();
    if (!tasks.count(id)) item.fail("unknown task \"" + id + "\"");
    if (!seen.insert(id).second) item.fail("task \"" + id + "\" is listed twice");
    out.push_back(std::move(id));
  }
  return out;
}

void read_location(const JsonReader& where, const Mission& mission, ReplanRequest& r) {
  ObjectReader l = where.object();
  LocalPoint local;
  if (l.has("lat") || l.has("lon")) {
    l.exclusive("lat", "x");
    l.exclusive("lon", "y");
    const LatLon geo{l.number("lat", Bound::closed(-90, 90)),
                     l.number("lon", Bound::closed(-180, 180))};
    r.location_geo = geo;
    try {
      local = LocalFrame(mission.home_geo).to_local(geo);
    } catch (const std::exception&) {
      where.fail("the location cannot be projected in the mission's UTM zone");
    }
  } else {
    local = {l.number("x", Bound::any()), l.number("y", Bound::any())};
    r.location_local = local;
  }
  l.finish();
  if (!(distance_m(local, {0.0, 0.0}) <= kMaxReplanDistanceKm * 1000.0)) {
    where.fail("the location is over " + std::to_string(static_cast<int>(kMaxReplanDistanceKm)) +
               " km from the mission home");
  }
}

}  // namespace

ReplanRequest parse_replan_request(const nlohmann::json& body, const Mission& mission) {
  const JsonReader root(body, "");
  ObjectReader o = root.object();
  ReplanRequest r;
  {
    const JsonReader id = o.required("request_id");
    r.request_id = id.string();
    if (r.request_id.empty() || r.request_id.size() > 128) {
      id.fail("expected a string of 1 to 128 characters");
    }
  }
  {
    // integer(lo, hi) does not check lo for values parsed as unsigned: check here too.
    const JsonReader version = o.required("plan_version");
    const std::int64_t v = version.integer(1, 1'000'000'000);
    if (v < 1) version.fail("expected an integer in [1, 1000000000]");
    r.plan_version = static_cast<int>(v);
  }
  std::set<std::string> tasks;
  for (const Task& t : mission.tasks) tasks.insert(t.id);
  std::set<std::string> seen;
  r.completed = task_list(o, "completed", tasks, seen);
  r.skipped = task_list(o, "skipped", tasks, seen);
  if (auto energies = o.optional("task_energies")) {
    const ObjectReader e = energies->object();
    for (const auto& [id, value] : energies->json().items()) {
      const JsonReader v(value, e.field_path(id));
      if (!tasks.count(id)) v.fail("unknown task \"" + id + "\"");
      r.task_energies_j[id] = v.number(Bound::non_negative());
    }
  }
  read_location(o.required("location"), mission, r);
  r.energy_consumed_j = o.number("energy_consumed_j", Bound::non_negative());
  o.finish();
  return r;
}

nlohmann::json to_json(const ReplanRequest& r) {
  nlohmann::json location =
      r.location_geo
          ? nlohmann::json{{"lat", r.location_geo->lat_deg}, {"lon", r.location_geo->lon_deg}}
          : nlohmann::json{{"x", r.location_local.east_m}, {"y", r.location_local.north_m}};
  return {{"request_id", r.request_id},
          {"plan_version", r.plan_version},
          {"completed", r.completed},
          {"skipped", r.skipped},
          {"task_energies", r.task_energies_j},
          {"location", std::move(location)},
          {"energy_consumed_j", r.energy_consumed_j}};
}

nlohmann::json to_json(const ReplanSummary& s) {
  return {{"request_id", s.request_id},
          {"budget_j", s.budget_j},
          {"energy_consumed_j", s.energy_consumed_j},
          {"replan_basis_j", s.replan_basis_j},
          {"status", std::string(core::name_of(s.status))},
          {"return_home", s.return_home},
          {"at_node", s.at_node.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.at_node)},
          {"row_samples", s.row_samples},
          {"row_s", s.row_s},
          {"solve_s", s.solve_s},
          {"time_limit_s", s.time_limit_s},
          {"total_s", s.total_s}};
}

}  // namespace waverley::protocol
