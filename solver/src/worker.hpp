// One thread's iterated local search (ruin and recreate): remove some customers with one of
// five removal operators (random, route segment, related by cost, worst reward per saving,
// whole route), reinsert greedily with noise while the removed ones wait, descend with the
// local search, accept by record-to-record travel, restart from the elite pool after a long
// stagnation. All randomness comes from the worker's own seeded generator, so a worker's path
// depends only on its seed and on the shared pool it reads at meetings.
#pragma once

#include <cstdint>
#include <vector>

#include "deadline.hpp"
#include "elite_pool.hpp"
#include "local_search.hpp"
#include "model.hpp"
#include "tour.hpp"
#include "waverley/core/random.hpp"

namespace waverley::solver::internal {

// Tuning of the search; fixed defaults (measured on the Chao set, see docs/solver.md).
struct WorkerParams {
  // Simulated-annealing acceptance on the reward: a candidate that loses d reward is accepted
  // with probability exp(-d / T), T falling quadratically from start_temperature * (mean
  // customer reward) to 0 over each cycle of cycle_iterations; then the worker reheats from an
  // elite solution. A hot start (5, i.e. almost a random walk early in a cycle) beat 0.2-3 on
  // the Chao sets 4 and 5 (mean gap 0.08 % vs 0.52 % at 0.6 on p4.2.*, 1 s, 2 threads).
  double start_temperature = 5.0;
  int cycle_iterations = 600;
  double insert_noise = 0.2;       // noise on insertion scores after a removal
  double random_insertion = 0.25;  // share of repairs that insert in a random order instead
  double max_remove_fraction = 0.3;
};

class Worker {
 public:
  Worker(const Model& model, const Deadline& deadline, std::uint64_t seed, int index,
         const std::vector<std::vector<int>>* warm_start, WorkerParams params = {});

  // Runs `iterations` iterations (fewer if the deadline passes). `shared` is the pool merged
  // at the last meeting; it is only read.
  void RunEpoch(int iterations, const ElitePool& shared);

  const Tour& best() const { return best_; }
  const ElitePool& elite() const { return elite_; }
  std::int64_t iterations() const { return iterations_; }

 private:
  void Construct();
  void Iterate(const ElitePool& shared);
  // Ruin (ruin.cpp): removes some customers with a random operator, marking them in removed_.
  void Destroy(Tour* t);
  void RemoveRandom(int q);
  void RemoveSegment(const Tour& t, int q);
  void RemoveRelated(int q);
  void RemoveWorst(const Tour& t, int q);
  void RemoveRoute(const Tour& t);
  int RandomNonEmptyRoute(const Tour& t);
  // Takes the marked customers out of their routes, except where that breaks a route.
  void DropRemoved(Tour* t);
  // Hands two routes to each other's vehicles when both fit.
  void HandOverRoutes(Tour* t);

  const Model& model_;
  const Deadline& deadline_;
  core::Rng rng_;
  int index_;
  const std::vector<std::vector<int>>* warm_start_;
  WorkerParams params_;
  LocalSearch ls_;
  bool started_ = false;
  Tour cur_;
  Tour best_;
  ElitePool elite_;
  std::int64_t iterations_ = 0;
  std::int64_t cycle_position_ = 0;
  double mean_reward_ = 1.0;
  std::vector<char> removed_;
  std::vector<int> visited_;
};

}  // namespace waverley::solver::internal
