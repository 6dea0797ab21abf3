// The descent: the moves of moves/ applied to a Tour until none improves (reward first, then
// total cost), every route kept feasible:
//  - route order: 2-opt / or-opt per route (route_order.hpp);
//  - insert: greedy insertion of unvisited customers (moves/insert.hpp);
//  - exchange: a visited customer for an unvisited one of more reward, or equal reward and less
//    cost (moves/exchange.hpp);
//  - inter-route relocate and swap that lower the total cost (moves/inter_route.hpp);
//  - insert and re-order, when nothing else helps (moves/insert_reorder.hpp).
#pragma once

#include <cstdint>
#include <vector>

#include "deadline.hpp"
#include "model.hpp"
#include "moves/exchange.hpp"
#include "moves/insert.hpp"
#include "moves/insert_reorder.hpp"
#include "moves/inter_route.hpp"
#include "tour.hpp"
#include "waverley/core/random.hpp"

namespace waverley::solver::internal {

class LocalSearch {
 public:
  LocalSearch(const Model& model, const Deadline& deadline);

  void Optimize(Tour* t);
  // Greedy insertion (InsertMove::Run): the construction and the repairs call it directly.
  bool Insert(Tour* t, core::Rng* rng, double noise, const std::vector<char>* blocked) {
    return insert_.Run(t, rng, noise, blocked, deadline_);
  }

 private:
  // 2-opt / or-opt on every route whose order changed since it was last found locally optimal.
  bool ImproveOrders(Tour* t);

  const Model& model_;
  const Deadline& deadline_;
  InsertMove insert_;
  ExchangeMove exchange_;
  InterRouteMove inter_route_;
  InsertReorderMove insert_reorder_;
  std::vector<std::uint64_t> order_clean_;  // per route: the version found locally optimal
  std::vector<int> unvisited_;
};

}  // namespace waverley::solver::internal
