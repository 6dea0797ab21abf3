// Readers for the benchmark text formats. Errors throw std::invalid_argument whose message names
// the line ("line 4: expected 'x y score'").
#pragma once

#include <istream>
#include <string>

#include "waverley/solver/problem.hpp"

namespace waverley::solver {

// Chao, Golden & Wasil (1996) TOP format: `n N`, `m M`, `tmax T`, then N lines `x y score`;
// first point = every route's start, last point = its end; Euclidean double-precision costs;
// every vehicle's budget is T.
Problem ReadChaoTop(std::istream& in);

// Tsiligirides / Chao OP format: first line `Tmax P`, then `x y score` lines; first point =
// start, SECOND point = end; P vehicles (paths) with budget Tmax each.
Problem ReadOrienteering(std::istream& in);

}  // namespace waverley::solver
