#include "local_search.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "route_order.hpp"

namespace waverley::solver::internal {
namespace {

double Eps(double cost) { return 1e-10 * (1.0 + std::abs(cost)); }

// Top-3 cheapest insertion edges of one node into one route: removing one customer kills at
// most two edges, so one of three survives.
struct Top3 {
  double delta[3] = {kInf, kInf, kInf};
  int edge[3] = {-1, -1, -1};
  void Offer(double d, int e) {
    if (d >= delta[2]) return;
    int k = 2;
    while (k > 0 && d < delta[k - 1]) {
      delta[k] = delta[k - 1];
      edge[k] = edge[k - 1];
      --k;
    }
    delta[k] = d;
    edge[k] = e;
  }
  // Best edge other than a and b.
  int Avoiding(int a, int b, double* d) const {
    for (int k = 0; k < 3; ++k) {
      if (edge[k] >= 0 && edge[k] != a && edge[k] != b) {
        *d = delta[k];
        return edge[k];
      }
    }
    *d = kInf;
    return -1;
  }
};

std::uint64_t Signature(const Tour& t) {
  std::uint64_t h = 0;
  for (const auto& r : t.routes) h = h * 0x9E3779B97F4A7C15ULL + r.version;
  return h;
}

}  // namespace

LocalSearch::LocalSearch(const Model& model, const Deadline& deadline)
    : model_(model), deadline_(deadline) {
  const size_t m = static_cast<size_t>(model.num_vehicles());
  order_clean_.assign(m, 0);
  pair_clean_.assign(m * m, {0, 0});
  exchange_clean_.assign(m, {0, 0});
}

int LocalSearch::Node(const Tour& t, int v, int p) const {
  const auto& nodes = t.routes[v].nodes;
  if (p == 0) return model_.vehicle(v).start;
  if (p == static_cast<int>(nodes.size()) + 1) return model_.vehicle(v).end;
  return nodes[p - 1];
}

LocalSearch::Slot LocalSearch::BestSlot(const Tour& t, int v, int u) const {
  Slot best;
  if (!model_.vehicle(v).usable) return best;
  best.delta = kInf;
  const auto& nodes = t.routes[v].nodes;
  const int k = static_cast<int>(nodes.size());
  int a = model_.vehicle(v).start;
  const double* from_u = model_.Row(u);
  for (int e = 0; e <= k; ++e) {
    const int b = e < k ? nodes[e] : model_.vehicle(v).end;
    const double d = model_.Cost(a, u) + from_u[b] - model_.Cost(a, b);
    if (d < best.delta) {
      best.delta = d;
      best.edge = e;
    }
    a = b;
  }
  return best;
}

void LocalSearch::Unvisited(const Tour& t, std::vector<int>* out) const {
  out->clear();
  for (int i : model_.customers()) {
    if (t.route_of[i] < 0 && model_.Reward(i) > 0.0) out->push_back(i);
  }
}

bool LocalSearch::Insert(Tour* t, Rng* rng, double noise, const std::vector<char>* blocked) {
  Unvisited(*t, &unvisited_);
  if (blocked != nullptr) {
    std::erase_if(unvisited_, [blocked](int i) { return (*blocked)[i] != 0; });
  }
  const int m = model_.num_vehicles();
  const int nu = static_cast<int>(unvisited_.size());
  if (nu == 0) return false;
  slot_delta_.assign(static_cast<size_t>(nu) * m, kInf);
  slot_edge_.assign(static_cast<size_t>(nu) * m, -1);
  auto refresh = [&](int v) {
    for (int k = 0; k < nu; ++k) {
      if (unvisited_[k] < 0) continue;
      Slot s = BestSlot(*t, v, unvisited_[k]);
      slot_delta_[static_cast<size_t>(k) * m + v] = s.edge >= 0 ? s.delta : kInf;
      slot_edge_[static_cast<size_t>(k) * m + v] = s.edge;
    }
  };
  for (int v = 0; v < m; ++v) refresh(v);
  bool inserted = false;
  std::vector<int> candidate;
  while (!deadline_.Expired()) {
    double best_score = -1.0;
    int best_k = -1;
    int best_v = -1;
    for (int k = 0; k < nu; ++k) {
      const int u = unvisited_[k];
      if (u < 0) continue;
      for (int v = 0; v < m; ++v) {
        const double d = slot_delta_[static_cast<size_t>(k) * m + v];
        if (d == kInf || t->routes[v].cost + d > model_.vehicle(v).limit) continue;
        double score = model_.Reward(u) / std::max(d, 1e-9 * (1.0 + model_.vehicle(v).budget));
        if (rng != nullptr && noise > 0.0) {
          // noise >= 1: scores are random (a random insertion order); below, a +-noise jitter.
          score =
              noise >= 1.0 ? rng->Uniform() : score * (1.0 + noise * (2.0 * rng->Uniform() - 1.0));
        }
        if (score > best_score) {
          best_score = score;
          best_k = k;
          best_v = v;
        }
      }
    }
    if (best_k < 0) break;
    const size_t idx = static_cast<size_t>(best_k) * m + best_v;
    candidate = t->routes[best_v].nodes;
    candidate.insert(candidate.begin() + slot_edge_[idx], unvisited_[best_k]);
    if (model_.has_risk()) {
      const double c = model_.RouteCost(best_v, candidate);
      if (!Feasible(best_v, candidate, c)) {
        slot_delta_[idx] = kInf;  // not this route until it changes
        continue;
      }
    }
    t->SetRoute(model_, best_v, std::move(candidate));
    unvisited_[best_k] = -1;
    inserted = true;
    refresh(best_v);
  }
  return inserted;
}

bool LocalSearch::ImproveOrders(Tour* t) {
  bool changed = false;
  for (int v = 0; v < model_.num_vehicles(); ++v) {
    auto& r = t->routes[v];
    if (!model_.vehicle(v).usable || r.nodes.size() < 2 || order_clean_[v] == r.version) continue;
    std::vector<int> nodes = r.nodes;
    double cost = r.cost;
    if (ImproveRouteOrder(model_, v, &nodes, &cost) && cost < r.cost) {
      t->SetRoute(model_, v, std::move(nodes));
      changed = true;
    }
    order_clean_[v] = r.version;
  }
  if (changed) t->Recount();
  return changed;
}

bool LocalSearch::Exchange(Tour* t) {
  Unvisited(*t, &unvisited_);
  if (unvisited_.empty()) return false;
  bool changed = false;
  std::vector<Top3> top;
  for (int v = 0; v < model_.num_vehicles() && !deadline_.Expired(); ++v) {
    if (!model_.vehicle(v).usable) continue;
    const auto& r = t->routes[v];
    const int k = static_cast<int>(r.nodes.size());
    if (k == 0) continue;
    const std::pair<std::uint64_t, std::uint64_t> key{r.version, Signature(*t)};
    if (exchange_clean_[v] == key) continue;
    // Insertion edges of every unvisited node into route v.
    top.assign(unvisited_.size(), Top3{});
    for (size_t a = 0; a < unvisited_.size(); ++a) {
      const int u = unvisited_[a];
      if (u < 0) continue;
      for (int e = 0; e <= k; ++e) {
        const int p = Node(*t, v, e);
        const int q = Node(*t, v, e + 1);
        top[a].Offer(model_.Cost(p, u) + model_.Cost(u, q) - model_.Cost(p, q), e);
      }
    }
    const double limit = model_.vehicle(v).limit;
    double best_gain = 0.0;
    double best_cost = r.cost;
    int best_pos = -1;
    size_t best_a = 0;
    int best_edge = -1;
    for (int i = 1; i <= k; ++i) {
      const int prev = Node(*t, v, i - 1);
      const int x = Node(*t, v, i);
      const int next = Node(*t, v, i + 1);
      const double without =
          r.cost - model_.Cost(prev, x) - model_.Cost(x, next) + model_.Cost(prev, next);
      const double rx = model_.Reward(x);
      for (size_t a = 0; a < unvisited_.size(); ++a) {
        const int u = unvisited_[a];
        if (u < 0) continue;
        const double gain = model_.Reward(u) - rx;
        if (gain < -1e-12 * (1.0 + rx)) continue;
        double d = kInf;
        int e = top[a].Avoiding(i - 1, i, &d);
        // The edge prev -> next that the removal creates.
        const double dn = model_.Cost(prev, u) + model_.Cost(u, next) - model_.Cost(prev, next);
        if (dn < d) {
          d = dn;
          e = -2;
        }
        const double cost = without + d;
        if (cost > limit) continue;
        const bool better = RewardGreater(gain, best_gain) ||
                            (!RewardGreater(best_gain, gain) && cost < best_cost - Eps(best_cost));
        if (!better) continue;
        if (model_.has_risk()) {
          std::vector<int> cand = r.nodes;
          if (e == -2) {
            cand[i - 1] = u;
          } else {
            cand.erase(cand.begin() + (i - 1));
            cand.insert(cand.begin() + (e > i - 1 ? e - 1 : e), u);
          }
          if (!model_.RiskOk(v, cand)) continue;
        }
        best_gain = gain;
        best_cost = cost;
        best_pos = i;
        best_a = a;
        best_edge = e;
      }
    }
    if (best_pos < 0) {
      exchange_clean_[v] = key;
      continue;
    }
    std::vector<int> cand = r.nodes;
    const int u = unvisited_[best_a];
    if (best_edge == -2) {
      cand[best_pos - 1] = u;
    } else {
      cand.erase(cand.begin() + (best_pos - 1));
      // Edge e sat between positions e and e+1 of the old sequence; after removing position
      // best_pos (free index best_pos - 1), edges beyond it shift down by one.
      const int e = best_edge > best_pos - 1 ? best_edge - 1 : best_edge;
      cand.insert(cand.begin() + e, u);
    }
    t->SetRoute(model_, v, std::move(cand));
    unvisited_[best_a] = -1;
    changed = true;
  }
  return changed;
}

bool LocalSearch::InterRoute(Tour* t) {
  const int m = model_.num_vehicles();
  if (m < 2) return false;
  bool changed = false;
  std::vector<Top3> a_into_b, b_into_a;
  auto fill = [this, t](int v, std::vector<int>* seq) {
    seq->clear();
    seq->push_back(model_.vehicle(v).start);
    seq->insert(seq->end(), t->routes[v].nodes.begin(), t->routes[v].nodes.end());
    seq->push_back(model_.vehicle(v).end);
  };
  for (int a = 0; a < m && !deadline_.Expired(); ++a) {
    if (!model_.vehicle(a).usable) continue;
    for (int b = 0; b < m; ++b) {
      if (b == a || !model_.vehicle(b).usable) continue;
      const auto& ra = t->routes[a];
      const auto& rb = t->routes[b];
      const int ka = static_cast<int>(ra.nodes.size());
      const int kb = static_cast<int>(rb.nodes.size());
      if (ka == 0) continue;
      auto& memo = pair_clean_[static_cast<size_t>(a) * m + b];
      if (memo.first == ra.version && memo.second == rb.version) continue;
      fill(a, &seq_a_);
      fill(b, &seq_b_);
      const int* sa = seq_a_.data();
      const int* sb = seq_b_.data();
      a_into_b.assign(ka, Top3{});
      b_into_a.assign(kb, Top3{});
      for (int i = 1; i <= ka; ++i) {
        const int x = sa[i];
        const double* from_x = model_.Row(x);
        for (int e = 0; e <= kb; ++e) {
          a_into_b[i - 1].Offer(
              model_.Cost(sb[e], x) + from_x[sb[e + 1]] - model_.Cost(sb[e], sb[e + 1]), e);
        }
      }
      for (int j = 1; j <= kb; ++j) {
        const int y = sb[j];
        const double* from_y = model_.Row(y);
        for (int e = 0; e <= ka; ++e) {
          b_into_a[j - 1].Offer(
              model_.Cost(sa[e], y) + from_y[sa[e + 1]] - model_.Cost(sa[e], sa[e + 1]), e);
        }
      }
      const double la = model_.vehicle(a).limit;
      const double lb = model_.vehicle(b).limit;
      double best = -Eps(ra.cost + rb.cost);
      int bi = -1, bj = -1;  // bj = 0: relocate
      int ea = -1, eb = -1;  // edges (-2: the edge created by the removal)
      for (int i = 1; i <= ka; ++i) {
        const int pa = sa[i - 1], x = sa[i], na = sa[i + 1];
        const double rem_a = model_.Cost(pa, x) + model_.Cost(x, na) - model_.Cost(pa, na);
        // Relocate x into b.
        const double dx = a_into_b[i - 1].delta[0];
        if (rb.cost + dx <= lb && dx - rem_a < best) {
          best = dx - rem_a;
          bi = i;
          bj = 0;
          eb = a_into_b[i - 1].edge[0];
          ea = -1;
        }
        const double room_a = la - (ra.cost - rem_a);
        for (int j = 1; j <= kb; ++j) {
          const int pb = sb[j - 1], y = sb[j], nb = sb[j + 1];
          double dy = kInf;
          int ey = b_into_a[j - 1].Avoiding(i - 1, i, &dy);
          const double dyn = model_.Cost(pa, y) + model_.Cost(y, na) - model_.Cost(pa, na);
          if (dyn < dy) {
            dy = dyn;
            ey = -2;
          }
          if (dy > room_a) continue;  // y does not fit into a in place of x
          const double rem_b = model_.Cost(pb, y) + model_.Cost(y, nb) - model_.Cost(pb, nb);
          double dxb = kInf;
          int ex = a_into_b[i - 1].Avoiding(j - 1, j, &dxb);
          const double dxn = model_.Cost(pb, x) + model_.Cost(x, nb) - model_.Cost(pb, nb);
          if (dxn < dxb) {
            dxb = dxn;
            ex = -2;
          }
          const double delta = dy - rem_a + dxb - rem_b;
          if (delta < best && rb.cost - rem_b + dxb <= lb) {
            best = delta;
            bi = i;
            bj = j;
            ea = ey;
            eb = ex;
          }
        }
      }
      if (bi < 0) {
        memo = {ra.version, rb.version};
        continue;
      }
      auto place = [](std::vector<int>* nodes, int removed_pos, int edge, int node) {
        // removed_pos: 1-based position removed (0: none); edge -2: into the removal's gap.
        if (removed_pos > 0 && edge == -2) {
          (*nodes)[removed_pos - 1] = node;
          return;
        }
        if (removed_pos > 0) {
          nodes->erase(nodes->begin() + (removed_pos - 1));
          if (edge > removed_pos - 1) --edge;
        }
        nodes->insert(nodes->begin() + edge, node);
      };
      std::vector<int> na_nodes = ra.nodes;
      std::vector<int> nb_nodes = rb.nodes;
      const int x = ra.nodes[bi - 1];
      if (bj == 0) {
        na_nodes.erase(na_nodes.begin() + (bi - 1));
        place(&nb_nodes, 0, eb, x);
      } else {
        const int y = rb.nodes[bj - 1];
        place(&na_nodes, bi, ea, y);
        place(&nb_nodes, bj, eb, x);
      }
      if (model_.has_risk()) {
        const double ca = model_.RouteCost(a, na_nodes);
        const double cb = model_.RouteCost(b, nb_nodes);
        if (!Feasible(a, na_nodes, ca) || !Feasible(b, nb_nodes, cb)) {
          memo = {ra.version, rb.version};
          continue;
        }
      }
      t->SetRoute(model_, a, std::move(na_nodes));
      t->SetRoute(model_, b, std::move(nb_nodes));
      changed = true;
    }
  }
  return changed;
}

bool LocalSearch::InsertWithReorder(Tour* t) {
  Unvisited(*t, &unvisited_);
  std::stable_sort(unvisited_.begin(), unvisited_.end(),
                   [this](int a, int b) { return model_.Reward(a) > model_.Reward(b); });
  int attempts = 0;
  for (int u : unvisited_) {
    for (int v = 0; v < model_.num_vehicles(); ++v) {
      const auto& mv = model_.vehicle(v);
      const Slot s = BestSlot(*t, v, u);
      if (s.edge < 0) continue;
      const double over = t->routes[v].cost + s.delta - mv.limit;
      if (over <= 0.0 || over > 0.05 * mv.budget) continue;
      if (++attempts > 8 || deadline_.Expired()) return false;
      std::vector<int> nodes = t->routes[v].nodes;
      nodes.insert(nodes.begin() + s.edge, u);
      double cost = t->routes[v].cost + s.delta;
      ImproveRouteOrder(model_, v, &nodes, &cost);
      if (cost <= mv.limit && model_.RiskOk(v, nodes)) {
        t->SetRoute(model_, v, std::move(nodes));
        return true;
      }
    }
  }
  return false;
}

void LocalSearch::Optimize(Tour* t) {
  // Each pass strictly improves (reward, -cost); the cap only guards against rounding loops.
  for (int pass = 0; pass < 10000 && !deadline_.Expired(); ++pass) {
    bool improved = ImproveOrders(t);
    improved |= Insert(t, nullptr, 0.0, nullptr);
    improved |= Exchange(t);
    improved |= InterRoute(t);
    if (!improved) improved = InsertWithReorder(t);
    if (!improved) break;
  }
}

}  // namespace waverley::solver::internal
