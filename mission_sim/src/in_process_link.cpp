#include "waverley/mission_sim/in_process_link.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/protocol/replan.hpp"

#include <algorithm>

namespace waverley::mission_sim {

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
  return protocol::vehicle_plan_document(plan_.mission.empty() ? std::string("sim") : plan_.mission,
                                         plan_version_, plan_, plan_.vehicles[vehicle_index_]);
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

// The server's replan rule (planner::prepare_replan, apply_replan) without HTTP or a store.
agent::LinkReply InProcessLink::answer(const nlohmann::json& request) {
  try {
    const protocol::ReplanRequest report = protocol::parse_replan_request(request, *mission_);
    const planner::PreparedReplan replan =
        planner::prepare_replan(*mission_, *state_, plan_, plan_version_, vehicle_, report);
    planner::apply_replan(*mission_, plan_, replan, ++plan_version_);
    ++replans_;
    nlohmann::json document = plan_document();
    document["replan"] = protocol::to_json(
        planner::replan_summary(replan, report.request_id, replan.outcome.total_s));
    return {agent::LinkStatus::kOk, 200, std::move(document), ""};
  } catch (const std::exception& e) {
    return {agent::LinkStatus::kRejected, 400, {{"error", {{"message", e.what()}}}}, e.what()};
  }
}

void InProcessLink::queue_telemetry(nlohmann::json sample) {
  ++telemetry_received_;
  if (keep_telemetry_) telemetry_.push_back(std::move(sample));
}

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
