// Exchange: a visited customer x of a route leaves and an unvisited customer u takes its place
// (at u's cheapest position in the route without x), when u brings more reward, or as much for
// less cost. O(1) per (x, u) pair from u's three cheapest insertion edges.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "../deadline.hpp"
#include "../model.hpp"
#include "../tour.hpp"
#include "placement.hpp"

namespace waverley::solver::internal {

class ExchangeMove {
 public:
  explicit ExchangeMove(const Model& model);

  // Applies the best exchange of each route in turn. `unvisited` lists the candidates; a used
  // entry becomes -1. Returns whether any route changed.
  bool Run(Tour* t, std::vector<int>* unvisited, const Deadline& deadline);

 private:
  struct Candidate {
    double gain = 0.0;         // reward of u minus reward of x
    double cost = 0.0;         // route cost after the exchange
    int position = -1;         // 1-based position of x
    std::size_t incoming = 0;  // index of u in the unvisited list
    Placement at;
  };

  // Gain: the cheapest edges of every unvisited customer into route v.
  void PriceInsertions(const Tour& t, int v, const std::vector<int>& unvisited);
  // The best exchange on route v that is valid (budget, risk), if any.
  std::optional<Candidate> Best(const Tour& t, int v, const std::vector<int>& unvisited) const;
  // Validity beyond the budget: the risk constraint on the exchanged route.
  bool RiskOk(const Tour& t, int v, int position, const Placement& at, int u) const;
  // Apply: the route's customers after the exchange.
  static std::vector<int> Exchanged(const std::vector<int>& nodes, int position,
                                    const Placement& at, int u);

  const Model& model_;
  // Per route: (route version, whole-tour signature) found without an improving exchange (the
  // exchange also depends on the unvisited set, which the signature stands for).
  std::vector<std::pair<std::uint64_t, std::uint64_t>> clean_;
  std::vector<CheapestEdges> edges_;
};

}  // namespace waverley::solver::internal
