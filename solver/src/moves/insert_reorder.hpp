// Insert and re-order: an unvisited customer whose cheapest insertion overshoots a route's budget
// by a little goes in anyway when re-ordering the route (2-opt / or-opt) brings it back within
// budget: the move that single cheapest insertions miss when costs break the triangle
// inequality.
#pragma once

#include <vector>

#include "../deadline.hpp"
#include "../model.hpp"
#include "../tour.hpp"

namespace waverley::solver::internal {

class InsertReorderMove {
 public:
  explicit InsertReorderMove(const Model& model) : model_(model) {}

  // Tries the unvisited customers by decreasing reward; applies the first insertion that the
  // re-ordering makes fit. Returns whether one was applied.
  bool Run(Tour* t, const Deadline& deadline);

 private:
  const Model& model_;
  std::vector<int> unvisited_;
};

}  // namespace waverley::solver::internal
