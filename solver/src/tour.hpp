// A solution under search: the free part of every route plus who visits what.
#pragma once

#include <cstdint>
#include <vector>

#include "model.hpp"
#include "objective.hpp"

namespace waverley::solver::internal {

struct Route {
  std::vector<int> nodes;  // customers only, between the vehicle's (prefix) start and its end
  double cost = 0.0;
  double reward = 0.0;
  // Unique per content change (process-wide counter): lets the local search skip routes and
  // route pairs it already found locally optimal. Copies of a tour share versions.
  std::uint64_t version = 0;
};

// Next route version; process-wide, so that tours passed between threads never collide.
std::uint64_t NextRouteVersion();

class Tour {
 public:
  Tour() = default;
  explicit Tour(const Model& model);

  std::vector<Route> routes;
  std::vector<int> route_of;  // per node: vehicle index, or -1 when not visited
  double reward = 0.0;
  double cost = 0.0;

  // Replace route v's nodes (cost recomputed from the matrix) and update bookkeeping.
  void SetRoute(const Model& model, int v, std::vector<int> nodes);
  void Recount();
  // Lexicographic objective: more reward, then less total cost.
  bool BetterThan(const Tour& other) const;
  // Order-independent fingerprint of the visited set per route (elite pool duplicates).
  std::uint64_t Fingerprint() const;
  // Node at position p of route v's full sequence: start (p = 0), customers..., end.
  int NodeAt(const Model& model, int v, int p) const;
  // The customers with a reward that no route visits, in increasing index order.
  void Unvisited(const Model& model, std::vector<int>* out) const;
};

}  // namespace waverley::solver::internal
