#include "worker.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace waverley::solver::internal {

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
  ls_.Insert(&t, index_ == 0 ? nullptr : &rng_, 0.3, nullptr);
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
    cur_ = pool[static_cast<size_t>(rng_.Below(static_cast<int>(pool.size())))];
  }
  Tour cand = cur_;
  Destroy(&cand);
  const bool random_order = rng_.Uniform() < params_.random_insertion;
  ls_.Insert(&cand, &rng_, random_order ? 1.0 : params_.insert_noise, &removed_);
  ls_.Optimize(&cand);
  if (cand.BetterThan(best_)) best_ = cand;
  elite_.Offer(cand);
  const double frac = static_cast<double>(cycle_position_) / params_.cycle_iterations;
  const double temperature = params_.start_temperature * mean_reward_ * (1.0 - frac) * (1.0 - frac);
  const double loss = cur_.reward - cand.reward;
  bool accept = cand.BetterThan(cur_) || loss <= 0.0;
  if (!accept && temperature > 0.0) accept = rng_.Uniform() < std::exp(-loss / temperature);
  if (accept) cur_ = std::move(cand);
}

void Worker::Destroy(Tour* t) {
  removed_.assign(static_cast<size_t>(model_.num_nodes()), 0);
  visited_.clear();
  for (const auto& r : t->routes) visited_.insert(visited_.end(), r.nodes.begin(), r.nodes.end());
  const int nv = static_cast<int>(visited_.size());
  if (nv == 0) return;
  const int max_q = std::max(2, static_cast<int>(std::ceil(params_.max_remove_fraction * nv)));
  const int q = std::min(nv, 1 + rng_.Below(max_q));
  int op = rng_.Below(11);
  const bool swap_routes = op == 10;
  if (swap_routes) op = rng_.Below(3);  // a random removal first, then the hand-over below
  if (op < 3) {                         // random
    for (int k = 0; k < q; ++k) {
      const int pick = k + rng_.Below(nv - k);
      std::swap(visited_[k], visited_[pick]);
      removed_[visited_[k]] = 1;
    }
  } else if (op < 5) {  // a segment of one route
    std::vector<int> nonempty;
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      if (!t->routes[v].nodes.empty()) nonempty.push_back(v);
    }
    const auto& nodes = t->routes[nonempty[rng_.Below(static_cast<int>(nonempty.size()))]].nodes;
    const int k = static_cast<int>(nodes.size());
    const int len = std::min(k, q);
    const int from = rng_.Below(k - len + 1);
    for (int p = from; p < from + len; ++p) removed_[nodes[p]] = 1;
  } else if (op < 7) {  // related: the nearest visited customers of a random one
    const int seed = visited_[rng_.Below(nv)];
    std::vector<std::pair<double, int>> near;
    near.reserve(visited_.size());
    for (int i : visited_) near.emplace_back(model_.Cost(seed, i) + model_.Cost(i, seed), i);
    std::partial_sort(near.begin(), near.begin() + q, near.end());
    for (int k = 0; k < q; ++k) removed_[near[k].second] = 1;
  } else if (op < 9) {  // worst: little reward for the cost they cause, randomised rank
    std::vector<std::pair<double, int>> ratio;
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      const auto& nodes = t->routes[v].nodes;
      const int k = static_cast<int>(nodes.size());
      int prev = model_.vehicle(v).start;
      for (int p = 0; p < k; ++p) {
        const int next = p + 1 < k ? nodes[p + 1] : model_.vehicle(v).end;
        const double saving =
            model_.Cost(prev, nodes[p]) + model_.Cost(nodes[p], next) - model_.Cost(prev, next);
        ratio.emplace_back(model_.Reward(nodes[p]) / std::max(saving, 1e-9), nodes[p]);
        prev = nodes[p];
      }
    }
    std::sort(ratio.begin(), ratio.end());
    for (int k = 0; k < q; ++k) {
      const double u = rng_.Uniform();
      int pick = static_cast<int>(u * u * u * static_cast<double>(ratio.size()));
      while (removed_[ratio[pick].second]) pick = (pick + 1) % static_cast<int>(ratio.size());
      removed_[ratio[pick].second] = 1;
    }
  } else {  // a whole route
    std::vector<int> nonempty;
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      if (!t->routes[v].nodes.empty()) nonempty.push_back(v);
    }
    const int v = nonempty[rng_.Below(static_cast<int>(nonempty.size()))];
    for (int i : t->routes[v].nodes) removed_[i] = 1;
  }
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    const auto& nodes = t->routes[v].nodes;
    std::vector<int> kept;
    for (int i : nodes) {
      if (!removed_[i]) kept.push_back(i);
    }
    if (kept.size() == nodes.size()) continue;
    // Without the triangle inequality (or under a scenario constraint) a removal can make a
    // route worse; such a route keeps its nodes.
    if (!model_.Feasible(v, kept, model_.RouteCost(v, kept))) {
      for (int i : nodes) removed_[i] = 0;
      continue;
    }
    t->SetRoute(model_, v, std::move(kept));
  }
  if (swap_routes) {
    // Vehicles with different budgets: hand one route's customers to another vehicle (same
    // start and end) and its to the first, when both fit. Neutral for the objective, so the
    // descent never makes this move itself; the insertions after it may profit.
    const int m = model_.num_vehicles();
    const int a = rng_.Below(m), b = rng_.Below(m);
    const auto& va = model_.vehicle(a);
    const auto& vb = model_.vehicle(b);
    if (a != b && va.usable && vb.usable && va.start == vb.start && va.end == vb.end &&
        t->routes[a].cost <= vb.limit && t->routes[b].cost <= va.limit) {
      std::vector<int> na = t->routes[a].nodes, nb = t->routes[b].nodes;
      if (model_.RiskOk(a, nb) && model_.RiskOk(b, na)) {
        t->SetRoute(model_, a, std::move(nb));
        t->SetRoute(model_, b, std::move(na));
      }
    }
  }
}

}  // namespace waverley::solver::internal
