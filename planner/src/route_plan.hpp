// Flight mode's second look at a route the solver picked on the matrix: the route flown in every
// scenario (flight_model/route_evaluation.hpp), its exact leg and route energies written into the
// vehicle's plan, and the repair of a route whose flights break the budget or the risk bound.
// Shared by planning and replanning. Private to planner/src.
#pragma once

#include "route_description.hpp"

#include "waverley/energy_model/battery_model.hpp"
#include "waverley/flight_model/route_evaluation.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission.hpp"

#include <functional>
#include <optional>
#include <vector>

namespace waverley::planner::detail {

// A route in group nodes: its first node is where it starts (a node, or
// solver::ReplanProblem::kLocation for a replan's location `from`), home (0) last.
struct GroupRoute {
  std::vector<int> nodes;
  protocol::LocalPoint from;     // where the first node is
  bool mission_start = false;    // flown from the mission's start (not a replan's location)
  double state_of_charge = 1.0;  // the battery's at `from`
  VehicleBelief learned;         // a replan's: what the vehicle learned on the way (replan.hpp)
  // A replan's: the weather its flights are flown in, where the vehicle measured it (empty:
  // the mission's forecast).
  std::optional<protocol::Environment> weather;
};

// Flies the route in `scenarios` worlds of the mission (the vehicle's vessel at its speed, in
// the route's weather), from rest at its start facing the first stop; with `home_legs`, also
// straight home from every leg's start (flight::RouteEvaluationOptions::home_legs).
flight::RouteEvaluation fly(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                            const GroupState& g, const GroupRoute& route, int scenarios,
                            bool home_legs = false);

// What a flown route must keep: `budget` as the mission's risk mode asks, and P(run out) <=
// risk.run_out_alpha (when bounded), with the vehicle's battery from the route's charge.
struct RouteLimits {
  double budget_j = 0.0;
  protocol::RiskOptions risk;
  energy::BatteryModel battery;  // the vehicle's
  double state_of_charge = 1.0;  // at the route's start
  // The least the battery must still deliver: the hotel load (the ESCs throttle the thrusters
  // at the supply floor, which the flights simulate; below the cut-off at the hotel load the
  // electronics brown out).
  double cutoff_load_w = 0.0;
  VehicleBelief learned;
};
RouteLimits route_limits(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                         const GroupRoute& route, double budget_j);

// The flown route's risk figures. Each world's energy is its flight's times the learned scale,
// weighed by the learned weights. P(exceed budget): under a Gaussian fitted to the flown route
// energies, and in the flown worlds themselves. P(run out), for the margin (the battery's usable
// energy, down to its cut-off at the hotel load from the route's charge, or the vehicle's own
// estimate, less the route's energy): the flown worlds' margins smoothed by a kernel (the
// capacity's and the scale's spread and Silverman's bandwidth), or the share of worlds that ran
// out if larger. A flight that did not finish is over the budget and out.
struct FlownRisk {
  double mean_j = 0.0, std_j = 0.0;  // of the finished flights' energies
  int finished = 0;
  double incomplete = 0.0;  // weight of the flights that did not finish
  double p_exceed_gaussian = 0.0, p_exceed_scenarios = 0.0;
  double p_run_out = 0.0;
  double usable_j = 0.0, usable_std_j = 0.0;  // at launch: the worlds' weighted mean
};
FlownRisk flown_risk(const flight::RouteEvaluation& e, const RouteLimits& limits);

// Whether the flown route fits the limits: the budget as the risk mode asks (expected: expected
// energy within it and at most 5 % of flights unfinished; gaussian, scenarios: P(energy >
// budget) <= alpha by either figure above), and P(run out) <= run_out_alpha.
bool fits(const flight::RouteEvaluation& e, const RouteLimits& limits);

// The matrix's estimate of a leg between route nodes (for choosing which task to drop).
using LegCost = std::function<double(int from, int to)>;

// Flies the route in the mission's route_scenarios worlds; while the flights do not fit, drops a
// task and flies again: the one losing the least reward whose removal alone makes the route fit,
// else the one that saves the most energy per reward on `cost` (candidates are probed with fewer
// worlds first). Returns the evaluation of the route kept; `route` is updated and `dropped`
// counts the tasks removed.
flight::RouteEvaluation fly_and_repair(const protocol::Mission& mission,
                                       const protocol::Vehicle& vehicle, const GroupState& g,
                                       GroupRoute& route, double budget, const LegCost& cost,
                                       int* dropped);

// The matrix prices a leg without knowing how the vehicle arrives, so a flown route can leave
// budget unused. Tries planner.fill_attempts of `candidates` (task nodes on no route), the most
// reward per matrix energy at its cheapest position first, and keeps each whose route still
// fits when flown (probed, then confirmed in every world). `route`, `e` and `candidates` are
// updated; returns the tasks added.
int fill_leftover(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                  const GroupState& g, GroupRoute& route, double budget, const LegCost& cost,
                  std::vector<int>& candidates, flight::RouteEvaluation& e);

// Replaces the plan's legs, totals and risk figures with the flown ones, and gives it the
// worlds of its completed flights (RouteWorlds: each leg's energy and duration, and the energy
// straight home from each leg's start from `legs`, the matrix's scenario of the same world).
void apply_flights(VehiclePlan& plan, const flight::RouteEvaluation& e, const RouteLimits& limits,
                   const GroupRoute& route, const RouteLegs& legs);

}  // namespace waverley::planner::detail
