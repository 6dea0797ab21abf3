// The native mission reader and parse_mission's choice between the two formats.
#include "mission_parts.hpp"
#include "waverley/protocol/error.hpp"

#include <filesystem>

namespace waverley::protocol {
namespace detail {

Mission parse_native_mission(const JsonReader& root, const MissionParseOptions& options) {
  ObjectReader o = root.object();
  Mission m;
  check_version(o.required("version"));
  if (const auto name = o.optional("name")) m.name = name->string();
  {
    ObjectReader home = o.required("home").object();
    m.home_geo = parse_latlon(home);
    home.finish();
  }
  const LocalFrame frame(m.home_geo);

  const JsonReader tasks = o.required("tasks");
  std::vector<std::string> id_paths;
  for (const auto& t : tasks.elements()) {
    ObjectReader to = t.object();
    Task task;
    task.id = to.required("id").non_empty_string();
    id_paths.push_back(to.field_path("id"));
    task.position = parse_position(to.required("position"), frame);
    parse_task_details(to, task);
    to.finish();
    m.tasks.push_back(std::move(task));
  }
  check_task_ids(m.tasks, id_paths);

  parse_mission_settings(o, frame, options, m);
  return m;
}

}  // namespace detail

Mission parse_mission(const nlohmann::json& j, const MissionParseOptions& options) {
  const JsonReader root(j, "");
  ObjectReader o = root.object();
  // Native documents have no "type"; GeoJSON documents always do (RFC 7946 §3).
  if (o.has("type")) {
    const JsonReader type(j.at("type"), o.field_path("type"));
    if (type.json() == "FeatureCollection") return detail::parse_geojson_mission(root, options);
    type.fail(
        "expected \"FeatureCollection\" (a GeoJSON mission is a FeatureCollection of Point "
        "features; native missions have no \"type\")");
  }
  return detail::parse_native_mission(root, options);
}

Environment parse_environment(const nlohmann::json& j, const std::string& path) {
  return detail::parse_environment(JsonReader(j, path));
}

Mission read_mission_file(const std::string& path, MissionParseOptions options) {
  if (!options.resolve_vessel) {
    const std::filesystem::path dir = std::filesystem::path(path).parent_path();
    options.resolve_vessel = default_vessel_resolver(dir.empty() ? "." : dir.string());
  }
  return parse_mission(read_json_file(path), options);
}

}  // namespace waverley::protocol
