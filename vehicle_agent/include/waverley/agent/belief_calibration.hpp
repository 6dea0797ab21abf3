// How well the belief predicted the rest of the route: at every task boundary of a plan (its
// start, and each task done while it is followed) the belief's quantiles of the remaining
// route's energy are kept; when the vehicle is home, the energy it really spent from each
// boundary is scored against them: inside the 90 % band or not, and which tenth of the belief it
// fell in (the probability integral transform, a histogram that is flat when calibrated). A
// boundary whose route was not flown as predicted (a replan, a shortened route, a skip, an early
// return, an operator's pause) is not scored: it predicted another route.
#pragma once

#include <array>
#include <vector>

namespace waverley::agent {

struct BeliefScore {
  int boundaries = 0;         // scored
  int covered90 = 0;          // of those, inside the belief's 90 % band
  std::array<int, 10> pit{};  // of those, in each tenth of the belief
};

class BeliefCalibration {
 public:
  // The probabilities the belief is asked for: 5 %, each tenth, 95 %.
  static const std::vector<double>& probabilities();

  // A boundary at `used_j` (energy since launch) with the belief's quantiles at probabilities().
  void boundary(double used_j, std::vector<double> quantiles);
  // The route predicted so far will not be flown.
  void route_changed();
  // The boundaries still standing, scored against `used_j` at the end; none unless `home`.
  BeliefScore score(double used_j, bool home) const;

 private:
  struct Boundary {
    double used_j = 0.0;
    std::vector<double> quantiles;
  };
  std::vector<Boundary> open_;
};

}  // namespace waverley::agent
