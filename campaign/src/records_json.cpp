#include "waverley/campaign/records_json.hpp"

#include "waverley/protocol/error.hpp"

namespace waverley::campaign {
namespace {

using nlohmann::json;

Policy policy_named(const json& j) {
  const auto p = core::parse<Policy>(j.get<std::string>());
  if (!p) throw Error(ErrorCode::kParseError, "unknown policy in campaign records");
  return *p;
}

json record_json(const RunRecord& r) {
  return {{"mission", r.mission},
          {"run", r.run},
          {"policy", std::string(to_string(r.policy))},
          {"plant_seed", r.plant_seed},
          {"true_wind", {r.true_wind_mps, r.true_wind_from_deg}},
          {"true_current", {r.true_current_mps, r.true_current_to_deg}},
          {"reward", {r.reward, r.reward_planned}},
          {"tasks", {r.tasks_done, r.tasks_skipped}},
          {"energy", {r.energy_planned_j, r.energy_used_j, r.budget_j}},
          {"flags", {r.over_budget, r.stranded, r.returned_home}},
          {"vehicles", {r.vehicles, r.vehicles_stranded}},
          {"recourse",
           {r.replans_requested, r.replans_received, r.replans_failed, r.returns_home,
            r.emergencies, r.low_voltage_returns}},
          {"min_state_of_charge", r.min_state_of_charge},
          {"duration_s", r.duration_s},
          {"belief", {r.belief.boundaries, r.belief.covered90, r.belief.pit}}};
}

RunRecord record_from(const json& j) {
  RunRecord r;
  r.mission = j.at("mission").get<std::string>();
  r.run = j.at("run").get<int>();
  r.policy = policy_named(j.at("policy"));
  r.plant_seed = j.at("plant_seed").get<std::uint64_t>();
  r.true_wind_mps = j.at("true_wind").at(0);
  r.true_wind_from_deg = j.at("true_wind").at(1);
  r.true_current_mps = j.at("true_current").at(0);
  r.true_current_to_deg = j.at("true_current").at(1);
  r.reward = j.at("reward").at(0);
  r.reward_planned = j.at("reward").at(1);
  r.tasks_done = j.at("tasks").at(0);
  r.tasks_skipped = j.at("tasks").at(1);
  r.energy_planned_j = j.at("energy").at(0);
  r.energy_used_j = j.at("energy").at(1);
  r.budget_j = j.at("energy").at(2);
  r.over_budget = j.at("flags").at(0);
  r.stranded = j.at("flags").at(1);
  r.returned_home = j.at("flags").at(2);
  r.vehicles = j.at("vehicles").at(0);
  r.vehicles_stranded = j.at("vehicles").at(1);
  const json& c = j.at("recourse");
  r.replans_requested = c.at(0);
  r.replans_received = c.at(1);
  r.replans_failed = c.at(2);
  r.returns_home = c.at(3);
  r.emergencies = c.at(4);
  r.low_voltage_returns = c.at(5);
  r.min_state_of_charge = j.at("min_state_of_charge");
  r.duration_s = j.at("duration_s");
  const json& b = j.at("belief");
  r.belief.boundaries = b.at(0);
  r.belief.covered90 = b.at(1);
  r.belief.pit = b.at(2).get<std::array<int, 10>>();
  return r;
}

}  // namespace

json records_to_json(const std::vector<MissionCampaign>& missions) {
  json out = json::array();
  for (const MissionCampaign& m : missions) {
    json plans = json::array();
    for (const PolicyPlanSummary& p : m.plans) {
      plans.push_back(
          {std::string(to_string(p.policy)), p.reward_planned, p.energy_planned_j, p.planning_s});
    }
    json runs = json::array();
    for (const RunRecord& r : m.runs) runs.push_back(record_json(r));
    out.push_back({{"name", m.name}, {"plans", plans}, {"runs", runs}});
  }
  return out;
}

std::vector<MissionCampaign> records_from_json(const json& j) {
  try {
    std::vector<MissionCampaign> out;
    for (const json& m : j) {
      MissionCampaign mc;
      mc.name = m.at("name").get<std::string>();
      for (const json& p : m.at("plans")) {
        mc.plans.push_back({policy_named(p.at(0)), p.at(1), p.at(2), p.at(3)});
      }
      for (const json& r : m.at("runs")) mc.runs.push_back(record_from(r));
      out.push_back(std::move(mc));
    }
    return out;
  } catch (const json::exception& e) {
    throw Error(ErrorCode::kParseError, std::string("campaign records: ") + e.what());
  }
}

std::vector<MissionCampaign> merge_shares(const std::vector<std::vector<MissionCampaign>>& shares) {
  if (shares.empty()) return {};
  std::vector<MissionCampaign> out = shares.front();
  for (std::size_t s = 1; s < shares.size(); ++s) {
    if (shares[s].size() != out.size()) {
      throw Error(ErrorCode::kInternal, "campaign shares with different missions");
    }
    for (std::size_t m = 0; m < out.size(); ++m) {
      const MissionCampaign& share = shares[s][m];
      out[m].runs.insert(out[m].runs.end(), share.runs.begin(), share.runs.end());
      for (std::size_t p = 0; p < out[m].plans.size() && p < share.plans.size(); ++p) {
        out[m].plans[p].planning_s += share.plans[p].planning_s;
      }
    }
  }
  for (MissionCampaign& m : out) {
    for (PolicyPlanSummary& p : m.plans) p.planning_s /= static_cast<double>(shares.size());
    summarise_hindsight_plans(m);
  }
  return out;
}

}  // namespace waverley::campaign
