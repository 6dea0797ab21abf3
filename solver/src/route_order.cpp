#include "route_order.hpp"

#include "objective.hpp"

#include <algorithm>
#include <cmath>

namespace waverley::solver::internal {
namespace {

// The classic or-opt neighbourhood (Or, 1976): segments of one to three consecutive customers.
constexpr int kMaxOrOptSegment = 3;
// Each round strictly lowers the cost, so the sweeps end on their own; the cap only guards
// against a cycle on rounding noise.
constexpr int kMaxRounds = 100;

struct Sequence {
  std::vector<int> seq;     // start, nodes..., end
  std::vector<double> fwd;  // fwd[p] = cost of seq[0..p] walked forward
  std::vector<double> bwd;  // bwd[p] = cost of seq[0..p] walked backward (legs reversed)

  void Build(const Model& m, int start, const std::vector<int>& nodes, int end) {
    seq.clear();
    seq.push_back(start);
    seq.insert(seq.end(), nodes.begin(), nodes.end());
    seq.push_back(end);
    fwd.assign(seq.size(), 0.0);
    bwd.assign(seq.size(), 0.0);
    for (size_t p = 1; p < seq.size(); ++p) {
      fwd[p] = fwd[p - 1] + m.Cost(seq[p - 1], seq[p]);
      bwd[p] = bwd[p - 1] + m.Cost(seq[p], seq[p - 1]);
    }
  }
};

// Applies the candidate order when the risk constraint (if any) accepts it.
bool Accept(const Model& m, int v, std::vector<int> candidate, std::vector<int>* nodes,
            double* cost) {
  if (m.has_risk() && !m.RiskOk(v, candidate)) return false;
  *nodes = std::move(candidate);
  *cost = m.RouteCost(v, *nodes);
  return true;
}

// One sweep of 2-opt moves; an applied move is followed by a rebuild and the sweep goes on from
// the same position (no restart from the beginning).
bool TwoOpt(const Model& m, int v, Sequence* s, std::vector<int>* nodes, double* cost) {
  bool changed = false;
  const auto& mv = m.vehicle(v);
  for (int i = 1; i < static_cast<int>(s->seq.size()) - 2; ++i) {
    const auto& q = s->seq;
    const int last = static_cast<int>(q.size()) - 2;
    const double eps = MoveSlack(*cost);
    const double in_old = m.Cost(q[i - 1], q[i]);
    for (int j = i + 1; j <= last; ++j) {
      const double old_cost = in_old + (s->fwd[j] - s->fwd[i]) + m.Cost(q[j], q[j + 1]);
      const double new_cost =
          m.Cost(q[i - 1], q[j]) + (s->bwd[j] - s->bwd[i]) + m.Cost(q[i], q[j + 1]);
      if (new_cost < old_cost - eps) {
        std::vector<int> cand(q.begin() + 1, q.end() - 1);
        std::reverse(cand.begin() + (i - 1), cand.begin() + j);
        if (Accept(m, v, std::move(cand), nodes, cost)) {
          s->Build(m, mv.start, *nodes, mv.end);
          changed = true;
          break;  // q changed: rescan this i
        }
      }
    }
  }
  return changed;
}

bool OrOpt(const Model& m, int v, Sequence* s, std::vector<int>* nodes, double* cost) {
  bool changed = false;
  const auto& mv = m.vehicle(v);
  for (int len = 1; len <= kMaxOrOptSegment; ++len) {
    for (int i = 1; i + len - 1 <= static_cast<int>(s->seq.size()) - 2; ++i) {
      const auto& q = s->seq;
      const int last = static_cast<int>(q.size()) - 2;
      const double eps = MoveSlack(*cost);
      const int k = i + len - 1;  // last position of the segment
      const int first_node = q[i];
      const int last_node = q[k];
      const double seg = s->fwd[k] - s->fwd[i];
      const double seg_rev = s->bwd[k] - s->bwd[i];
      const double removal =
          m.Cost(q[i - 1], first_node) + m.Cost(last_node, q[k + 1]) - m.Cost(q[i - 1], q[k + 1]);
      for (int p = 0; p <= last; ++p) {
        if (p >= i - 1 && p <= k) continue;  // edge (p, p+1) touches the segment
        const double base = m.Cost(q[p], q[p + 1]);
        const double forward = m.Cost(q[p], first_node) + m.Cost(last_node, q[p + 1]) - base;
        if (len == 1 && forward - removal >= -eps) continue;
        const double reverse =
            len > 1 ? m.Cost(q[p], last_node) + m.Cost(first_node, q[p + 1]) - base + seg_rev - seg
                    : forward;
        const bool rev = reverse < forward;
        if (std::min(forward, reverse) - removal < -eps) {
          std::vector<int> cand;
          cand.reserve(q.size());
          std::vector<int> seg_nodes;
          for (int u = 0; u < len; ++u) seg_nodes.push_back(rev ? q[k - u] : q[i + u]);
          if (p == 0) cand.insert(cand.end(), seg_nodes.begin(), seg_nodes.end());
          for (int t = 1; t <= last; ++t) {
            if (t >= i && t <= k) continue;
            cand.push_back(q[t]);
            if (t == p) cand.insert(cand.end(), seg_nodes.begin(), seg_nodes.end());
          }
          if (Accept(m, v, std::move(cand), nodes, cost)) {
            s->Build(m, mv.start, *nodes, mv.end);
            changed = true;
            break;  // q changed: go on with the next segment start
          }
        }
      }
    }
  }
  return changed;
}

}  // namespace

bool ImproveRouteOrder(const Model& model, int v, std::vector<int>* nodes, double* cost) {
  if (nodes->size() < 2) return false;
  const auto& mv = model.vehicle(v);
  Sequence s;
  s.Build(model, mv.start, *nodes, mv.end);
  bool changed = false;
  // Sweeps until neither move helps; bounded so that rounding cannot make it cycle.
  for (int round = 0; round < kMaxRounds; ++round) {
    const bool two = TwoOpt(model, v, &s, nodes, cost);
    const bool orx = OrOpt(model, v, &s, nodes, cost);
    if (!two && !orx) break;
    changed = true;
  }
  return changed;
}

}  // namespace waverley::solver::internal
