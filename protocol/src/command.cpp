#include "waverley/protocol/command.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/replan.hpp"

#include <algorithm>
#include <string>

namespace waverley::protocol {
namespace {

// Fills in both position pairs from the one given; the error names the field that was sent.
void parse_target(ObjectReader& o, nlohmann::json& out, const LatLon& home) {
  const bool geo = o.has("lat") || o.has("lon");
  const bool local = o.has("x") || o.has("y");
  if (geo && local) {
    throw_invalid(o.field_path(o.has("x") ? "x" : "y"),
                  "give the target as lat/lon or as x/y, not both");
  }
  if (!geo && !local) {
    throw Error(ErrorCode::kMissingField,
                "goto needs a target: lat and lon (WGS-84) or x and y (local metres)",
                o.field_path("lat"));
  }
  const LocalFrame frame(home);
  LocalPoint p;
  const char* field = geo ? "lat" : "x";
  if (geo) {
    const LatLon target{o.number("lat", Bound::closed(-90, 90)),
                        o.number("lon", Bound::closed(-180, 180))};
    try {
      p = frame.to_local(target);
    } catch (const std::exception&) {
      throw_invalid(o.field_path(field), "the target cannot be projected in the mission's zone");
    }
    out["lat"] = target.lat_deg;
    out["lon"] = target.lon_deg;
  } else {
    p = {o.number("x", Bound::closed(-1e6, 1e6)), o.number("y", Bound::closed(-1e6, 1e6))};
  }
  if (!(distance_m(p, {0.0, 0.0}) <= kMaxReplanDistanceKm * 1000.0)) {
    throw_invalid(o.field_path(field), "the target is over " +
                                           std::to_string(static_cast<int>(kMaxReplanDistanceKm)) +
                                           " km from the mission home");
  }
  if (!geo) {
    const LatLon g = frame.to_latlon(p);
    out["lat"] = g.lat_deg;
    out["lon"] = g.lon_deg;
  }
  out["x"] = p.east_m;
  out["y"] = p.north_m;
}

}  // namespace

nlohmann::json parse_command(const nlohmann::json& body, const LatLon& home) {
  const JsonReader root(body, "");
  ObjectReader o = root.object();
  const JsonReader command = o.required("command");
  const CommandKind kind = command.named<CommandKind>();
  nlohmann::json out = {{"command", command.json()}};
  if (kind == CommandKind::kGoto) {
    parse_target(o, out, home);
    if (auto hold = o.optional("hold_s"))
      out["hold_s"] = hold->number(Bound::closed(0, kMaxHoldSeconds));
  } else {
    // Named here rather than left to finish(): "unknown field" would hide the real mistake.
    for (const char* key : {"lat", "lon", "x", "y", "hold_s"}) {
      if (o.has(key)) throw_invalid(o.field_path(key), "only goto takes a target or hold_s");
    }
  }
  o.finish();
  return out;
}

ReceivedCommand read_command(const nlohmann::json& stored) {
  ReceivedCommand r;
  r.seq = stored.value("seq", std::int64_t{0});
  r.name = stored.value("command", "");
  if (const auto kind = core::parse<CommandKind>(r.name)) r.command = Command{*kind, {}, {}, 0.0};
  if (r.command && r.command->kind == CommandKind::kGoto) {
    r.command->target_geo = {stored.value("lat", 0.0), stored.value("lon", 0.0)};
    r.command->target_local = {stored.value("x", 0.0), stored.value("y", 0.0)};
    r.command->hold_s = std::max(0.0, stored.value("hold_s", 0.0));
  }
  return r;
}

}  // namespace waverley::protocol
