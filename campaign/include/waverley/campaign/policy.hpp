// The ways of running a mission that a campaign compares, each built from the product's parts:
//   fixed-margin  what operators do today: plan by distance and nominal power (paper mode, the
//                 identified vessel in calm water, no uncertainty) within 70 % of the battery
//                 (a 30 % margin; or the mission's budget when that is less); onboard only a
//                 battery failsafe in ArduPilot's manner, a low voltage (the vessel's warn voltage,
//                 10 s below it) returns home and the critical one (V_lim) cuts the motors; no
//                 survival checks.
//   paper         the paper's method: paper-mode matrix, the paper's checks on Gaussian survival
//                 functions, the trials' thresholds (delta_b 0.5, delta_p 0.85, delta_t off).
//   waverley      the product at its defaults (flight mode, P(run out) <= 0.001, the belief
//                 checks, the mission's planner settings).
//   hindsight     an upper bound: planned with the run's true vessel and weather (flight mode,
//                 nothing uncertain but gusts and sensor noise), flown like waverley. It plans
//                 on waverley's plan (hindsight_basis): the legs are the truth's own paper legs
//                 scaled by the flight calibration waverley measured, the search starts from
//                 waverley's routes, and its routes are flown in the truth before they are sent.
// Planning is once per mission and policy, except hindsight's, which needs the run's truth.
#pragma once

#include "waverley/agent/agent.hpp"
#include "waverley/campaign/truth.hpp"
#include "waverley/core/enum_names.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/protocol/mission.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace waverley::campaign {

enum class Policy { kFixedMargin, kPaper, kWaverley, kHindsight };
inline constexpr core::EnumName<Policy> kPolicyNames[] = {{Policy::kFixedMargin, "fixed-margin"},
                                                          {Policy::kPaper, "paper"},
                                                          {Policy::kWaverley, "waverley"},
                                                          {Policy::kHindsight, "hindsight"}};
constexpr const auto& enum_names(Policy) { return kPolicyNames; }
inline std::string_view to_string(Policy p) { return core::name_of(p); }
// Comma-separated names ("fixed-margin,paper"); throws waverley::Error naming `field` for an
// unknown one or an empty list.
std::vector<Policy> parse_policies(const std::string& list, const std::string& field);

// Today's practice in numbers.
inline constexpr double kFixedMarginFraction = 0.7;  // plan within 70 % of the battery
inline constexpr double kLowVoltageTimerS = 10.0;    // ArduPilot's BATT_LOW_TIMER default

// A policy made ready to fly: the mission as it planned it (its belief, with one planner
// thread: flights run one per thread and so do their replans) and the plan with the state
// replans work on.
struct PreparedPolicy {
  Policy policy = Policy::kWaverley;
  std::shared_ptr<const protocol::Mission> mission;
  planner::PlannedMission planned;
  double planning_s = 0.0;  // wall
};

// The mission as `policy` plans it. Hindsight needs the run's truth; the others ignore it.
protocol::Mission policy_mission(Policy policy, const protocol::Mission& mission,
                                 const RunTruth* truth);
// The onboard agent's settings of `policy` for `vehicle`.
agent::AgentOptions policy_agent(Policy policy, const protocol::Vehicle& vehicle);

// Plans the mission for `policy` (hindsight: for the run whose truth is given) on
// `planner_threads` threads, from `basis` when given.
PreparedPolicy prepare_policy(Policy policy, const protocol::Mission& mission,
                              const RunTruth* truth, int planner_threads,
                              const planner::PlanBasis& basis = {});

// What hindsight plans every run from: the waverley policy's plan of the mission (its flight
// calibration per vehicle and its routes).
planner::PlanBasis hindsight_basis(const PreparedPolicy& waverley);

}  // namespace waverley::campaign
