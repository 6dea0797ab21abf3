// The shore without a network, for `waverley sim` and campaigns: plan fetches and replans are
// answered at once by the planner in this process, on the planning state kept from planning, in
// the same documents the server sends. Telemetry is counted and dropped (the agent's own logs
// keep it), or kept for a test to read; operator commands can be scripted.
#pragma once

#include "waverley/agent/shore_link.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace waverley::mission_sim {

class InProcessLink : public agent::ShoreLink {
 public:
  // `planned` is the mission's plan and planning state; `vehicle` one of its vehicles.
  InProcessLink(std::shared_ptr<const protocol::Mission> mission, planner::PlannedMission planned,
                std::string vehicle);

  // The plan document of the vehicle's current route (what GET .../plan returns).
  nlohmann::json plan_document() const;

  void start_plan_fetch() override;
  std::optional<agent::LinkReply> poll_plan() override;
  void start_replan(const nlohmann::json& request) override;
  std::optional<agent::LinkReply> poll_replan() override;
  void queue_telemetry(nlohmann::json sample) override;
  std::size_t telemetry_backlog() const override { return 0; }
  std::vector<nlohmann::json> take_commands() override;
  bool flush(double) override { return true; }

  // A command handed to the agent at its next take_commands().
  void push_command(nlohmann::json command);
  // Replans answer kUnreachable while false (a shore that is down).
  void set_available(bool available) { available_ = available; }
  std::size_t telemetry_received() const { return telemetry_received_; }
  // Keeps every telemetry sample from now on (telemetry()).
  void keep_telemetry(bool keep) { keep_telemetry_ = keep; }
  const std::vector<nlohmann::json>& telemetry() const { return telemetry_; }
  int replans() const { return replans_; }

 private:
  agent::LinkReply answer(const nlohmann::json& request);

  std::shared_ptr<const protocol::Mission> mission_;
  planner::Plan plan_;
  std::shared_ptr<planner::PlanState> state_;
  std::string vehicle_;
  std::size_t vehicle_index_ = 0;
  int plan_version_ = 1;
  std::optional<agent::LinkReply> plan_reply_, replan_reply_;
  std::vector<nlohmann::json> commands_;
  int next_seq_ = 1;
  bool available_ = true;
  std::size_t telemetry_received_ = 0;
  bool keep_telemetry_ = false;
  std::vector<nlohmann::json> telemetry_;
  int replans_ = 0;
};

}  // namespace waverley::mission_sim
