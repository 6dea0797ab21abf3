// The moves of the search on a Tour, each keeping every route feasible:
//  - Insert: greedy insertion of unvisited customers (reward / added cost, optional noise);
//  - Exchange: swap a visited customer for an unvisited one of more reward (or equal reward and
//    less cost), the unvisited one at its best position;
//  - InterRoute: relocate a customer to another route, or swap two customers of two routes,
//    when the total cost falls (frees budget for later insertions);
//  - route order: 2-opt / or-opt per route (route_order.hpp).
// Optimize() applies them until none improves (reward first, then total cost).
#pragma once

#include <vector>

#include "deadline.hpp"
#include "model.hpp"
#include "rng.hpp"
#include "tour.hpp"

namespace waverley::solver::internal {

class LocalSearch {
 public:
  LocalSearch(const Model& model, const Deadline& deadline);

  void Optimize(Tour* t);
  // Inserts unvisited customers while some fits. Score reward / added cost, multiplied by a
  // uniform factor in [1 - noise, 1 + noise] when rng is given (noise >= 1: random scores, a
  // random insertion order at each node's cheapest place); nodes with blocked[i] != 0 are left
  // out. Returns whether anything was inserted.
  bool Insert(Tour* t, Rng* rng, double noise, const std::vector<char>* blocked);
  bool ImproveOrders(Tour* t);
  bool Exchange(Tour* t);
  bool InterRoute(Tour* t);
  // Inserts an unvisited customer whose cheapest insertion overshoots the budget by a little,
  // when re-ordering the route (2-opt / or-opt) brings it back within budget: the move that
  // single cheapest insertions miss when costs break the triangle inequality.
  bool InsertWithReorder(Tour* t);

 private:
  // Cheapest insertion of u into route v: added cost and edge index (-1 when v unusable).
  struct Slot {
    double delta = 0.0;
    int edge = -1;
  };
  Slot BestSlot(const Tour& t, int v, int u) const;
  void Unvisited(const Tour& t, std::vector<int>* out) const;
  bool Feasible(int v, const std::vector<int>& nodes, double cost) const {
    return model_.Feasible(v, nodes, cost);
  }
  int Node(const Tour& t, int v, int p) const;  // position p of start, nodes..., end

  const Model& model_;
  const Deadline& deadline_;
  // Versions found locally optimal: per route for the order, per ordered pair for InterRoute,
  // per route and whole-tour signature for Exchange (it also depends on the unvisited set).
  std::vector<std::uint64_t> order_clean_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> pair_clean_;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> exchange_clean_;
  std::vector<int> seq_a_, seq_b_;
  std::vector<int> unvisited_;
  std::vector<double> slot_delta_;
  std::vector<int> slot_edge_;
};

}  // namespace waverley::solver::internal
