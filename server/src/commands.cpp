#include "commands.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"

#include <string>

namespace waverley::server {
namespace {

using protocol::Bound;
using protocol::ObjectReader;

enum class Kind { kPause, kResume, kGoto, kReturnHome };

// Fills in both position pairs from the one given; the error names the field that was sent.
void parse_target(ObjectReader& o, nlohmann::json& out, const protocol::LatLon& home) {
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
  const protocol::LocalFrame frame(home);
  protocol::LocalPoint p;
  const char* field = geo ? "lat" : "x";
  if (geo) {
    const protocol::LatLon target{o.number("lat", Bound::closed(-90, 90)),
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
  if (!(protocol::distance_m(p, {0.0, 0.0}) <= kMaxCommandRangeKm * 1000.0)) {
    throw_invalid(o.field_path(field), "the target is over " +
                                           std::to_string(static_cast<int>(kMaxCommandRangeKm)) +
                                           " km from the mission home");
  }
  if (!geo) {
    const protocol::LatLon g = frame.to_latlon(p);
    out["lat"] = g.lat_deg;
    out["lon"] = g.lon_deg;
  }
  out["x"] = p.east_m;
  out["y"] = p.north_m;
}

}  // namespace

nlohmann::json parse_command(const nlohmann::json& body, const protocol::LatLon& home) {
  const protocol::JsonReader root(body, "");
  ObjectReader o = root.object();
  const protocol::JsonReader command = o.required("command");
  const Kind kind = command.choice<Kind>({{"pause", Kind::kPause},
                                          {"resume", Kind::kResume},
                                          {"goto", Kind::kGoto},
                                          {"return_home", Kind::kReturnHome}});
  nlohmann::json out = {{"command", command.json()}};
  if (kind == Kind::kGoto) {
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

}  // namespace waverley::server
