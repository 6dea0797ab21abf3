// Stored vessel profiles: POST /v1/vessels stores a vessel document (an identified vessel from
// `waverley identify`, say) under a name, GET /v1/vessels lists them with the presets, GET
// /v1/vessels/{name} returns one. Missions then name it in vehicles[].vessel. Operators only.
#include "context.hpp"
#include "waverley/energy_model/thruster_set.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>

namespace waverley::server {
namespace {

constexpr std::size_t kMaxProfileName = 64;

std::int64_t profile_clock_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool is_preset(const std::string& name) {
  const auto presets = protocol::vessel_preset_names();
  return std::find(presets.begin(), presets.end(), name) != presets.end();
}

// A name that is a path segment and never a file path: letters, digits, '.', '_' and '-',
// starting with a letter or digit.
void check_profile_name(const std::string& name, const std::string& field) {
  const auto allowed = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-';
  };
  if (name.empty() || name.size() > kMaxProfileName ||
      std::isalnum(static_cast<unsigned char>(name[0])) == 0 ||
      !std::all_of(name.begin(), name.end(), allowed)) {
    throw Error(ErrorCode::kInvalidField,
                "expected a profile name of 1 to 64 letters, digits, '.', '_' or '-', starting "
                "with a letter or digit",
                field);
  }
  if (is_preset(name)) {
    throw Error(ErrorCode::kConflict,
                "\"" + name + "\" is a built-in preset; store the vessel under another name",
                field);
  }
}

}  // namespace

void add_vessel_routes(ServerContext& ctx) {
  ctx.route("/v1/vessels", "POST", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    // Limits before work (the body's size is the HTTP layer's limit).
    if (ctx.vessels.count() >= ctx.config.max_vessel_profiles) {
      throw Error(ErrorCode::kTooLarge, "vessel profile count at the server's limit of " +
                                            std::to_string(ctx.config.max_vessel_profiles));
    }
    const nlohmann::json document = parse_body_json(req.body);
    protocol::Vessel vessel = protocol::parse_vessel(document);
    // The planner must be able to allocate with it: the checks ThrusterSet makes (thruster
    // count, finite azimuths and weights) name the field too.
    static_cast<void>(energy::ThrusterSet(vessel, energy::AllocationMode::kAutopilot));
    static_cast<void>(energy::ThrusterSet(vessel, energy::AllocationMode::kDynamicPositioning));
    const bool named = req.has_param("name");
    const std::string name = named ? req.get_param_value("name") : vessel.name;
    check_profile_name(name, named ? "?name" : "/name");
    vessel.name = name;
    const VesselProfile profile{name, vessel.description, json_text(protocol::to_json(vessel)),
                                profile_clock_now()};
    const bool created = ctx.vessels.put(profile, ctx.config.max_vessel_profiles);
    const auto stored = ctx.vessels.get(name);
    res.set_header("Location", "/v1/vessels/" + name);
    send_json(res, created ? 201 : 200,
              {{"name", name},
               {"status", created ? "stored" : "unchanged"},
               {"created", stored ? stored->created : profile.created}});
  });

  ctx.route("/v1/vessels", "GET", [&ctx](const httplib::Request& req, httplib::Response& res) {
    if (!ctx.require_operator(req, res)) return;
    nlohmann::json list = nlohmann::json::array();
    const auto resolve = protocol::default_vessel_resolver(".");
    for (const std::string& name : protocol::vessel_preset_names()) {
      list.push_back({{"name", name},
                      {"source", "preset"},
                      {"description", resolve(name).value("description", "")},
                      {"created", nullptr}});
    }
    for (const VesselProfile& p : ctx.vessels.list()) {
      list.push_back({{"name", p.name},
                      {"source", "stored"},
                      {"description", p.description},
                      {"created", p.created}});
    }
    send_json(res, 200, {{"vessels", list}});
  });

  ctx.route("/v1/vessels/{name}", "GET",
            [&ctx](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string name = req.matches[1];
              if (is_preset(name)) {
                send_json(res, 200, protocol::default_vessel_resolver(".")(name));
                return;
              }
              const auto document = ctx.vessels.document(name);
              if (!document) throw Error(ErrorCode::kNotFound, "no vessel profile " + name);
              send_json(res, 200, *document);
            });
}

}  // namespace waverley::server
