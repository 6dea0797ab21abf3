// Shared helpers for the energy-model tests: the shipped vessel presets read from
// examples/vessels (the files operators get, not a copy) and a brute-force box-QP reference.
#pragma once

#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/vessel.hpp"

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace waverley::test {

inline protocol::Vessel load_preset(const std::string& name) {
  const std::string path = std::string(WAVERLEY_SOURCE_DIR) + "/examples/vessels/" + name + ".json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path);
  return protocol::parse_vessel(nlohmann::json::parse(in), path);
}

inline const std::vector<std::string>& preset_names() {
  static const std::vector<std::string> names{"waverley-asv", "otter"};
  return names;
}

// Test-name generator for suites parameterised by preset name ("waverley-asv" -> waverley_asv).
inline std::string preset_test_name(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  for (char& c : name) {
    if (c == '-') c = '_';
  }
  return name;
}

struct BruteForceResult {
  Eigen::VectorXd x;
  double objective = std::numeric_limits<double>::infinity();
};

// Global minimum of 0.5 x'Hx + g'x over lo <= x <= hi by enumerating all 3^n assignments of each
// variable to {free, at lower, at upper}: for each, solve the equality-constrained problem on the
// free variables and keep the best candidate that lies in the box. Exhaustive, so it does not
// share any logic (or bug) with an active-set method.
inline BruteForceResult brute_force_box_qp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                                           const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(g.size());
  int combos = 1;
  for (int i = 0; i < n; ++i) combos *= 3;
  BruteForceResult best;
  for (int c = 0; c < combos; ++c) {
    std::vector<int> state(n);
    int code = c;
    for (int i = 0; i < n; ++i, code /= 3) state[i] = code % 3;  // 0 free, 1 lower, 2 upper
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (state[i] == 0) free.push_back(i);
      if (state[i] == 1) x(i) = lo(i);
      if (state[i] == 2) x(i) = hi(i);
    }
    const int m = static_cast<int>(free.size());
    if (m > 0) {
      Eigen::MatrixXd hff(m, m);
      Eigen::VectorXd rhs(m);
      for (int r = 0; r < m; ++r) {
        rhs(r) = -g(free[r]);
        for (int j = 0; j < n; ++j) {
          if (state[j] != 0) rhs(r) -= H(free[r], j) * x(j);
        }
        for (int k = 0; k < m; ++k) hff(r, k) = H(free[r], free[k]);
      }
      const Eigen::VectorXd y = hff.ldlt().solve(rhs);
      bool inside = true;
      for (int r = 0; r < m; ++r) {
        const double tol = 1e-12 * (1.0 + std::abs(lo(free[r])) + std::abs(hi(free[r])));
        if (y(r) < lo(free[r]) - tol || y(r) > hi(free[r]) + tol) inside = false;
        x(free[r]) = y(r);
      }
      if (!inside) continue;
    }
    const double objective = 0.5 * x.dot(H * x) + g.dot(x);
    if (objective < best.objective) {
      best.objective = objective;
      best.x = x;
    }
  }
  return best;
}

}  // namespace waverley::test
