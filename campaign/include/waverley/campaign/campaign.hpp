// An outcome campaign (issue 12): many runs of each mission, every policy flying the same
// truth per run (common random numbers), each flight the onboard agent against the simulated
// vessel with the shore answered in process (mission_sim/). Plans are made once per mission and
// policy; hindsight's once per run. A run's record depends only on (mission, options.seed, run),
// not on the threads or the process that flew it, so that runs can be split over processes.
#pragma once

#include "waverley/agent/belief_calibration.hpp"
#include "waverley/agent/forecaster_choice.hpp"

#include "waverley/campaign/policy.hpp"
#include "waverley/campaign/truth.hpp"
#include "waverley/protocol/mission.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace waverley::campaign {

struct CampaignOptions {
  int runs = 100;       // per mission, >= 1
  WeatherCase weather;  // the truth's weather
  std::vector<Policy> policies = {Policy::kFixedMargin, Policy::kPaper, Policy::kWaverley,
                                  Policy::kHindsight};
  std::uint64_t seed = 1;          // the campaign's: run r's truth is a function of (seed, r)
  int threads = 0;                 // 0: every hardware thread
  double max_duration_s = 7200.0;  // agent time; a vehicle still out then is stranded
  // >= 0: every vehicle launches with (1 + battery_margin) x its budget in the battery (its
  // state_of_charge set so, run_campaign throws Error naming /battery_margin when that is more
  // than a full battery), a campaign near the battery whatever charge the missions give; < 0:
  // the missions' own state of charge.
  double battery_margin = -1.0;
  // The waverley policy's onboard energy forecaster (forecast-triggered recourse, agent.hpp);
  // the other policies fly without one. Empty: none. A campaign with and one without on the
  // same seed fly the same truths: the difference is the forecaster's.
  std::optional<agent::ForecasterChoice> forecaster;
  // The runs this process flies, [first_run, first_run + run_count) of 0 .. runs - 1; a count
  // of -1 means all from first_run (a share of the campaign, e.g. one MPI rank's).
  int first_run = 0;
  int run_count = -1;
  // Checked before each run (and before each mission's plans): once it is true no further run
  // starts, and run_campaign returns an empty result when the runs in flight are done, so that
  // a server stopping does not wait for a long campaign. Not owned; null: never cancelled.
  const std::atomic<bool>* cancel = nullptr;

  bool IsValid(std::string* error) const;
};

// The mission as the campaign flies it: its vehicles' charge set by options.battery_margin.
protocol::Mission launched_mission(const protocol::Mission& mission,
                                   const CampaignOptions& options);

struct NamedMission {
  std::string name;  // reports' key (the file's stem)
  protocol::Mission mission;
};

// One run of one mission under one policy, summed over the mission's vehicles.
struct RunRecord {
  std::string mission;
  int run = 0;
  Policy policy = Policy::kWaverley;
  // The run's truth (the same for every policy of the run): the plant seed of its first vehicle
  // and the real mean weather.
  std::uint64_t plant_seed = 0;
  double true_wind_mps = 0.0, true_wind_from_deg = 0.0;
  double true_current_mps = 0.0, true_current_to_deg = 0.0;
  double reward = 0.0;          // of the tasks done
  double reward_planned = 0.0;  // of the plan the run started from
  int tasks_done = 0, tasks_skipped = 0;
  double energy_planned_j = 0.0;  // the first plan's expected route energy
  double energy_used_j = 0.0;     // measured by the agent's monitor
  double budget_j = 0.0;          // the mission's (the operator's), whatever the policy planned to
  bool over_budget = false;       // some vehicle used more than its budget
  bool stranded = false;          // some vehicle did not come home (power save, depleted, late)
  bool returned_home = false;     // every vehicle came home
  int vehicles = 0, vehicles_stranded = 0;
  // Recourse taken (events of the agent): tasks skipped by Alg. 1, replans asked, plans received,
  // replans that failed (shore out of range, refused), early returns home, emergency power saves.
  int replans_requested = 0, replans_received = 0, replans_failed = 0;
  int returns_home = 0, emergencies = 0;
  int low_voltage_returns = 0;       // of the returns home, those the low-voltage failsafe ordered
  double min_state_of_charge = 1.0;  // of the real battery over the run
  double duration_s = 0.0;           // the longest vehicle's
  // Belief checks: the belief's predictions of the remaining route scored against what was
  // spent (agent::BeliefScore, summed over the vehicles).
  agent::BeliefScore belief;
};

struct PolicyPlanSummary {
  Policy policy = Policy::kWaverley;
  double reward_planned = 0.0;    // hindsight: mean over its runs' plans
  double energy_planned_j = 0.0;  // likewise
  double planning_s = 0.0;        // wall, this process (hindsight: mean per run); not a result
};

struct MissionCampaign {
  std::string name;
  std::vector<PolicyPlanSummary> plans;  // in options.policies order
  std::vector<RunRecord> runs;           // run-major, policies in options.policies order
};

// Called after each run with the runs done and the total (all missions).
using CampaignProgress = std::function<void(std::size_t done, std::size_t total)>;

// Hindsight plans once per run: its plan summary is the mean of its runs' records. Called by
// run_campaign, and again after records of several processes are merged.
void summarise_hindsight_plans(MissionCampaign& campaign);

// Throws std::invalid_argument for invalid options, waverley::Error for a mission that cannot
// be planned. Empty when options.cancel stopped it before every run was flown (the caller, who
// set the flag, knows why; a partial campaign is not returned, as its statistics would mislead).
std::vector<MissionCampaign> run_campaign(const std::vector<NamedMission>& missions,
                                          const CampaignOptions& options,
                                          const CampaignProgress& progress = {});

}  // namespace waverley::campaign
