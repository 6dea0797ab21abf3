// Turns a search Tour into the public SolveResult (full routes, costs from the problem's own
// matrix, per-route risk figures).
#pragma once

#include "model.hpp"
#include "tour.hpp"
#include "waverley/solver/result.hpp"

namespace waverley::solver::internal {

SolveResult BuildResult(const Model& model, const Tour& tour, double seconds);

}  // namespace waverley::solver::internal
