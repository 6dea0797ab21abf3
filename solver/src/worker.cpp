#include "worker.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace waverley::solver::internal {
namespace {

// Noise on the construction's insertion scores for threads other than the first (which builds
// the deterministic greedy solution): enough that the threads start apart.
constexpr double kConstructionNoise = 0.3;

}  // namespace

Worker::Worker(const Model& model, const Deadline& deadline, std::uint64_t seed, int index,
               const std::vector<std::vector<int>>* warm_start, WorkerParams params)
    : model_(model),
      deadline_(deadline),
      rng_(seed),
      index_(index),
      warm_start_(warm_start),
      params_(params),
      ls_(model, deadline),
      cur_(model),
      best_(model) {
  double sum = 0.0;
  int count = 0;
  for (int i : model.customers()) {
    sum += model.Reward(i);
    ++count;
  }
  if (count > 0 && sum > 0.0) mean_reward_ = sum / count;
}

void Worker::Construct() {
  started_ = true;
  Tour t(model_);
  if (warm_start_ != nullptr && index_ == 0) {
    // Keep the warm start's order, dropping what is not a free customer or is repeated; an
    // infeasible tail is trimmed from the end (a prefix may be infeasible alone when costs
    // break the triangle inequality, so the whole sequence is tried first).
    const int m = std::min<int>(model_.num_vehicles(), static_cast<int>(warm_start_->size()));
    for (int v = 0; v < m; ++v) {
      if (!model_.vehicle(v).usable) continue;
      std::vector<int> nodes;
      for (int i : (*warm_start_)[v]) {
        if (i < 0 || i >= model_.num_nodes() || !model_.IsCustomer(i) || t.route_of[i] >= 0) {
          continue;
        }
        if (std::find(nodes.begin(), nodes.end(), i) == nodes.end()) nodes.push_back(i);
      }
      while (!nodes.empty() && !model_.Feasible(v, nodes, model_.RouteCost(v, nodes))) {
        nodes.pop_back();
      }
      t.SetRoute(model_, v, std::move(nodes));
    }
  }
  best_ = t;
  ls_.Insert(&t, index_ == 0 ? nullptr : &rng_, kConstructionNoise, nullptr);
  ls_.Optimize(&t);
  cur_ = t;
  if (t.BetterThan(best_)) best_ = t;
  elite_.Offer(best_);
}

void Worker::RunEpoch(int iterations, const ElitePool& shared) {
  if (!started_) {
    Construct();
    ++iterations_;
    --iterations;
  }
  for (int k = 0; k < iterations && !deadline_.Expired(); ++k) Iterate(shared);
}

void Worker::Iterate(const ElitePool& shared) {
  ++iterations_;
  if (++cycle_position_ >= params_.cycle_iterations) {
    // Reheat from a good solution: an elite one (the shared pool after the first meeting).
    cycle_position_ = 0;
    const auto& pool = shared.empty() ? elite_.tours() : shared.tours();
    cur_ = pool[static_cast<size_t>(rng_.below(static_cast<int>(pool.size())))];
  }
  Tour cand = cur_;
  Destroy(&cand);
  const bool random_order = rng_.uniform_closed_open() < params_.random_insertion;
  ls_.Insert(&cand, &rng_, random_order ? 1.0 : params_.insert_noise, &removed_);
  ls_.Optimize(&cand);
  if (cand.BetterThan(best_)) best_ = cand;
  elite_.Offer(cand);
  const double frac = static_cast<double>(cycle_position_) / params_.cycle_iterations;
  const double temperature = params_.start_temperature * mean_reward_ * (1.0 - frac) * (1.0 - frac);
  const double loss = cur_.reward - cand.reward;
  bool accept = cand.BetterThan(cur_) || loss <= 0.0;
  if (!accept && temperature > 0.0)
    accept = rng_.uniform_closed_open() < std::exp(-loss / temperature);
  if (accept) cur_ = std::move(cand);
}

}  // namespace waverley::solver::internal
