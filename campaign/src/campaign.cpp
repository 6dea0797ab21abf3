#include "waverley/campaign/campaign.hpp"

#include "waverley/core/threads.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace waverley::campaign {
namespace {

int event_count(const agent::AgentSummary& s, const char* kind) {
  const auto it = s.events.find(kind);
  return it == s.events.end() ? 0 : it->second;
}

void add_flight(RunRecord& r, const mission_sim::MissionSimResult& flight,
                const planner::VehiclePlan& plan, double budget_j) {
  const agent::AgentSummary& s = flight.summary;
  r.budget_j += budget_j;
  r.over_budget = r.over_budget || s.energy_used_j > budget_j;
  r.reward += s.reward;
  r.reward_planned += plan.reward;
  r.tasks_done += static_cast<int>(s.tasks_completed.size());
  r.tasks_skipped += static_cast<int>(s.tasks_skipped.size());
  r.energy_planned_j += s.energy_planned_j;
  r.energy_used_j += s.energy_used_j;
  ++r.vehicles;
  if (s.stranded) ++r.vehicles_stranded;
  r.stranded = r.vehicles_stranded > 0;
  r.returned_home = r.returned_home && s.returned_home;
  r.replans_requested += event_count(s, "replan_requested");
  r.replans_received += s.replans;
  r.replans_failed += event_count(s, "replan_failed");
  r.returns_home += event_count(s, "return_home");
  r.emergencies += event_count(s, "emergency");
  r.min_state_of_charge = std::min(r.min_state_of_charge, flight.final_state_of_charge);
  r.belief.boundaries += s.belief.boundaries;
  r.belief.covered90 += s.belief.covered90;
  for (std::size_t i = 0; i < r.belief.pit.size(); ++i) r.belief.pit[i] += s.belief.pit[i];
  r.duration_s = std::max(r.duration_s, s.duration_s);
}

// Every vehicle of the mission flies its plan under `prepared` in the run's true world.
RunRecord fly_run(const NamedMission& real, const PreparedPolicy& prepared, const RunTruth& truth,
                  int run, const CampaignOptions& options) {
  RunRecord r;
  r.mission = real.name;
  r.run = run;
  r.policy = prepared.policy;
  r.plant_seed = truth.plant_seed;
  r.true_wind_mps = truth.weather.wind_speed_mps;
  r.true_wind_from_deg = truth.weather.wind_from_deg;
  r.true_current_mps = truth.weather.current_speed_mps;
  r.true_current_to_deg = truth.weather.current_to_deg;
  r.returned_home = true;
  for (std::size_t k = 0; k < real.mission.vehicles.size(); ++k) {
    const protocol::Vehicle& vehicle = real.mission.vehicles[k];
    mission_sim::MissionSimOptions o;
    o.vehicle = vehicle.id;
    o.agent = policy_agent(prepared.policy, prepared.mission->vehicles[k]);
    o.plant.seed = vehicle_seed(truth, k);
    o.plant.draw_true_model = true;
    o.plant.weather = simulation::WeatherOptions::from(truth.weather);
    o.weather_from_mission = false;
    o.plant_vessel =
        vehicle.vessel;  // the truth is drawn from the real vessel, whatever the belief
    o.run.speedup = 0.0;
    o.run.max_duration_s = options.max_duration_s;
    if (options.forecaster && prepared.policy == Policy::kWaverley) {
      const agent::ForecasterChoice& choice = *options.forecaster;
      o.forecaster = [&choice](const protocol::Vessel& v) { return choice.make(v); };
    }
    const mission_sim::MissionSimResult flight =
        mission_sim::fly_plan(prepared.mission, prepared.planned, o, [&](const nlohmann::json& e) {
          if (e.value("kind", "") == "return_home" && e.value("reason", "") == "low_voltage") {
            ++r.low_voltage_returns;
          }
        });
    add_flight(r, flight, prepared.planned.plan.vehicles[k], vehicle.budget_j);
  }
  return r;
}

PolicyPlanSummary plan_summary(const PreparedPolicy& p) {
  PolicyPlanSummary s;
  s.policy = p.policy;
  for (const planner::VehiclePlan& v : p.planned.plan.vehicles) {
    s.reward_planned += v.reward;
    s.energy_planned_j += v.energy_mean_j;
  }
  s.planning_s = p.planning_s;
  return s;
}

}  // namespace

void summarise_hindsight_plans(MissionCampaign& campaign) {
  for (PolicyPlanSummary& plan : campaign.plans) {
    if (plan.policy != Policy::kHindsight) continue;
    double reward = 0.0, energy = 0.0;
    int n = 0;
    for (const RunRecord& r : campaign.runs) {
      if (r.policy != Policy::kHindsight) continue;
      reward += r.reward_planned;
      energy += r.energy_planned_j;
      ++n;
    }
    plan.reward_planned = n > 0 ? reward / n : 0.0;
    plan.energy_planned_j = n > 0 ? energy / n : 0.0;
  }
}

bool CampaignOptions::IsValid(std::string* error) const {
  if (runs < 1) return invalid(error, "runs must be >= 1");
  if (policies.empty()) return invalid(error, "policies must name at least one policy");
  for (std::size_t i = 0; i < policies.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (policies[i] == policies[j]) {
        return invalid(error, "policies names " + std::string(to_string(policies[i])) + " twice");
      }
    }
  }
  if (threads < 0) return invalid(error, "threads must be >= 0 (0: every hardware thread)");
  if (!(std::isfinite(max_duration_s) && max_duration_s > 0.0)) {
    return invalid(error, "max_duration_s must be > 0");
  }
  if (!std::isfinite(battery_margin)) return invalid(error, "battery_margin must be finite");
  if (first_run < 0 || first_run > runs) return invalid(error, "first_run must be in [0, runs]");
  if (run_count < -1 || (run_count >= 0 && first_run + run_count > runs)) {
    return invalid(error, "run_count must be -1 or within runs - first_run");
  }
  return weather.IsValid(error);
}

protocol::Mission launched_mission(const protocol::Mission& mission,
                                   const CampaignOptions& options) {
  protocol::Mission m = mission;
  if (options.battery_margin < 0.0) return m;
  for (protocol::Vehicle& v : m.vehicles) {
    const double charge = (1.0 + options.battery_margin) * v.budget_j;
    const double full = v.vessel.battery.capacity_j;
    if (charge > full) {
      std::ostringstream msg;
      msg << "vehicle \"" << v.id << "\": a battery margin of " << options.battery_margin
          << " needs " << charge << " J in the battery, more than its full " << full << " J";
      throw Error(ErrorCode::kInvalidField, msg.str(), "/battery_margin");
    }
    v.state_of_charge = charge / full;
  }
  return m;
}

std::vector<MissionCampaign> run_campaign(const std::vector<NamedMission>& missions,
                                          const CampaignOptions& options,
                                          const CampaignProgress& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("campaign options: " + why);
  const int threads = core::resolve_threads(options.threads);
  const int count = options.run_count < 0 ? options.runs - options.first_run : options.run_count;
  const std::size_t policies = options.policies.size();
  const std::size_t total = missions.size() * static_cast<std::size_t>(count);
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex;
  const auto cancelled = [&options] { return options.cancel && options.cancel->load(); };

  std::vector<MissionCampaign> out;
  for (const NamedMission& given : missions) {
    if (cancelled()) return {};
    const NamedMission named{given.name, launched_mission(given.mission, options)};
    MissionCampaign mc;
    mc.name = named.name;
    // The plans made once, on every thread; hindsight's slot stays empty.
    std::vector<std::optional<PreparedPolicy>> shared(policies);
    std::optional<PreparedPolicy> waverley;  // hindsight's basis
    for (std::size_t p = 0; p < policies; ++p) {
      if (options.policies[p] != Policy::kHindsight) {
        shared[p] = prepare_policy(options.policies[p], named.mission, nullptr, threads);
        if (options.policies[p] == Policy::kWaverley) waverley = shared[p];
      }
    }
    const bool plans_hindsight = std::find(options.policies.begin(), options.policies.end(),
                                           Policy::kHindsight) != options.policies.end();
    if (plans_hindsight && !waverley) {
      waverley = prepare_policy(Policy::kWaverley, named.mission, nullptr, threads);
    }
    const planner::PlanBasis basis =
        plans_hindsight ? hindsight_basis(*waverley) : planner::PlanBasis{};
    mc.runs.resize(static_cast<std::size_t>(count) * policies);
    std::vector<double> hindsight_planning_s(static_cast<std::size_t>(count), 0.0);
    std::atomic<bool> skipped{false};
    energy::parallel_for(static_cast<std::size_t>(count), threads, [&](std::size_t i) {
      // At a run boundary: the runs left are not flown (their records would stay empty).
      if (cancelled()) {
        skipped = true;
        return;
      }
      const int run = options.first_run + static_cast<int>(i);
      const RunTruth truth =
          draw_truth(named.mission, options.weather, options.seed, static_cast<std::uint64_t>(run));
      for (std::size_t p = 0; p < policies; ++p) {
        std::optional<PreparedPolicy> own;
        if (!shared[p]) {
          own = prepare_policy(options.policies[p], named.mission, &truth, 1, basis);
          hindsight_planning_s[i] = own->planning_s;
        }
        const PreparedPolicy& prepared = shared[p] ? *shared[p] : *own;
        mc.runs[i * policies + p] = fly_run(named, prepared, truth, run, options);
      }
      const std::size_t finished = ++done;
      if (progress) {
        const std::lock_guard lock(progress_mutex);
        progress(finished, total);
      }
    });
    if (skipped) return {};
    for (std::size_t p = 0; p < policies; ++p) {
      if (shared[p]) {
        mc.plans.push_back(plan_summary(*shared[p]));
        continue;
      }
      PolicyPlanSummary hindsight;
      hindsight.policy = options.policies[p];
      for (double s : hindsight_planning_s) hindsight.planning_s += s / std::max(1, count);
      mc.plans.push_back(hindsight);
    }
    summarise_hindsight_plans(mc);
    out.push_back(std::move(mc));
  }
  return out;
}

}  // namespace waverley::campaign
