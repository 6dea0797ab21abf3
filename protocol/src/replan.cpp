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

VehicleBelief parse_vehicle_belief(const nlohmann::json& body, const std::string& path) {
  const JsonReader root(body, path);
  ObjectReader o = root.object();
  VehicleBelief b;
  b.energy_scale = o.number_or("energy_scale", b.energy_scale, Bound::open(0.0, 100.0));
  b.energy_scale_std = o.number_or("energy_scale_std", 0.0, Bound::closed(0.0, 100.0));
  if (auto worlds = o.optional("worlds")) {
    ObjectReader w = worlds->object();
    const JsonReader index = w.required("index");
    const std::size_t n = index.array_size();
    // One value per world of index, or the key absent (`fallback` then).
    const auto per_world = [&](std::string_view key, const Bound& bound, double fallback) {
      std::vector<double> out(n, fallback);
      if (auto values = w.optional(key)) {
        if (values->array_size() != n) {
          values->fail("expected " + std::to_string(n) + " values, one per world of index");
        }
        out = values->numbers(bound);
      }
      return out;
    };
    const std::vector<double> weight = per_world("weight", Bound::non_negative(), 1.0);
    const std::vector<double> scale = per_world("scale", Bound::open(0.0, 100.0), b.energy_scale);
    const std::vector<double> scale_std =
        per_world("scale_std", Bound::closed(0.0, 100.0), b.energy_scale_std);
    double total = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const int world = static_cast<int>(index.element(i).integer(0, 1'000'000));
      if (!b.worlds.emplace(world, WorldBelief{weight[i], scale[i], scale_std[i]}).second) {
        index.element(i).fail("world " + std::to_string(world) + " listed twice");
      }
      total += weight[i];
    }
    if (n > 0 && !(total > 0.0)) w.required("weight").fail("expected a weight > 0");
    w.finish();
  }
  if (auto u = o.optional("usable_j")) b.usable_j = u->number(Bound::non_negative());
  if (auto u = o.optional("usable_std_j")) b.usable_std_j = u->number(Bound::non_negative());
  if (auto wind = o.optional("wind")) {
    ObjectReader w = wind->object();
    const Bound speed = Bound::closed(-100.0, 100.0);
    b.wind = MeasuredWind{w.number("east_mps", speed), w.number("north_mps", speed),
                          w.number("gust_mps", Bound::closed(0.0, 100.0)),
                          w.number("seconds", Bound::non_negative())};
    w.finish();
  }
  o.finish();
  return b;
}

nlohmann::json to_json(const VehicleBelief& b) {
  nlohmann::json j = {{"energy_scale", b.energy_scale}, {"energy_scale_std", b.energy_scale_std}};
  if (!b.worlds.empty()) {
    nlohmann::json index = nlohmann::json::array(), weight = nlohmann::json::array(),
                   scale = nlohmann::json::array(), scale_std = nlohmann::json::array();
    for (const auto& [world, w] : b.worlds) {
      index.push_back(world);
      weight.push_back(w.weight);
      scale.push_back(w.scale);
      scale_std.push_back(w.scale_std);
    }
    j["worlds"] = {{"index", std::move(index)},
                   {"weight", std::move(weight)},
                   {"scale", std::move(scale)},
                   {"scale_std", std::move(scale_std)}};
  }
  if (b.usable_j) j["usable_j"] = *b.usable_j;
  if (b.usable_std_j) j["usable_std_j"] = *b.usable_std_j;
  if (b.wind) {
    j["wind"] = {{"east_mps", b.wind->east_mps},
                 {"north_mps", b.wind->north_mps},
                 {"gust_mps", b.wind->gust_mps},
                 {"seconds", b.wind->seconds}};
  }
  return j;
}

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
  if (auto belief = o.optional("belief")) {
    r.belief = parse_vehicle_belief(belief->json(), belief->path());
  }
  if (auto reason = o.optional("reason")) r.reason = reason->named<ReplanReason>();
  o.finish();
  return r;
}

nlohmann::json to_json(const ReplanRequest& r) {
  nlohmann::json location =
      r.location_geo
          ? nlohmann::json{{"lat", r.location_geo->lat_deg}, {"lon", r.location_geo->lon_deg}}
          : nlohmann::json{{"x", r.location_local.east_m}, {"y", r.location_local.north_m}};
  nlohmann::json j = {{"request_id", r.request_id},
                      {"plan_version", r.plan_version},
                      {"completed", r.completed},
                      {"skipped", r.skipped},
                      {"task_energies", r.task_energies_j},
                      {"location", std::move(location)},
                      {"energy_consumed_j", r.energy_consumed_j}};
  if (r.belief) j["belief"] = to_json(*r.belief);
  if (r.reason != ReplanReason::kNone) j["reason"] = std::string(core::name_of(r.reason));
  return j;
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
          {"total_s", s.total_s},
          {"kept_route", s.kept_route}};
}

}  // namespace waverley::protocol
