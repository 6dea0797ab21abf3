// Flight mode's second look at a route the solver picked on the matrix: the route flown in every
// scenario (flight_model/route_evaluation.hpp), its exact leg and route energies written into the
// vehicle's plan, and the repair of a route whose flights break the budget or the risk bound.
// Shared by planning and replanning. Private to planner/src.
#pragma once

#include "waverley/flight_model/route_evaluation.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission.hpp"

#include <functional>
#include <vector>

namespace waverley::planner::detail {

// A route in group nodes: its first node is where it starts (a node, or
// solver::ReplanProblem::kLocation for a replan's location `from`), home (0) last.
struct GroupRoute {
  std::vector<int> nodes;
  protocol::LocalPoint from;     // where the first node is
  bool mission_start = false;    // flown from the mission's start (not a replan's location)
  double state_of_charge = 1.0;  // the battery's at `from`
};

// Flies the route in `scenarios` worlds of the mission (the vehicle's vessel at its speed),
// from rest at its start facing the first stop.
flight::RouteEvaluation fly(const protocol::Mission& mission, const protocol::Vehicle& vehicle,
                            const GroupState& g, const GroupRoute& route, int scenarios);

// Whether the flown route fits `budget` as the mission's risk mode asks: expected energy within
// it (expected), P(energy > budget) <= alpha under a Gaussian fitted to the flown route energies
// (gaussian), or in the flown scenarios themselves (scenarios). A flight that did not finish
// counts as over budget.
bool fits(const flight::RouteEvaluation& e, double budget, const protocol::RiskOptions& risk);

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

// Replaces the plan's legs, totals and risk figures with the flown ones.
void apply_flights(VehiclePlan& plan, const flight::RouteEvaluation& e, double budget);

}  // namespace waverley::planner::detail
