// The GeoJSON mission reader: a FeatureCollection of Point features, one of them the home,
// with vehicles, environment and planner options as top-level foreign members (RFC 7946 §6.1).
#include "mission_parts.hpp"
#include "waverley/protocol/error.hpp"

#include <array>
#include <cmath>
#include <string_view>

namespace waverley::protocol::detail {
namespace {

// Keys GIS editors (geojson.io, QGIS, simplestyle-spec) put in properties for display only.
constexpr std::array<std::string_view, 7> kAnnotationKeys = {
    "name", "title", "description", "comment", "marker-color", "marker-size", "marker-symbol"};
// Keys that make a feature a task; the home feature must not carry them.
constexpr std::array<std::string_view, 3> kTaskKeys = {"reward", "kind", "hold_s"};

void ignore_annotations(ObjectReader& p, const nlohmann::json& properties) {
  for (const auto key : kAnnotationKeys) p.ignore(key);
  for (const auto& item : properties.items()) {
    if (item.key().starts_with("x-")) p.ignore(item.key());
  }
}

void expect_type(ObjectReader& o, std::string_view expected, std::string_view why) {
  const JsonReader type = o.required("type");
  if (type.json() != expected) {
    type.fail("expected \"" + std::string(expected) + "\"" + std::string(why) + ", got " +
              type.json().dump());
  }
}

// GeoJSON 2008 allowed a "crs" member; RFC 7946 removed it (always WGS-84). Old writers such
// as GDAL still emit it, so accept it when it says WGS-84 and refuse anything else.
void check_crs(const JsonReader& crs) {
  if (crs.json().is_null()) return;
  const auto& j = crs.json();
  const auto* name = j.is_object() && j.contains("properties") && j["properties"].is_object() &&
                             j["properties"].contains("name") && j["properties"]["name"].is_string()
                         ? &j["properties"]["name"].get_ref<const std::string&>()
                         : nullptr;
  if (name && (*name == "urn:ogc:def:crs:OGC:1.3:CRS84" || *name == "urn:ogc:def:crs:EPSG::4326" ||
               *name == "EPSG:4326")) {
    return;
  }
  throw Error(ErrorCode::kUnsupported,
              "only WGS-84 longitude/latitude is supported (RFC 7946); omit \"crs\"", crs.path());
}

LatLon parse_point(const JsonReader& geometry) {
  if (geometry.json().is_null()) {
    geometry.fail("expected a Point geometry, got null (every task and the home need a position)");
  }
  ObjectReader g = geometry.object();
  expect_type(g, "Point", " (every task and the home are points)");
  const JsonReader coordinates = g.required("coordinates");
  const std::size_t n = coordinates.array_size();
  if (n != 2 && n != 3) coordinates.fail("expected [longitude, latitude] or [lon, lat, altitude]");
  LatLon p;
  p.lon_deg = coordinates.element(0).number(Bound::closed(-180.0, 180.0));
  p.lat_deg = coordinates.element(1).number(Bound::closed(-90.0, 90.0));
  if (n == 3) coordinates.element(2).number();  // altitude: checked, not used on the surface
  g.ignore("bbox");
  g.finish();
  return p;
}

// A feature id is a string or a number (RFC 7946 §3.2); task ids are strings.
std::string id_string(const JsonReader& r) {
  if (r.json().is_string()) return r.non_empty_string();
  if (r.json().is_number_integer()) return r.json().dump();
  r.fail("expected a string or an integer");
}

struct ParsedFeature {
  LatLon geo;
  std::string path;
};

// The home feature's properties: the rendezvous, so no task keys, and an id of "home" if any.
void check_home_properties(ObjectReader& p, const JsonReader& properties,
                           const std::optional<ParsedFeature>& home) {
  if (home) {
    throw_invalid(p.field_path("home"), "a second home feature (the first is " + home->path + ")");
  }
  for (const auto key : kTaskKeys) {
    if (p.has(key)) {
      throw_invalid(p.field_path(key), "the home feature is the rendezvous, not a task: remove \"" +
                                           std::string(key) + "\"");
    }
  }
  if (const auto id = p.optional("id"); id && id_string(*id) != "home") {
    id->fail("the home feature's id, if given, must be \"home\"");
  }
  ignore_annotations(p, properties.json());
  p.finish();
}

// A task feature: its id from properties.id or the feature id (equal when both are given).
Task task_feature(ObjectReader& p, const JsonReader& properties,
                  const std::optional<JsonReader>& feature_id, std::vector<std::string>& id_paths) {
  Task task;
  if (const auto id = p.optional("id")) {
    task.id = id_string(*id);
    id_paths.push_back(id->path());
    if (feature_id && id_string(*feature_id) != task.id) {
      feature_id->fail("differs from properties.id \"" + task.id + "\"");
    }
  } else if (feature_id) {
    task.id = id_string(*feature_id);
    id_paths.push_back(feature_id->path());
  } else {
    throw_missing(p.field_path("id"));
  }
  parse_task_details(p, task);
  ignore_annotations(p, properties.json());
  p.finish();
  return task;
}

}  // namespace

Mission parse_geojson_mission(const JsonReader& root, const MissionParseOptions& options) {
  ObjectReader o = root.object();
  expect_type(o, "FeatureCollection", "");
  Mission m;
  if (const auto version = o.optional("version")) check_version(*version);
  if (const auto name = o.optional("name")) m.name = name->string();
  o.ignore("bbox");  // informative only (RFC 7946 §5)
  if (const auto crs = o.optional("crs")) check_crs(*crs);

  // First pass: validate every feature and find the home, which the tasks are projected about.
  std::optional<ParsedFeature> home;
  std::vector<ParsedFeature> task_points;
  std::vector<std::string> id_paths;
  for (const auto& feature : o.required("features").elements()) {
    ObjectReader f = feature.object();
    expect_type(f, "Feature", "");
    const LatLon geo = parse_point(f.required("geometry"));
    const JsonReader properties = f.required("properties");
    ObjectReader p = properties.object();
    bool is_home = false;
    if (const auto h = p.optional("home")) is_home = h->boolean();
    const auto feature_id = f.optional("id");
    f.ignore("bbox");
    f.finish();
    if (is_home) {
      check_home_properties(p, properties, home);
      home = ParsedFeature{geo, feature.path()};
      continue;
    }
    m.tasks.push_back(task_feature(p, properties, feature_id, id_paths));
    task_points.push_back(
        {geo, json_pointer_append(json_pointer_append(feature.path(), "geometry"), "coordinates")});
  }
  if (!home) {
    throw Error(ErrorCode::kMissingField,
                "no feature has the property \"home\": true (the rendezvous point)",
                o.field_path("features"));
  }
  check_task_ids(m.tasks, id_paths);

  m.home_geo = home->geo;
  const LocalFrame frame(m.home_geo);
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    m.tasks[i].position = make_position(task_points[i].geo, frame, task_points[i].path);
  }
  parse_mission_settings(o, frame, options, m);
  return m;
}

}  // namespace waverley::protocol::detail
