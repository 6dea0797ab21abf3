// The best distinct solutions met so far, best first. Threads restart from them (path back to
// good regions after a long walk) and the pools of all threads are merged at every meeting.
#pragma once

#include <vector>

#include "tour.hpp"

namespace waverley::solver::internal {

// Restarts draw uniformly from the pool, so a small pool keeps them near the best solutions
// found (docs/solver.md: 10 best distinct solutions).
inline constexpr int kElitePoolSize = 10;

class ElitePool {
 public:
  explicit ElitePool(int capacity = kElitePoolSize) : capacity_(capacity) {}

  // Keeps t when it is not a duplicate (same visited set and reward) and beats the worst kept.
  bool Offer(const Tour& t) {
    const std::uint64_t f = t.Fingerprint();
    for (const auto& e : tours_) {
      if (e.Fingerprint() == f && RewardEqual(e.reward, t.reward)) {
        if (t.BetterThan(e)) break;  // same set, cheaper order: replace below
        return false;
      }
    }
    std::erase_if(tours_, [&](const Tour& e) { return e.Fingerprint() == f && t.BetterThan(e); });
    if (static_cast<int>(tours_.size()) >= capacity_ && !t.BetterThan(tours_.back())) return false;
    auto at = tours_.begin();
    while (at != tours_.end() && !t.BetterThan(*at)) ++at;
    tours_.insert(at, t);
    if (static_cast<int>(tours_.size()) > capacity_) tours_.pop_back();
    return true;
  }
  const std::vector<Tour>& tours() const { return tours_; }
  bool empty() const { return tours_.empty(); }

 private:
  int capacity_;
  std::vector<Tour> tours_;
};

}  // namespace waverley::solver::internal
