#include "waverley/mission_sim/in_process_link.hpp"

#include "waverley/protocol/error.hpp"

#include <algorithm>

namespace waverley::mission_sim {
namespace {

std::vector<std::string> strings(const nlohmann::json& j, const char* key) {
  std::vector<std::string> out;
  if (j.contains(key) && j[key].is_array()) {
    for (const auto& s : j[key]) out.push_back(s.get<std::string>());
  }
  return out;
}

}  // namespace

InProcessLink::InProcessLink(std::shared_ptr<const protocol::Mission> mission,
                             planner::PlannedMission planned, std::string vehicle)
    : mission_(std::move(mission)),
      plan_(std::move(planned.plan)),
      state_(std::move(planned.state)),
      vehicle_(std::move(vehicle)) {
  const auto it =
      std::find_if(plan_.vehicles.begin(), plan_.vehicles.end(),
                   [&](const planner::VehiclePlan& v) { return v.vehicle == vehicle_; });
  if (it == plan_.vehicles.end()) {
    throw Error(ErrorCode::kNotFound, "the plan has no vehicle \"" + vehicle_ + "\"", "--vehicle");
  }
  vehicle_index_ = static_cast<std::size_t>(it - plan_.vehicles.begin());
}

nlohmann::json InProcessLink::plan_document() const {
  return {{"mission", plan_.mission.empty() ? std::string("sim") : plan_.mission},
          {"plan_version", plan_version_},
          {"status", plan_.status},
          {"method", plan_.method},
          {"vehicle", planner::to_json(plan_.vehicles[vehicle_index_])}};
}

void InProcessLink::start_plan_fetch() {
  plan_reply_ = agent::LinkReply{agent::LinkStatus::kOk, 200, plan_document(), ""};
}

std::optional<agent::LinkReply> InProcessLink::poll_plan() {
  auto r = std::move(plan_reply_);
  plan_reply_.reset();
  return r;
}

void InProcessLink::start_replan(const nlohmann::json& request) {
  if (!available_) {
    replan_reply_ = agent::LinkReply{agent::LinkStatus::kUnreachable, 0, nullptr, "shore down"};
    return;
  }
  replan_reply_ = answer(request);
}

std::optional<agent::LinkReply> InProcessLink::poll_replan() {
  auto r = std::move(replan_reply_);
  replan_reply_.reset();
  return r;
}

// The server's replan (routes_replan.cpp) without HTTP or a store: one vehicle's route is
// replaced, the other vehicles' tasks stay out of it.
agent::LinkReply InProcessLink::answer(const nlohmann::json& request) {
  try {
    const planner::VehiclePlan& current = plan_.vehicles[vehicle_index_];
    planner::ReplanRequest r;
    r.vehicle = vehicle_;
    r.route = current.tasks;
    r.completed = strings(request, "completed");
    r.skipped = strings(request, "skipped");
    for (std::size_t i = 0; i < plan_.vehicles.size(); ++i) {
      if (i == vehicle_index_) continue;
      for (const auto& t : plan_.vehicles[i].tasks) r.unavailable.push_back(t);
    }
    const nlohmann::json& where = request.at("location");
    r.location_local = {where.at("x").get<double>(), where.at("y").get<double>()};
    r.energy_consumed_j = request.at("energy_consumed_j").get<double>();
    r.replan_basis_j = current.replan_basis_j;
    const planner::ReplanOutcome outcome = planner::replan_vehicle(*mission_, *state_, r);
    plan_.vehicles[vehicle_index_] = outcome.plan;
    ++plan_version_;
    ++replans_;
    nlohmann::json document = plan_document();
    document["vehicle"]["return_home"] = outcome.return_home;
    document["vehicle"]["replan_status"] = outcome.status;
    return {agent::LinkStatus::kOk, 200, std::move(document), ""};
  } catch (const std::exception& e) {
    return {agent::LinkStatus::kRejected, 400, {{"error", {{"message", e.what()}}}}, e.what()};
  }
}

void InProcessLink::queue_telemetry(nlohmann::json) { ++telemetry_received_; }

std::vector<nlohmann::json> InProcessLink::take_commands() {
  std::vector<nlohmann::json> out;
  out.swap(commands_);
  return out;
}

void InProcessLink::push_command(nlohmann::json command) {
  command["seq"] = next_seq_++;
  commands_.push_back(std::move(command));
}

}  // namespace waverley::mission_sim
