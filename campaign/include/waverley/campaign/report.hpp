// A campaign's outputs: runs.csv (one row per run and policy), summary.json (per mission and
// policy: reward with its 95 % interval, the stranded rate with its Wilson interval, reward as a
// fraction of hindsight's, paired differences against fixed-margin, recourse and energy means),
// and two SVG plots per mission (the reward distribution per policy; stranded rate against mean
// reward).
#pragma once

#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/statistics.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace waverley::campaign {

struct PolicySummary {
  Policy policy = Policy::kWaverley;
  std::size_t runs = 0;
  MeanEstimate reward;
  // The reward of the runs that came home, 0 for a stranded run: what the operator has at the end
  // of the day without a rescue (a stranded vehicle's tasks may be done, but it is not back).
  MeanEstimate reward_home;
  std::size_t stranded = 0;
  double stranded_rate = 0.0;
  Interval stranded_wilson95;
  double returned_home_rate = 0.0;
  double over_budget_rate = 0.0;  // runs that spent more than the mission's budget
  // Mean reward over hindsight's (ratio of the means, run for run the same truths); empty
  // without a hindsight policy or when hindsight collected nothing.
  std::optional<double> reward_fraction_of_hindsight;
  // Mean of (this policy's reward - fixed-margin's) over the same runs; empty without
  // fixed-margin.
  std::optional<MeanEstimate> reward_minus_fixed_margin;
  double tasks_done_mean = 0.0, tasks_skipped_mean = 0.0;
  double energy_planned_mean_j = 0.0, energy_used_mean_j = 0.0;
  double replans_requested_mean = 0.0, replans_received_mean = 0.0;
  double replans_failed_mean = 0.0, returns_home_mean = 0.0, low_voltage_returns_mean = 0.0;
  double emergencies_mean = 0.0;
  double min_state_of_charge = 1.0, min_state_of_charge_mean = 1.0;
  // Belief checks: the task boundaries scored over the runs, the share whose 90 % band held
  // what was then spent (NaN: none scored), and the PIT histogram (belief_calibration.hpp).
  agent::BeliefScore belief;
  double belief_coverage90 = 0.0;
};

// Per policy, in the campaign's policy order.
std::vector<PolicySummary> summarise(const MissionCampaign& campaign);
// The policy's runs, in run order.
std::vector<const RunRecord*> runs_of(const MissionCampaign& campaign, Policy policy);

// The CSV header and rows (every mission); numbers with full precision.
void write_runs_csv(std::ostream& out, const std::vector<MissionCampaign>& missions);
nlohmann::json summary_json(const std::vector<MissionCampaign>& missions,
                            const CampaignOptions& options);

// How long the campaign took where it ran: not a result (runs.csv and summary.json are a
// function of the missions and options alone; timings.json is apart so that they stay so).
struct CampaignTimings {
  double wall_s = 0.0;
  int processes = 1;  // MPI ranks
  int threads = 1;    // per process
};
// Wall time, flights, simulated mission time and its ratio to the CPU time (simulated seconds per
// core-second), and each policy's planning time.
nlohmann::json timings_json(const std::vector<MissionCampaign>& missions,
                            const CampaignTimings& timings);

// Writes runs.csv, summary.json, timings.json (when `timings` is given) and, per mission,
// <name>-reward.svg and <name>-stranded.svg into `dir` (created). Throws waverley::Error naming
// --out when a file cannot be written.
void write_campaign_outputs(const std::filesystem::path& dir,
                            const std::vector<MissionCampaign>& missions,
                            const CampaignOptions& options,
                            const CampaignTimings* timings = nullptr);

}  // namespace waverley::campaign
