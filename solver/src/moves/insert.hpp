// Greedy insertion: while some unvisited customer fits, insert the one of best score (reward /
// added cost at its cheapest place, optionally with noise) into the route where it scores best.
// The construction, every repair after a removal and the descent use it.
#pragma once

#include <vector>

#include "waverley/core/random.hpp"

#include "../deadline.hpp"
#include "../model.hpp"
#include "../tour.hpp"

namespace waverley::solver::internal {

// Cheapest insertion of a customer into a route: added cost and edge index (edge -1 when the
// route's vehicle is unusable).
struct Slot {
  double delta = 0.0;
  int edge = -1;
};
// Gain of inserting u into route v at its cheapest edge.
Slot CheapestSlot(const Model& model, const Tour& t, int v, int u);

class InsertMove {
 public:
  explicit InsertMove(const Model& model) : model_(model) {}

  // Inserts unvisited customers while some fits. Score reward / added cost, multiplied by a
  // uniform factor in [1 - noise, 1 + noise] when rng is given (noise >= 1: random scores, a
  // random insertion order at each node's cheapest place); nodes with blocked[i] != 0 are left
  // out. Returns whether anything was inserted.
  bool Run(Tour* t, core::Rng* rng, double noise, const std::vector<char>* blocked,
           const Deadline& deadline);

 private:
  struct Choice {
    int waiting = -1;  // index into waiting_
    int v = -1;
  };
  // Re-prices every waiting customer's cheapest slot in route v.
  void Refresh(const Tour& t, int v);
  // The best-scoring (customer, route) pair that fits the route's budget, if any.
  Choice Pick(const Tour& t, core::Rng* rng, double noise);
  // Validity and apply: inserts the choice unless the risk constraint refuses it (then that
  // route is not offered again for this customer until it changes).
  bool Commit(Tour* t, const Choice& c);
  double& Delta(int waiting, int v) { return slot_delta_[Index(waiting, v)]; }
  std::size_t Index(int waiting, int v) const {
    return static_cast<std::size_t>(waiting) * model_.num_vehicles() + v;
  }

  const Model& model_;
  std::vector<int> waiting_;  // unvisited candidates; -1 once inserted
  std::vector<double> slot_delta_;
  std::vector<int> slot_edge_;
  std::vector<int> candidate_;
};

}  // namespace waverley::solver::internal
