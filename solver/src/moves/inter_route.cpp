#include "inter_route.hpp"

#include "../objective.hpp"
#include "relocate.hpp"

namespace waverley::solver::internal {

InterRouteMove::InterRouteMove(const Model& model)
    : model_(model),
      clean_(static_cast<std::size_t>(model.num_vehicles()) * model.num_vehicles(), {0, 0}) {}

void InterRouteMove::Sequence(const Tour& t, int v, std::vector<int>* seq) const {
  seq->clear();
  seq->push_back(model_.vehicle(v).start);
  seq->insert(seq->end(), t.routes[v].nodes.begin(), t.routes[v].nodes.end());
  seq->push_back(model_.vehicle(v).end);
}

void InterRouteMove::PriceInsertions() {
  const auto price = [this](const std::vector<int>& from, const std::vector<int>& into,
                            std::vector<CheapestEdges>* edges) {
    const int k_from = static_cast<int>(from.size()) - 2;
    const int k_into = static_cast<int>(into.size()) - 2;
    edges->assign(static_cast<std::size_t>(k_from), CheapestEdges{});
    for (int i = 1; i <= k_from; ++i) {
      for (int e = 0; e <= k_into; ++e) {
        (*edges)[i - 1].Offer(model_.Detour(into[e], from[i], into[e + 1]), e);
      }
    }
  };
  price(seq_a_, seq_b_, &a_into_b_);
  price(seq_b_, seq_a_, &b_into_a_);
}

std::optional<InterRouteMove::Candidate> InterRouteMove::Best(const Tour& t, int a, int b) const {
  const auto& ra = t.routes[a];
  const auto& rb = t.routes[b];
  const int ka = static_cast<int>(ra.nodes.size());
  const int kb = static_cast<int>(rb.nodes.size());
  const int* sa = seq_a_.data();
  const int* sb = seq_b_.data();
  const double la = model_.vehicle(a).limit;
  const double lb = model_.vehicle(b).limit;
  Candidate best;
  best.delta = -MoveSlack(ra.cost + rb.cost);
  for (int i = 1; i <= ka; ++i) {
    const int x = sa[i];
    const double rem_a = model_.Detour(sa[i - 1], x, sa[i + 1]);
    if (const auto move = RelocationOf(a_into_b_[i - 1], rem_a, rb.cost, lb);
        move && move->delta < best.delta) {
      best = {move->delta, i, 0, Swap{move->delta, Placement{}, move->to_b}};
    }
    const double room_a = la - (ra.cost - rem_a);
    for (int j = 1; j <= kb; ++j) {
      const int y = sb[j];
      const Placement y_in_a =
          PlaceAfterRemoval(b_into_a_[j - 1], i, model_.Detour(sa[i - 1], y, sa[i + 1]));
      if (y_in_a.delta > room_a) continue;  // y does not fit into a in place of x
      const double rem_b = model_.Detour(sb[j - 1], y, sb[j + 1]);
      const Placement x_in_b =
          PlaceAfterRemoval(a_into_b_[i - 1], j, model_.Detour(sb[j - 1], x, sb[j + 1]));
      const auto swap = SwapOf({rem_a, y_in_a}, {rem_b, x_in_b}, rb.cost, lb);
      if (swap && swap->delta < best.delta) best = {swap->delta, i, j, *swap};
    }
  }
  if (best.i < 0) return std::nullopt;
  return best;
}

bool InterRouteMove::Apply(Tour* t, int a, int b, const Candidate& c) const {
  std::vector<int> na_nodes = t->routes[a].nodes;
  std::vector<int> nb_nodes = t->routes[b].nodes;
  if (c.j == 0) {
    ApplyRelocation(&na_nodes, &nb_nodes, c.i, c.placements.x_in_b);
  } else {
    ApplySwap(&na_nodes, c.i, &nb_nodes, c.j, c.placements);
  }
  if (model_.has_risk()) {
    const double ca = model_.RouteCost(a, na_nodes);
    const double cb = model_.RouteCost(b, nb_nodes);
    if (!model_.Feasible(a, na_nodes, ca) || !model_.Feasible(b, nb_nodes, cb)) return false;
  }
  t->SetRoute(model_, a, std::move(na_nodes));
  t->SetRoute(model_, b, std::move(nb_nodes));
  return true;
}

bool InterRouteMove::Run(Tour* t, const Deadline& deadline) {
  const int m = model_.num_vehicles();
  if (m < 2) return false;
  bool changed = false;
  for (int a = 0; a < m && !deadline.Expired(); ++a) {
    if (!model_.vehicle(a).usable) continue;
    for (int b = 0; b < m; ++b) {
      if (b == a || !model_.vehicle(b).usable) continue;
      const auto& ra = t->routes[a];
      const auto& rb = t->routes[b];
      if (ra.nodes.empty()) continue;
      auto& memo = clean_[static_cast<std::size_t>(a) * m + b];
      if (memo.first == ra.version && memo.second == rb.version) continue;
      Sequence(*t, a, &seq_a_);
      Sequence(*t, b, &seq_b_);
      PriceInsertions();
      const std::optional<Candidate> best = Best(*t, a, b);
      if (!best || !Apply(t, a, b, *best)) {
        memo = {ra.version, rb.version};
        continue;
      }
      changed = true;
    }
  }
  return changed;
}

}  // namespace waverley::solver::internal
