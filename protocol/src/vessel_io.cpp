// Vessel <-> JSON. Keys are the struct member names; the physics is validated here so that the
// energy model and the agent can trust any Vessel they are given.
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace waverley::protocol {
namespace {

using nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

// Hydrodynamic derivatives in the SNAME convention are <= 0; an optional key defaults to 0.
double derivative(ObjectReader& o, std::string_view key) {
  return o.number_or(key, 0.0, Bound::non_positive());
}

Hull parse_hull(ObjectReader o) {
  Hull h;
  h.mass_kg = o.number("mass_kg", Bound::positive());
  h.x_g_m = o.number_or("x_g_m", 0.0);
  h.inertia_z_kgm2 = o.number("inertia_z_kgm2", Bound::positive());
  h.x_udot = derivative(o, "x_udot");
  h.y_vdot = derivative(o, "y_vdot");
  h.y_rdot = o.number_or("y_rdot", 0.0);  // cross terms take either sign
  h.n_vdot = o.number_or("n_vdot", 0.0);
  h.n_rdot = derivative(o, "n_rdot");
  h.x_u = derivative(o, "x_u");
  h.y_v = derivative(o, "y_v");
  h.y_r = o.number_or("y_r", 0.0);
  h.n_v = o.number_or("n_v", 0.0);
  h.n_r = derivative(o, "n_r");
  h.x_uu = derivative(o, "x_uu");
  h.y_vv = derivative(o, "y_vv");
  h.n_rr = derivative(o, "n_rr");
  h.frontal_area_m2 = o.number_or("frontal_area_m2", 0.0, Bound::non_negative());
  h.lateral_area_m2 = o.number_or("lateral_area_m2", 0.0, Bound::non_negative());
  h.length_m = o.number_or("length_m", 0.0, Bound::non_negative());
  // Surge must be damped somewhere, or a constant thrust accelerates for ever.
  if (h.x_u == 0.0 && h.x_uu == 0.0) {
    throw_invalid(o.field_path("x_u"), "surge damping x_u or x_uu must be negative");
  }
  o.finish();
  return h;
}

PowerCurve parse_power(ObjectReader o) {
  PowerCurve p;
  p.k_forward = o.number("k_forward", Bound::non_negative());
  p.k_reverse = o.number("k_reverse", Bound::non_negative());
  p.exponent = o.number("exponent", Bound::closed(1.0, 3.0));
  p.dead_band_n = o.number_or("dead_band_n", 0.0, Bound::non_negative());
  o.finish();
  return p;
}

CommandMap parse_command(ObjectReader o) {
  CommandMap c;
  c.law = o.required("law").named<CommandLaw>();
  c.k1 = o.number("k1", Bound::positive());
  if (c.law == CommandLaw::kLinear) {
    c.k0 = o.number_or("k0", 0.0, Bound::non_negative());
    c.k1_reverse = o.number_or("k1_reverse", 0.0, Bound::non_negative());
  } else {
    c.k0 = o.number_or("k0", 0.0, Bound::closed(0.0, 0.0));
    c.k1_reverse = o.number("k1_reverse", Bound::positive());
  }
  c.dead_band = o.number_or("dead_band", 0.0, Bound::non_negative());
  c.full_scale = o.number("full_scale", Bound::positive());
  o.finish();
  return c;
}

Thruster parse_thruster(ObjectReader o) {
  Thruster t;
  t.name = o.required("name").non_empty_string();
  t.x_m = o.number("x_m");
  t.y_m = o.number("y_m");
  t.f_min_n = o.number("f_min_n", Bound::non_positive());
  t.f_max_n = o.number("f_max_n", Bound::non_negative());
  if (t.f_max_n - t.f_min_n <= 0.0) {
    throw_invalid(o.field_path("f_max_n"), "thrust range is empty (f_min_n = f_max_n = 0)");
  }
  t.time_constant_s = o.number_or("time_constant_s", 0.0, Bound::non_negative());
  t.power = parse_power(o.required("power").object());
  t.command = parse_command(o.required("command").object());
  o.finish();
  return t;
}

AllocationConfig parse_allocation_config(ObjectReader o, std::size_t thrusters) {
  AllocationConfig a;
  const auto sized = [&](std::string_view key, const Bound& bound) {
    const JsonReader r = o.required(key);
    if (r.array_size() != thrusters) {
      r.fail("expected an array of " + std::to_string(thrusters) + " numbers (one per thruster)");
    }
    return r.numbers(bound);
  };
  a.azimuth_rad = sized("azimuth_rad", Bound::closed(-2 * kPi, 2 * kPi));
  a.thrust_weight = sized("thrust_weight", Bound::positive());
  if (const auto slack = o.optional("slack_weight")) {
    if (slack->array_size() != 3) slack->fail("expected an array of 3 numbers (X, Y, N)");
    const auto w = slack->numbers(Bound::positive());
    for (std::size_t i = 0; i < 3; ++i) a.slack_weight[i] = w[i];
  }
  o.finish();
  return a;
}

Pid parse_pid(ObjectReader o) {
  Pid p;
  p.kp = o.number("kp", Bound::non_negative());
  p.ki = o.number("ki", Bound::non_negative());
  p.kd = o.number("kd", Bound::non_negative());
  p.output_limit = o.number("output_limit", Bound::non_negative());
  o.finish();
  return p;
}

Control parse_control(ObjectReader o) {
  Control c;
  c.rate_hz = o.number_or("rate_hz", c.rate_hz, Bound::positive());
  c.min_speed_mps = o.number("min_speed_mps", Bound::positive());
  c.cruise_speed_mps = o.number("cruise_speed_mps", Bound::at_least(c.min_speed_mps));
  c.max_speed_mps = o.number("max_speed_mps", Bound::at_least(c.cruise_speed_mps));
  c.max_accel_mps2 = o.number("max_accel_mps2", Bound::positive());
  c.max_yaw_rate_rps = o.number("max_yaw_rate_rps", Bound::positive());
  c.max_yaw_accel_rps2 = o.number("max_yaw_accel_rps2", Bound::positive());
  c.arrival_radius_m = o.number("arrival_radius_m", Bound::positive());
  c.hold_yaw_tolerance_rad = o.number("hold_yaw_tolerance_rad", Bound::open_closed(0.0, kPi));
  c.los_heading_gate_rad =
      o.number_or("los_heading_gate_rad", c.los_heading_gate_rad, Bound::open_closed(0.0, kPi));
  c.surge = parse_pid(o.required("surge").object());
  c.yaw = parse_pid(o.required("yaw").object());
  c.dp_surge = parse_pid(o.required("dp_surge").object());
  c.dp_sway = parse_pid(o.required("dp_sway").object());
  c.dp_yaw = parse_pid(o.required("dp_yaw").object());
  o.finish();
  return c;
}

Battery parse_battery(ObjectReader o) {
  Battery b;
  b.capacity_j = o.number("capacity_j", Bound::positive());
  b.capacity_std_j = o.number_or("capacity_std_j", 0.0, Bound::non_negative());
  b.nominal_voltage_v = o.number("nominal_voltage_v", Bound::positive());
  b.warn_voltage_v = o.number("warn_voltage_v", Bound::open_closed(0.0, b.nominal_voltage_v));
  b.limit_voltage_v = o.number("limit_voltage_v", Bound::open_closed(0.0, b.warn_voltage_v));
  b.internal_resistance_ohm =
      o.number_or("internal_resistance_ohm", b.internal_resistance_ohm, Bound::closed(0.0, 10.0));
  b.supply_floor_v =
      o.number_or("supply_floor_v", b.warn_voltage_v, Bound::closed(0.0, b.nominal_voltage_v));
  o.finish();
  return b;
}

HotelLoad parse_hotel(ObjectReader o) {
  HotelLoad h;
  h.mean_w = o.number("mean_w", Bound::non_negative());
  h.std_w = o.number_or("std_w", 0.0, Bound::non_negative());
  o.finish();
  return h;
}

// True when the symmetric matrix `a` has a Cholesky factor with positive pivots.
bool positive_definite(const std::vector<std::vector<double>>& a) {
  const std::size_t n = a.size();
  std::vector<std::vector<double>> l(n, std::vector<double>(n, 0.0));
  for (std::size_t j = 0; j < n; ++j) {
    double pivot = a[j][j];
    for (std::size_t k = 0; k < j; ++k) pivot -= l[j][k] * l[j][k];
    // Relative to the diagonal: rounding must not pass a numerically singular matrix.
    if (!(pivot > 1e-12 * a[j][j])) return false;
    l[j][j] = std::sqrt(pivot);
    for (std::size_t i = j + 1; i < n; ++i) {
      double sum = a[i][j];
      for (std::size_t k = 0; k < j; ++k) sum -= l[i][k] * l[j][k];
      l[i][j] = sum / l[j][j];
    }
  }
  return true;
}

IdentifiedUncertainty parse_identified(ObjectReader o) {
  IdentifiedUncertainty u;
  const JsonReader names = o.required("parameters");
  if (names.array_size() == 0) names.fail("expected at least one parameter name");
  const std::vector<std::string>& known = identifiable_parameters();
  for (const JsonReader& name : names.elements()) {
    const std::string text = name.string();
    if (std::find(known.begin(), known.end(), text) == known.end()) {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "\"" : ", \"") + k + "\"";
      name.fail("unknown parameter \"" + text + "\": expected one of " + list);
    }
    if (std::find(u.parameters.begin(), u.parameters.end(), text) != u.parameters.end()) {
      name.fail("duplicate parameter \"" + text + "\"");
    }
    u.parameters.push_back(text);
  }
  const std::size_t n = u.parameters.size();
  const JsonReader rows = o.required("covariance");
  if (rows.array_size() != n) {
    rows.fail("expected " + std::to_string(n) + " rows (one per parameter)");
  }
  for (const JsonReader& row : rows.elements()) {
    if (row.array_size() != n) row.fail("expected " + std::to_string(n) + " numbers");
    u.covariance.push_back(row.numbers());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader row = rows.element(i);
    // Variances of log factors: a sigma above 1 (a factor spread of e) is not an identification.
    if (!(u.covariance[i][i] > 0.0 && u.covariance[i][i] <= 1.0)) {
      row.element(i).fail("expected a variance in (0, 1] (log space)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      const double scale = std::sqrt(u.covariance[i][i] * u.covariance[j][j]);
      if (std::abs(u.covariance[i][j] - u.covariance[j][i]) > 1e-9 * scale) {
        row.element(j).fail("the covariance must be symmetric: differs from element [" +
                            std::to_string(j) + "][" + std::to_string(i) + "]");
      }
    }
  }
  if (!positive_definite(u.covariance)) rows.fail("expected a positive definite matrix");
  o.finish();
  return u;
}

Uncertainty parse_uncertainty(ObjectReader o) {
  Uncertainty u;
  u.added_mass_sigma = o.number_or("added_mass_sigma", u.added_mass_sigma, Bound::closed(0, 1));
  u.damping_sigma = o.number_or("damping_sigma", u.damping_sigma, Bound::closed(0, 1));
  u.power_curve_sigma = o.number_or("power_curve_sigma", u.power_curve_sigma, Bound::closed(0, 1));
  if (const auto identified = o.optional("identified")) {
    u.identified = parse_identified(identified->object());
  }
  o.finish();
  return u;
}

json to_json(const Uncertainty& u) {
  json out = {{"added_mass_sigma", u.added_mass_sigma},
              {"damping_sigma", u.damping_sigma},
              {"power_curve_sigma", u.power_curve_sigma}};
  if (!u.identified.empty()) {
    out["identified"] = {{"parameters", u.identified.parameters},
                         {"covariance", u.identified.covariance}};
  }
  return out;
}

json to_json(const AllocationConfig& a) {
  return {{"azimuth_rad", a.azimuth_rad},
          {"thrust_weight", a.thrust_weight},
          {"slack_weight", {a.slack_weight[0], a.slack_weight[1], a.slack_weight[2]}}};
}

json to_json(const Pid& p) {
  return {{"kp", p.kp}, {"ki", p.ki}, {"kd", p.kd}, {"output_limit", p.output_limit}};
}

}  // namespace

json to_json(const PowerCurve& p) {
  return {{"k_forward", p.k_forward},
          {"k_reverse", p.k_reverse},
          {"exponent", p.exponent},
          {"dead_band_n", p.dead_band_n}};
}

const std::vector<std::string>& identifiable_parameters() {
  static const std::vector<std::string> names = {"x_udot", "y_vdot",      "n_rdot", "x_u",  "x_uu",
                                                 "y_v",    "y_vv",        "n_r",    "n_rr", "y_r",
                                                 "n_v",    "power_scale", "hotel_w"};
  return names;
}

Vessel parse_vessel(const json& j, const std::string& path) {
  ObjectReader o = JsonReader(j, path).object();
  if (const auto version = o.optional("version")) {
    if (version->integer(-1000000, 1000000) != kVesselVersion) {
      throw Error(ErrorCode::kUnsupported,
                  "unsupported vessel version (this build reads version " +
                      std::to_string(kVesselVersion) + ")",
                  version->path());
    }
  }
  Vessel v;
  v.name = o.required("name").non_empty_string();
  if (const auto d = o.optional("description")) v.description = d->string();
  v.hull = parse_hull(o.required("hull").object());

  const JsonReader thrusters = o.required("thrusters");
  if (thrusters.array_size() == 0) thrusters.fail("expected at least one thruster");
  std::set<std::string> names;
  for (const auto& t : thrusters.elements()) {
    v.thrusters.push_back(parse_thruster(t.object()));
    if (!names.insert(v.thrusters.back().name).second) {
      throw_invalid(json_pointer_append(t.path(), "name"),
                    "duplicate thruster name \"" + v.thrusters.back().name + "\"");
    }
  }

  ObjectReader allocation = o.required("allocation").object();
  v.autopilot = parse_allocation_config(allocation.required("autopilot").object(), names.size());
  v.dynamic_positioning =
      parse_allocation_config(allocation.required("dynamic_positioning").object(), names.size());
  allocation.finish();

  v.hotel = parse_hotel(o.required("hotel").object());
  v.battery = parse_battery(o.required("battery").object());
  v.control = parse_control(o.required("control").object());
  if (const auto u = o.optional("uncertainty")) v.uncertainty = parse_uncertainty(u->object());
  if (const auto p = o.optional("provenance")) v.provenance = p->json();
  o.finish();
  return v;
}

json to_json(const Vessel& v) {
  json hull = {{"mass_kg", v.hull.mass_kg},
               {"x_g_m", v.hull.x_g_m},
               {"inertia_z_kgm2", v.hull.inertia_z_kgm2},
               {"x_udot", v.hull.x_udot},
               {"y_vdot", v.hull.y_vdot},
               {"y_rdot", v.hull.y_rdot},
               {"n_vdot", v.hull.n_vdot},
               {"n_rdot", v.hull.n_rdot},
               {"x_u", v.hull.x_u},
               {"y_v", v.hull.y_v},
               {"y_r", v.hull.y_r},
               {"n_v", v.hull.n_v},
               {"n_r", v.hull.n_r},
               {"x_uu", v.hull.x_uu},
               {"y_vv", v.hull.y_vv},
               {"n_rr", v.hull.n_rr},
               {"frontal_area_m2", v.hull.frontal_area_m2},
               {"lateral_area_m2", v.hull.lateral_area_m2},
               {"length_m", v.hull.length_m}};
  json thrusters = json::array();
  for (const auto& t : v.thrusters) {
    json command = {{"law", std::string(core::name_of(t.command.law))},
                    {"k1", t.command.k1},
                    {"k0", t.command.k0},
                    {"k1_reverse", t.command.k1_reverse},
                    {"dead_band", t.command.dead_band},
                    {"full_scale", t.command.full_scale}};
    thrusters.push_back({{"name", t.name},
                         {"x_m", t.x_m},
                         {"y_m", t.y_m},
                         {"f_min_n", t.f_min_n},
                         {"f_max_n", t.f_max_n},
                         {"time_constant_s", t.time_constant_s},
                         {"power", to_json(t.power)},
                         {"command", command}});
  }
  const Control& c = v.control;
  json out = {{"version", kVesselVersion},
              {"name", v.name},
              {"description", v.description},
              {"hull", hull},
              {"thrusters", thrusters},
              {"allocation",
               {{"autopilot", to_json(v.autopilot)},
                {"dynamic_positioning", to_json(v.dynamic_positioning)}}},
              {"hotel", {{"mean_w", v.hotel.mean_w}, {"std_w", v.hotel.std_w}}},
              {"battery",
               {{"capacity_j", v.battery.capacity_j},
                {"capacity_std_j", v.battery.capacity_std_j},
                {"nominal_voltage_v", v.battery.nominal_voltage_v},
                {"warn_voltage_v", v.battery.warn_voltage_v},
                {"limit_voltage_v", v.battery.limit_voltage_v},
                {"internal_resistance_ohm", v.battery.internal_resistance_ohm},
                {"supply_floor_v", v.battery.supply_floor_v}}},
              {"control",
               {{"rate_hz", c.rate_hz},
                {"cruise_speed_mps", c.cruise_speed_mps},
                {"min_speed_mps", c.min_speed_mps},
                {"max_speed_mps", c.max_speed_mps},
                {"max_accel_mps2", c.max_accel_mps2},
                {"max_yaw_rate_rps", c.max_yaw_rate_rps},
                {"max_yaw_accel_rps2", c.max_yaw_accel_rps2},
                {"arrival_radius_m", c.arrival_radius_m},
                {"hold_yaw_tolerance_rad", c.hold_yaw_tolerance_rad},
                {"los_heading_gate_rad", c.los_heading_gate_rad},
                {"surge", to_json(c.surge)},
                {"yaw", to_json(c.yaw)},
                {"dp_surge", to_json(c.dp_surge)},
                {"dp_sway", to_json(c.dp_sway)},
                {"dp_yaw", to_json(c.dp_yaw)}}},
              {"uncertainty", to_json(v.uncertainty)}};
  if (!v.provenance.is_null()) out["provenance"] = v.provenance;
  return out;
}

}  // namespace waverley::protocol
