// Mission pieces common to both file formats: positions, task details, vehicles with their
// budgets, environment and planner options.
#include "mission_parts.hpp"

#include "waverley/protocol/error.hpp"

#include <GeographicLib/Constants.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

namespace waverley::protocol::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDefaultReserve = 0.2;  // MissionParseOptions: "the vessel battery minus 20 %"

std::string format_j(double x) {
  std::ostringstream out;
  out << x << " J";
  return out.str();
}

Vehicle parse_vehicle(ObjectReader o, const LocalFrame& frame, const MissionParseOptions& options) {
  Vehicle v;
  v.id = o.required("id").non_empty_string();

  const JsonReader vessel = o.required("vessel");
  if (vessel.json().is_string()) {
    v.vessel_ref = vessel.non_empty_string();
    const VesselResolver resolve =
        options.resolve_vessel ? options.resolve_vessel : default_vessel_resolver(".");
    // A referenced vessel lives in another document: its errors are reported at this field,
    // with the inner pointer in the message.
    try {
      v.vessel = parse_vessel(resolve(v.vessel_ref));
    } catch (const Error& e) {
      const std::string message =
          e.field().empty() ? e.message()
                            : "in vessel \"" + v.vessel_ref + "\": " + std::string(e.what());
      throw Error(e.code(), message, vessel.path());
    }
  } else if (vessel.json().is_object()) {
    v.vessel = parse_vessel(vessel.json(), vessel.path());
    if (const auto ref = o.optional("vessel_ref")) v.vessel_ref = ref->string();
  } else {
    vessel.fail("expected a vessel name or file (string) or a vessel object");
  }

  if (const auto charge = o.optional("state_of_charge")) {
    v.state_of_charge = charge->number(Bound::open_closed(0.0, 1.0));
  }
  const double capacity = v.launch_energy_j();
  o.exclusive("budget_j", "reserve_fraction");
  if (const auto budget = o.optional("budget_j")) {
    v.budget_j = budget->number(Bound::positive());
    if (v.budget_j > capacity) {
      budget->fail("expected a positive number <= the battery capacity (" + format_j(capacity) +
                   (v.state_of_charge < 1.0 ? " at the state of charge" : "") + ")");
    }
  } else if (const auto reserve = o.optional("reserve_fraction")) {
    v.reserve_fraction = reserve->number(Bound::closed_open(0.0, 1.0));
    v.budget_j = capacity * (1.0 - *v.reserve_fraction);
  } else {
    throw Error(ErrorCode::kMissingField, "missing required field (or give \"reserve_fraction\")",
                o.field_path("budget_j"));
  }

  if (const auto start = o.optional("start")) {
    v.start = parse_position(*start, frame);
  } else {
    v.start = make_position(frame.origin(), frame, o.path());
  }
  if (const auto speed = o.optional("cruise_speed_mps")) {
    v.cruise_speed_mps = speed->number(
        Bound::closed(v.vessel.control.min_speed_mps, v.vessel.control.max_speed_mps));
  }
  o.finish();
  return v;
}

}  // namespace

LatLon parse_latlon(ObjectReader& o) {
  LatLon p;
  p.lat_deg = o.number("lat", Bound::closed(-90.0, 90.0));
  p.lon_deg = o.number("lon", Bound::closed(-180.0, 180.0));
  return p;
}

Position make_position(LatLon geo, const LocalFrame& frame, const std::string& path) {
  Position p{geo, {}};
  try {
    p.local = frame.to_local(geo);
  } catch (const GeographicLib::GeographicErr& e) {
    throw_invalid(path, std::string("cannot project about the mission home: ") + e.what());
  }
  check_mission_radius(p.local, path);
  return p;
}

void check_mission_radius(LocalPoint p, const std::string& path) {
  // Far beyond any small-vehicle mission, and where a forced-zone UTM frame stops being a
  // sensible local frame; usually swapped latitude/longitude or a sign slip.
  const double d = std::hypot(p.east_m, p.north_m);
  if (!(d <= kMaxMissionRadiusM)) {
    std::ostringstream out;
    out << "is " << std::round(d / 1000.0) << " km from the mission home; positions must be "
        << "within " << kMaxMissionRadiusM / 1000.0 << " km (latitude and longitude swapped?)";
    throw_invalid(path, out.str());
  }
}

Position parse_position(const JsonReader& r, const LocalFrame& frame) {
  ObjectReader o = r.object();
  const bool geo = o.has("lat") || o.has("lon");
  const bool local = o.has("east_m") || o.has("north_m");
  if (geo && local) {
    r.fail("give either \"lat\"/\"lon\" or \"east_m\"/\"north_m\", not both");
  }
  Position p;
  if (local) {
    p.local.east_m = o.number("east_m");
    p.local.north_m = o.number("north_m");
    check_mission_radius(p.local, r.path());
    try {
      p.geo = frame.to_latlon(p.local);
    } catch (const GeographicLib::GeographicErr& e) {
      r.fail(std::string("cannot convert to latitude/longitude: ") + e.what());
    }
  } else {
    p = make_position(parse_latlon(o), frame, r.path());
  }
  o.finish();
  return p;
}

void parse_task_details(ObjectReader& o, Task& task) {
  task.reward = o.number("reward", Bound::non_negative());
  if (const auto kind = o.optional("kind")) {
    task.kind = kind->named<TaskKind>();
  }
  const auto hold = o.optional("hold_s");
  if (task.kind == TaskKind::kHold) {
    if (!hold) throw_missing(o.field_path("hold_s"));
    task.hold_s = hold->number(Bound::positive());
  } else if (hold) {
    hold->fail("only allowed for kind \"hold\"");
  }
}

void check_task_ids(const std::vector<Task>& tasks, const std::vector<std::string>& id_paths) {
  std::set<std::string> seen;
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    if (tasks[i].id == "home") {
      throw_invalid(id_paths[i], "task id \"home\" is reserved for the rendezvous");
    }
    if (!seen.insert(tasks[i].id).second) {
      throw_invalid(id_paths[i], "duplicate task id \"" + tasks[i].id + "\"");
    }
  }
}

std::vector<Vehicle> parse_vehicles(const std::optional<JsonReader>& vehicles,
                                    const std::string& missing_path, const LocalFrame& frame,
                                    const MissionParseOptions& options) {
  std::vector<Vehicle> out;
  if (!vehicles) {
    if (!options.default_vessel) {
      throw Error(ErrorCode::kMissingField, "no vehicles given and no default vessel",
                  missing_path);
    }
    Vehicle v;
    v.id = "vehicle-1";
    v.vessel = *options.default_vessel;
    const double capacity = v.battery_capacity_j();
    if (options.default_budget_j) {
      if (!(*options.default_budget_j > 0.0 && *options.default_budget_j <= capacity)) {
        throw_invalid(missing_path, "default budget must be in (0, " + format_j(capacity) + "]");
      }
      v.budget_j = *options.default_budget_j;
    } else {
      v.reserve_fraction = kDefaultReserve;
      v.budget_j = capacity * (1.0 - kDefaultReserve);
    }
    v.start = make_position(frame.origin(), frame, missing_path);
    out.push_back(std::move(v));
    return out;
  }
  if (vehicles->array_size() == 0) vehicles->fail("expected at least one vehicle");
  std::set<std::string> ids;
  for (const auto& e : vehicles->elements()) {
    out.push_back(parse_vehicle(e.object(), frame, options));
    if (!ids.insert(out.back().id).second) {
      throw_invalid(json_pointer_append(e.path(), "id"),
                    "duplicate vehicle id \"" + out.back().id + "\"");
    }
  }
  return out;
}

Environment parse_environment(const JsonReader& r) {
  Environment env;
  ObjectReader o = r.object();
  if (const auto wind = o.optional("wind")) {
    ObjectReader w = wind->object();
    env.wind_speed_mps = w.number_or("speed_mps", 0.0, Bound::non_negative());
    env.wind_from_deg = w.number_or("from_deg", 0.0, Bound::closed(0.0, 360.0));
    env.gust_mps = w.number_or("gust_mps", 0.0, Bound::non_negative());
    w.finish();
  }
  if (const auto current = o.optional("current")) {
    ObjectReader c = current->object();
    env.current_speed_mps = c.number_or("speed_mps", 0.0, Bound::non_negative());
    env.current_to_deg = c.number_or("to_deg", 0.0, Bound::closed(0.0, 360.0));
    c.finish();
  }
  env.wind_speed_sigma =
      o.number_or("wind_speed_sigma", env.wind_speed_sigma, Bound::non_negative());
  env.wind_direction_sigma_deg =
      o.number_or("wind_direction_sigma_deg", env.wind_direction_sigma_deg, Bound::closed(0, 180));
  env.current_speed_sigma =
      o.number_or("current_speed_sigma", env.current_speed_sigma, Bound::non_negative());
  env.current_direction_sigma_deg = o.number_or(
      "current_direction_sigma_deg", env.current_direction_sigma_deg, Bound::closed(0, 180));
  o.finish();
  return env;
}

PlannerOptions parse_planner(const JsonReader& r) {
  PlannerOptions p;
  ObjectReader o = r.object();
  if (const auto mode = o.optional("mode")) {
    p.mode = mode->named<TrajectoryMode>();
  }
  if (const auto samples = o.optional("samples")) {
    p.samples = static_cast<int>(samples->integer(1, 10'000'000));
  }
  if (const auto scenarios = o.optional("scenarios")) {
    p.scenarios = static_cast<int>(scenarios->integer(1, p.samples));
  } else {
    p.scenarios = std::min(p.scenarios, p.samples);
  }
  if (const auto routes = o.optional("route_scenarios")) {
    p.route_scenarios = static_cast<int>(routes->integer(1, 100'000));
  }
  if (const auto fill = o.optional("fill_attempts")) {
    p.fill_attempts = static_cast<int>(fill->integer(0, 1'000));
  }
  if (const auto seed = o.optional("seed")) p.seed = seed->unsigned_integer();
  if (const auto threads = o.optional("threads")) {
    p.threads = static_cast<int>(threads->integer(0, 1024));
  }
  p.time_limit_s = o.number_or("time_limit_s", p.time_limit_s, Bound::positive());
  if (const auto risk = o.optional("risk")) {
    ObjectReader k = risk->object();
    if (const auto mode = k.optional("mode")) {
      p.risk.mode = mode->named<RiskMode>();
    }
    p.risk.alpha = k.number_or("alpha", p.risk.alpha, Bound::open(0.0, 1.0));
    if (const auto run_out = k.optional("run_out_alpha")) {
      p.risk.run_out_alpha = run_out->number(Bound::closed_open(-1.0, 1.0));
      if (p.risk.run_out_alpha == 0.0) {
        run_out->fail("expected a probability in (0, 1), or < 0 to leave running out unbounded");
      }
    }
    k.finish();
  }
  if (const auto checks = o.optional("checks")) p.checks = checks->named<SupervisorChecks>();
  p.delta_b = o.number_or("delta_b", p.delta_b, Bound::closed(-1.0, 1.0));
  p.delta_p = o.number_or("delta_p", p.delta_p, Bound::closed(-1.0, 1.0));
  p.delta_t = o.number_or("delta_t", p.delta_t, Bound::closed(-1.0, 1.0));
  p.delta_r = o.number_or("delta_r", p.delta_r, Bound::closed(-1.0, 1.0));
  p.expected_turn_rad =
      o.number_or("expected_turn_rad", p.expected_turn_rad, Bound::closed(0.0, kPi));
  o.finish();
  return p;
}

void check_version(const JsonReader& r) {
  if (r.integer(-1000000, 1000000) != kProtocolVersion) {
    throw Error(
        ErrorCode::kUnsupported,
        "unsupported version (this build reads version " + std::to_string(kProtocolVersion) + ")",
        r.path());
  }
}

void parse_mission_settings(ObjectReader& o, const LocalFrame& frame,
                            const MissionParseOptions& options, Mission& m) {
  m.vehicles = parse_vehicles(o.optional("vehicles"), o.field_path("vehicles"), frame, options);
  if (const auto ordered = o.optional("ordered")) m.ordered = ordered->boolean();
  if (const auto env = o.optional("environment")) m.environment = parse_environment(*env);
  if (const auto planner = o.optional("planner")) m.planner = parse_planner(*planner);
  o.finish();
}

}  // namespace waverley::protocol::detail
