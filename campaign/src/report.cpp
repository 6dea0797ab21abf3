#include "waverley/campaign/report.hpp"

#include "waverley/campaign/plots.hpp"

#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

namespace waverley::campaign {
namespace {

using nlohmann::json;

std::vector<double> rewards(const std::vector<const RunRecord*>& runs) {
  std::vector<double> out;
  out.reserve(runs.size());
  for (const RunRecord* r : runs) out.push_back(r->reward);
  return out;
}

template <typename Field>
double mean_of(const std::vector<const RunRecord*>& runs, Field field) {
  if (runs.empty()) return 0.0;
  double sum = 0.0;
  for (const RunRecord* r : runs) sum += static_cast<double>(field(*r));
  return sum / static_cast<double>(runs.size());
}

json interval_json(const Interval& i) { return json::array({i.low, i.high}); }

json mean_json(const MeanEstimate& e) {
  return {{"n", e.n}, {"mean", e.mean}, {"std", e.std}, {"ci95", interval_json(e.ci95)}};
}

json policy_json(const PolicySummary& s, const PolicyPlanSummary& plan) {
  json j = {
      {"policy", std::string(to_string(s.policy))},
      {"runs", s.runs},
      {"reward", mean_json(s.reward)},
      {"reward_home", mean_json(s.reward_home)},
      {"stranded", s.stranded},
      {"stranded_rate", s.stranded_rate},
      {"stranded_wilson95", interval_json(s.stranded_wilson95)},
      {"returned_home_rate", s.returned_home_rate},
      {"over_budget_rate", s.over_budget_rate},
      {"reward_fraction_of_hindsight", nullptr},
      {"reward_minus_fixed_margin", nullptr},
      {"tasks_done_mean", s.tasks_done_mean},
      {"tasks_skipped_mean", s.tasks_skipped_mean},
      {"energy_planned_mean_j", s.energy_planned_mean_j},
      {"energy_used_mean_j", s.energy_used_mean_j},
      {"recourse_mean",
       {{"replans_requested", s.replans_requested_mean},
        {"replans_received", s.replans_received_mean},
        {"replans_failed", s.replans_failed_mean},
        {"returns_home", s.returns_home_mean},
        {"low_voltage_returns", s.low_voltage_returns_mean},
        {"emergencies", s.emergencies_mean}}},
      {"min_state_of_charge", s.min_state_of_charge},
      {"min_state_of_charge_mean", s.min_state_of_charge_mean},
      {"belief",
       {{"boundaries", s.belief.boundaries},
        {"coverage90", s.belief.boundaries > 0 ? json(s.belief_coverage90) : json(nullptr)},
        {"pit", s.belief.pit}}},
      {"plan",
       {{"reward_planned", plan.reward_planned}, {"energy_planned_j", plan.energy_planned_j}}}};
  if (s.reward_fraction_of_hindsight) {
    j["reward_fraction_of_hindsight"] = *s.reward_fraction_of_hindsight;
  }
  if (s.reward_minus_fixed_margin) {
    j["reward_minus_fixed_margin"] = mean_json(*s.reward_minus_fixed_margin);
  }
  return j;
}

std::string csv_number(double x) {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10) << x;
  return s.str();
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  if (!(file << text) || !file.flush()) {
    throw Error(ErrorCode::kInvalidField, "cannot write \"" + path.string() + "\"", "--out");
  }
}

}  // namespace

std::vector<const RunRecord*> runs_of(const MissionCampaign& c, Policy policy) {
  std::vector<const RunRecord*> out;
  for (const RunRecord& r : c.runs) {
    if (r.policy == policy) out.push_back(&r);
  }
  return out;
}

std::vector<PolicySummary> summarise(const MissionCampaign& campaign) {
  std::vector<Policy> order;
  for (const PolicyPlanSummary& p : campaign.plans) order.push_back(p.policy);
  std::optional<std::vector<double>> hindsight, fixed_margin;
  for (Policy p : order) {
    if (p == Policy::kHindsight) hindsight = rewards(runs_of(campaign, p));
    if (p == Policy::kFixedMargin) fixed_margin = rewards(runs_of(campaign, p));
  }
  std::vector<PolicySummary> out;
  for (Policy p : order) {
    const std::vector<const RunRecord*> runs = runs_of(campaign, p);
    PolicySummary s;
    s.policy = p;
    s.runs = runs.size();
    const std::vector<double> reward = rewards(runs);
    s.reward = estimate_mean(reward);
    std::vector<double> home;
    for (const RunRecord* r : runs) home.push_back(r->returned_home ? r->reward : 0.0);
    s.reward_home = estimate_mean(home);
    for (const RunRecord* r : runs) {
      if (r->stranded) ++s.stranded;
      s.min_state_of_charge = std::min(s.min_state_of_charge, r->min_state_of_charge);
    }
    if (!runs.empty()) {
      s.stranded_rate = static_cast<double>(s.stranded) / static_cast<double>(runs.size());
      s.stranded_wilson95 = wilson_interval(s.stranded, runs.size());
    }
    s.returned_home_rate = mean_of(runs, [](const RunRecord& r) { return r.returned_home; });
    s.over_budget_rate = mean_of(runs, [](const RunRecord& r) { return r.over_budget; });
    if (hindsight && !hindsight->empty()) {
      const double best = estimate_mean(*hindsight).mean;
      if (best > 0.0) s.reward_fraction_of_hindsight = s.reward.mean / best;
    }
    if (fixed_margin && p != Policy::kFixedMargin && fixed_margin->size() == reward.size()) {
      s.reward_minus_fixed_margin = estimate_paired_difference(reward, *fixed_margin);
    }
    s.tasks_done_mean = mean_of(runs, [](const RunRecord& r) { return r.tasks_done; });
    s.tasks_skipped_mean = mean_of(runs, [](const RunRecord& r) { return r.tasks_skipped; });
    s.energy_planned_mean_j = mean_of(runs, [](const RunRecord& r) { return r.energy_planned_j; });
    s.energy_used_mean_j = mean_of(runs, [](const RunRecord& r) { return r.energy_used_j; });
    s.replans_requested_mean =
        mean_of(runs, [](const RunRecord& r) { return r.replans_requested; });
    s.replans_received_mean = mean_of(runs, [](const RunRecord& r) { return r.replans_received; });
    s.replans_failed_mean = mean_of(runs, [](const RunRecord& r) { return r.replans_failed; });
    s.returns_home_mean = mean_of(runs, [](const RunRecord& r) { return r.returns_home; });
    s.low_voltage_returns_mean =
        mean_of(runs, [](const RunRecord& r) { return r.low_voltage_returns; });
    s.emergencies_mean = mean_of(runs, [](const RunRecord& r) { return r.emergencies; });
    s.min_state_of_charge_mean =
        mean_of(runs, [](const RunRecord& r) { return r.min_state_of_charge; });
    for (const RunRecord* r : runs) {
      s.belief.boundaries += r->belief.boundaries;
      s.belief.covered90 += r->belief.covered90;
      for (std::size_t i = 0; i < s.belief.pit.size(); ++i) s.belief.pit[i] += r->belief.pit[i];
    }
    s.belief_coverage90 = s.belief.boundaries > 0 ? static_cast<double>(s.belief.covered90) /
                                                        static_cast<double>(s.belief.boundaries)
                                                  : std::numeric_limits<double>::quiet_NaN();
    out.push_back(s);
  }
  return out;
}

void write_runs_csv(std::ostream& out, const std::vector<MissionCampaign>& missions) {
  out << "mission,run,policy,plant_seed,true_wind_mps,true_wind_from_deg,true_current_mps,"
         "true_current_to_deg,reward,reward_planned,tasks_done,tasks_skipped,energy_planned_j,"
         "energy_used_j,budget_j,over_budget,stranded,returned_home,vehicles,vehicles_stranded,"
         "replans_requested,replans_received,replans_failed,returns_home,low_voltage_returns,"
         "emergencies,"
         "min_state_of_charge,duration_s,belief_boundaries,belief_covered90\n";
  for (const MissionCampaign& m : missions) {
    for (const RunRecord& r : m.runs) {
      out << r.mission << ',' << r.run << ',' << to_string(r.policy) << ',' << r.plant_seed << ','
          << csv_number(r.true_wind_mps) << ',' << csv_number(r.true_wind_from_deg) << ','
          << csv_number(r.true_current_mps) << ',' << csv_number(r.true_current_to_deg) << ','
          << csv_number(r.reward) << ',' << csv_number(r.reward_planned) << ',' << r.tasks_done
          << ',' << r.tasks_skipped << ',' << csv_number(r.energy_planned_j) << ','
          << csv_number(r.energy_used_j) << ',' << csv_number(r.budget_j) << ','
          << (r.over_budget ? 1 : 0) << ',' << (r.stranded ? 1 : 0) << ','
          << (r.returned_home ? 1 : 0) << ',' << r.vehicles << ',' << r.vehicles_stranded << ','
          << r.replans_requested << ',' << r.replans_received << ',' << r.replans_failed << ','
          << r.returns_home << ',' << r.low_voltage_returns << ',' << r.emergencies << ','
          << csv_number(r.min_state_of_charge) << ',' << csv_number(r.duration_s) << ','
          << r.belief.boundaries << ',' << r.belief.covered90 << '\n';
    }
  }
}

json summary_json(const std::vector<MissionCampaign>& missions, const CampaignOptions& options) {
  json policies = json::array();
  for (Policy p : options.policies) policies.push_back(std::string(to_string(p)));
  json weather = {{"kind", std::string(core::name_of(options.weather.kind))}};
  if (options.weather.kind == WeatherKind::kDrift) {
    weather["drift_wind_mps"] = options.weather.drift_wind_mps;
    weather["drift_turn_deg"] = options.weather.drift_turn_deg;
  } else if (options.weather.kind == WeatherKind::kFile) {
    weather["file"] = options.weather.file;
  }
  json out = {{"runs", options.runs},
              {"seed", options.seed},
              {"weather", weather},
              {"policies", policies},
              {"max_duration_s", options.max_duration_s},
              {"battery_margin",
               options.battery_margin >= 0.0 ? json(options.battery_margin) : json(nullptr)},
              {"forecaster", options.forecaster ? json(options.forecaster->spec()) : json(nullptr)},
              {"missions", json::array()}};
  for (const MissionCampaign& m : missions) {
    const std::vector<PolicySummary> summaries = summarise(m);
    json entry = {{"mission", m.name}, {"policies", json::array()}};
    for (std::size_t p = 0; p < summaries.size(); ++p) {
      entry["policies"].push_back(policy_json(summaries[p], m.plans[p]));
    }
    out["missions"].push_back(std::move(entry));
  }
  return out;
}

json timings_json(const std::vector<MissionCampaign>& missions, const CampaignTimings& timings) {
  std::size_t flights = 0;
  double simulated_s = 0.0;
  json per_mission = json::array();
  for (const MissionCampaign& m : missions) {
    json planning = json::object();
    for (const PolicyPlanSummary& p : m.plans)
      planning[std::string(to_string(p.policy))] = p.planning_s;
    per_mission.push_back({{"mission", m.name}, {"planning_s", planning}});
    for (const RunRecord& r : m.runs) {
      flights += static_cast<std::size_t>(r.vehicles);
      simulated_s += r.duration_s * r.vehicles;
    }
  }
  const double core_s = timings.wall_s * timings.processes * timings.threads;
  return {{"wall_s", timings.wall_s},
          {"processes", timings.processes},
          {"threads_per_process", timings.threads},
          {"flights", flights},
          {"simulated_s", simulated_s},
          {"simulated_s_per_core_s", core_s > 0.0 ? json(simulated_s / core_s) : json(nullptr)},
          {"missions", per_mission}};
}

void write_campaign_outputs(const std::filesystem::path& dir,
                            const std::vector<MissionCampaign>& missions,
                            const CampaignOptions& options, const CampaignTimings* timings) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    throw Error(ErrorCode::kInvalidField, "cannot create \"" + dir.string() + "\": " + ec.message(),
                "--out");
  }
  std::ostringstream csv;
  write_runs_csv(csv, missions);
  write_file(dir / "runs.csv", csv.str());
  write_file(dir / "summary.json", summary_json(missions, options).dump(2) + "\n");
  if (timings) write_file(dir / "timings.json", timings_json(missions, *timings).dump(2) + "\n");
  for (const MissionCampaign& m : missions) {
    write_file(dir / (m.name + "-reward.svg"), reward_distribution_svg(m));
    write_file(dir / (m.name + "-stranded.svg"), stranded_vs_reward_svg(m));
  }
}

}  // namespace waverley::campaign
