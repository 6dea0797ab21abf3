// The moves between two routes a and b: relocate (relocate.hpp) and swap (swap.hpp). For each
// ordered pair of routes the best of all relocations of a's customers into b and all swaps is
// applied when it lowers the total cost. Insertion costs come from each customer's three
// cheapest edges in the other route, so a swap is priced in O(1).
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "../deadline.hpp"
#include "../model.hpp"
#include "../tour.hpp"
#include "placement.hpp"
#include "swap.hpp"

namespace waverley::solver::internal {

class InterRouteMove {
 public:
  explicit InterRouteMove(const Model& model);

  // Applies the best move of every ordered pair of routes in turn; returns whether any applied.
  bool Run(Tour* t, const Deadline& deadline);

 private:
  // The best move of a pair: a relocation of a's customer at position i (j == 0) or its swap
  // with b's customer at position j.
  struct Candidate {
    double delta = 0.0;  // change of cost(a) + cost(b)
    int i = -1;
    int j = 0;
    Swap placements;  // relocation: x_in_b only
  };

  // Gain: the cheapest edges of a's customers into b and of b's into a (from seq_a_, seq_b_).
  void PriceInsertions();
  std::optional<Candidate> Best(const Tour& t, int a, int b) const;
  // Apply, when the changed routes pass the risk constraint (validity beyond the budgets).
  bool Apply(Tour* t, int a, int b, const Candidate& c) const;
  // start, customers..., end of route v into *seq.
  void Sequence(const Tour& t, int v, std::vector<int>* seq) const;

  const Model& model_;
  // Per ordered pair (a, b): the versions of both routes when no move between them helped.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> clean_;
  std::vector<int> seq_a_, seq_b_;
  std::vector<CheapestEdges> a_into_b_, b_into_a_;
};

}  // namespace waverley::solver::internal
