#include "waverley/campaign/policy.hpp"

#include "waverley/energy_model/known_world.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/simulation/plant.hpp"

#include <algorithm>
#include <chrono>
#include <sstream>

namespace waverley::campaign {
namespace {

// The paper's trial settings (SPEC §4, medium mission run 7): return home below S_b 0.5,
// replan below S_p 0.85, no task skipping.
constexpr double kPaperDeltaB = 0.5, kPaperDeltaP = 0.85, kPaperDeltaT = -1.0;
// Planning with nothing uncertain needs no more draws than this (they differ only in gusts and
// navigation noise in flight mode, and not at all in paper mode).
constexpr int kKnownWorldSamples = 16;
// Route flights (flight mode) of a plan made once per mission, and of one made every run.
constexpr int kKnownWorldRouteFlights = 8;
constexpr int kHindsightRouteFlights = 2;
// Hindsight's planning effort, every run: tasks tried in the budget its flights leave (the
// mission default is 3), and the solver's stagnation stop from waverley's routes (its automatic
// one is 10,000 iterations for a mission of this size). On 12 runs of the medium mission these
// planned the reward of 4 flights, 3 tries and the automatic stop, in a third of the time
// (docs/performance.md, "Outcome campaigns").
constexpr int kHindsightFillAttempts = 2;
constexpr std::int64_t kHindsightStagnation = 3000;

void known_world_sampling(protocol::PlannerOptions& planner, int route_flights) {
  planner.samples = kKnownWorldSamples;
  planner.scenarios = kKnownWorldSamples;
  planner.route_scenarios = route_flights;
}

}  // namespace

std::vector<Policy> parse_policies(const std::string& list, const std::string& field) {
  std::vector<Policy> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto policy = core::parse<Policy>(name);
    if (!policy) {
      throw Error(
          ErrorCode::kInvalidField,
          "unknown policy \"" + name + "\" (expected fixed-margin, paper, waverley or hindsight)",
          field);
    }
    out.push_back(*policy);
  }
  if (out.empty()) throw Error(ErrorCode::kInvalidField, "expected at least one policy", field);
  return out;
}

protocol::Mission policy_mission(Policy policy, const protocol::Mission& mission,
                                 const RunTruth* truth) {
  protocol::Mission m = mission;
  switch (policy) {
    case Policy::kWaverley:
      break;
    case Policy::kPaper:
      m.planner.mode = protocol::TrajectoryMode::kPaper;
      m.planner.checks = protocol::SupervisorChecks::kPaper;
      m.planner.delta_b = kPaperDeltaB;
      m.planner.delta_p = kPaperDeltaP;
      m.planner.delta_t = kPaperDeltaT;
      break;
    case Policy::kFixedMargin: {
      m.planner.mode = protocol::TrajectoryMode::kPaper;
      m.planner.risk.mode = protocol::RiskMode::kExpected;
      m.planner.risk.run_out_alpha = -1.0;  // today's practice knows nothing of running out
      m.planner.checks = protocol::SupervisorChecks::kPaper;
      m.planner.delta_b = m.planner.delta_p = m.planner.delta_t = -1.0;
      known_world_sampling(m.planner, kKnownWorldRouteFlights);
      m.environment = energy::known_environment(protocol::Environment{});  // calm water
      for (protocol::Vehicle& v : m.vehicles) {
        v.vessel = energy::known_vessel(v.vessel, energy::nominal_sample_model(v.vessel, {}));
        v.reserve_fraction.reset();
        // The operator's budget still holds; the margin binds when it is near the battery.
        v.budget_j = std::min(v.budget_j, kFixedMarginFraction * v.launch_energy_j());
      }
      break;
    }
    case Policy::kHindsight: {
      if (truth == nullptr) {
        throw Error(ErrorCode::kInternal, "the hindsight policy plans with a run's truth");
      }
      m.environment = truth->weather;
      known_world_sampling(m.planner, kHindsightRouteFlights);
      m.planner.fill_attempts = std::min(m.planner.fill_attempts, kHindsightFillAttempts);
      for (std::size_t k = 0; k < m.vehicles.size(); ++k) {
        protocol::Vehicle& v = m.vehicles[k];
        simulation::PlantOptions plant;
        plant.seed = vehicle_seed(*truth, k);
        const protocol::Vessel& real = mission.vehicles[k].vessel;
        v.vessel = energy::known_vessel(real, simulation::true_model(real, plant));
        v.vessel.battery.capacity_j = simulation::true_capacity_j(real, plant);
        // The budget stays the operator's, within the battery it really has.
        v.budget_j = std::min(mission.vehicles[k].budget_j, v.launch_energy_j());
      }
      break;
    }
  }
  return m;
}

agent::AgentOptions policy_agent(Policy policy, const protocol::Vehicle& vehicle) {
  agent::AgentOptions o;
  if (policy == Policy::kFixedMargin) {
    o.checks = protocol::SupervisorChecks::kPaper;
    o.delta_b = o.delta_p = o.delta_t = -1.0;
    o.low_voltage_v = vehicle.vessel.battery.warn_voltage_v;
    o.low_voltage_timer_s = kLowVoltageTimerS;
  } else if (policy == Policy::kPaper) {
    o.checks = protocol::SupervisorChecks::kPaper;
    o.delta_b = kPaperDeltaB;
    o.delta_p = kPaperDeltaP;
    o.delta_t = kPaperDeltaT;
    o.use_scenarios = false;
  }
  return o;
}

PreparedPolicy prepare_policy(Policy policy, const protocol::Mission& mission,
                              const RunTruth* truth, int planner_threads,
                              const planner::PlanBasis& basis) {
  const auto start = std::chrono::steady_clock::now();
  protocol::Mission m = policy_mission(policy, mission, truth);
  m.planner.threads = planner_threads;
  PreparedPolicy out;
  out.policy = policy;
  out.planned = planner::plan_mission_with_state(m, {}, basis);
  m.planner.threads = 1;
  out.mission = std::make_shared<const protocol::Mission>(std::move(m));
  out.planning_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

planner::PlanBasis hindsight_basis(const PreparedPolicy& waverley) {
  planner::PlanBasis basis;
  basis.stagnation_iterations = kHindsightStagnation;
  const protocol::Mission& mission = *waverley.mission;
  for (std::size_t k = 0; k < mission.vehicles.size(); ++k) {
    basis.calibrations.push_back(planner::flight_calibration(*waverley.planned.state, k));
    std::vector<std::string> route;
    for (const planner::VehiclePlan& v : waverley.planned.plan.vehicles) {
      if (v.vehicle == mission.vehicles[k].id) route = v.tasks;
    }
    basis.initial_routes.push_back(std::move(route));
  }
  return basis;
}

}  // namespace waverley::campaign
