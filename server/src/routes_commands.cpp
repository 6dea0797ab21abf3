// Operator commands to a vehicle: POST stores the next one (operator only), GET serves those
// after a seq (the vehicle's poll, or the operator). Both are announced/stored before the answer.
#include "command_store.hpp"
#include "commands.hpp"
#include "context.hpp"
#include "mission_vehicles.hpp"

#include <memory>

namespace waverley::server {
namespace {

std::int64_t after_param(const httplib::Request& req) {
  if (!req.has_param("after")) return 0;
  const std::string text = req.get_param_value("after");
  try {
    std::size_t used = 0;
    const long long v = std::stoll(text, &used);
    if (used == text.size() && v >= 0) return v;
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): answered below
  }
  throw Error(ErrorCode::kInvalidField, "after: expected a command seq (an integer >= 0)",
              "?after");
}

}  // namespace

void add_command_routes(ServerContext& ctx) {
  auto store = std::make_shared<CommandStore>(ctx.store.database());
  auto vehicles = std::make_shared<MissionVehicles>(ctx.store);
  const std::string path = "/v1/missions/{id}/vehicles/{vehicle}/commands";

  ctx.route(path, "POST",
            [&ctx, store, vehicles](const httplib::Request& req, httplib::Response& res) {
              // Commands override the plan: only an operator gives them, not even the vehicle.
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              const std::string vehicle = req.matches[2];
              const auto facts = vehicles->require(id, vehicle);
              const nlohmann::json command = parse_command(parse_body_json(req.body), facts->home);
              nlohmann::json stored = store->append(id, vehicle, command);
              nlohmann::json event = stored;
              event["vehicle"] = vehicle;
              ctx.events.publish(id, "command", event);
              send_json(res, 201, stored);
            });

  ctx.route(path, "GET",
            [&ctx, store, vehicles](const httplib::Request& req, httplib::Response& res) {
              const std::string id = req.matches[1];
              const std::string vehicle = req.matches[2];
              // Before any lookup: a vehicle learns nothing about other vehicles' missions.
              if (!ctx.authorize(req, res, &vehicle)) return;
              vehicles->require(id, vehicle);
              bool more = false;
              const auto commands = store->after(id, vehicle, after_param(req), kCommandPage, more);
              send_json(res, 200, {{"commands", commands}, {"more", more}});
            });
}

}  // namespace waverley::server
