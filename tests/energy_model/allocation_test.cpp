// Thrust allocation for both presets in both configurations, checked against a reference built
// here from the vessel file alone: the configuration matrix from VESSELS.md's column formula and
// the global optimum of Fossen's QP by exhaustive active-set enumeration.
#include "test_support.hpp"
#include "waverley/energy_model/thruster_set.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace waverley::energy {
namespace {

struct Reference {
  Eigen::MatrixXd T, W, Q;
  Eigen::VectorXd lo, hi;

  Reference(const protocol::Vessel& v, AllocationMode mode) {
    const auto& c = mode == AllocationMode::kAutopilot ? v.autopilot : v.dynamic_positioning;
    const int n = static_cast<int>(v.thrusters.size());
    T.resize(3, n);
    W = Eigen::MatrixXd::Zero(n, n);
    lo.resize(n);
    hi.resize(n);
    for (int i = 0; i < n; ++i) {
      const double a = c.azimuth_rad[i];
      const auto& t = v.thrusters[i];
      T.col(i) << std::cos(a), std::sin(a), t.x_m * std::sin(a) - t.y_m * std::cos(a);
      W(i, i) = c.thrust_weight[i];
      lo(i) = t.f_min_n;
      hi(i) = t.f_max_n;
    }
    Q = Eigen::Vector3d(c.slack_weight[0], c.slack_weight[1], c.slack_weight[2]).asDiagonal();
  }
  // f'Wf + s'Qs with s = T f - tau.
  double objective(const Eigen::VectorXd& f, const Eigen::Vector3d& tau) const {
    const Eigen::Vector3d s = T * f - tau;
    return f.dot(W * f) + s.dot(Q * s);
  }
  test::BruteForceResult optimum(const Eigen::Vector3d& tau) const {
    // Same problem as 0.5 f'Hf + g'f with H = 2(W + T'QT), g = -2 T'Q tau (plus a constant).
    const Eigen::MatrixXd H = 2.0 * (W + T.transpose() * Q * T);
    const Eigen::VectorXd g = -2.0 * T.transpose() * Q * tau;
    test::BruteForceResult r = test::brute_force_box_qp(H, g, lo, hi);
    r.objective = objective(r.x, tau);
    return r;
  }
  Eigen::VectorXd random_thrust(std::mt19937_64& rng, double fraction) const {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Eigen::VectorXd f(lo.size());
    for (int i = 0; i < f.size(); ++i) {
      f(i) = fraction * (lo(i) + u(rng) * (hi(i) - lo(i)));
    }
    return f;
  }
};

struct Case {
  std::string vessel;
  AllocationMode mode;
};

class Allocation : public ::testing::TestWithParam<Case> {
 protected:
  Allocation()
      : vessel_(test::load_preset(GetParam().vessel)),
        set_(vessel_, GetParam().mode),
        ref_(vessel_, GetParam().mode) {}
  protocol::Vessel vessel_;
  ThrusterSet set_;
  Reference ref_;
};

TEST_P(Allocation, ConfigurationMatrixFollowsTheColumnFormula) {
  EXPECT_LT((set_.configuration() - ref_.T).cwiseAbs().maxCoeff(), 1e-15);
}

// tau produced by thrusts strictly inside the limits is attainable: the allocation must reproduce
// it (the PID integrators on the vessel remove any steady error), within the limits, unsaturated,
// and be the unique exact solution. Against the finite-Q QP optimum (the brute-force reference)
// its cost can only be higher, and only by the slack the QP would have traded: up to ~1 % for the
// ASV, whose aft thrusters have a 0.15 m yaw lever, and where the plain QP misses by > 1e-3.
TEST_P(Allocation, ReproducesFeasibleTau) {
  std::mt19937_64 rng(11);
  double worst_plain_residual = 0.0;
  for (int trial = 0; trial < 300; ++trial) {
    const Eigen::VectorXd f_true = ref_.random_thrust(rng, 0.95);
    const Eigen::Vector3d tau = ref_.T * f_true;
    const AllocationResult a = set_.allocate(tau);
    const Eigen::VectorXd f = a.thrust_n;
    EXPECT_LT((ref_.T * f - tau).norm(), 1e-6) << "trial " << trial;
    // Both presets have as many independent force directions as thrusters: f_true is the only
    // exact solution.
    EXPECT_LT((f - f_true).cwiseAbs().maxCoeff(), 1e-6);
    const Eigen::VectorXd plain = set_.qp_thrust(tau);
    worst_plain_residual = std::max(worst_plain_residual, (ref_.T * plain - tau).norm());
    EXPECT_LT((a.tau_achieved - tau).norm(), 1e-6);
    for (int i = 0; i < f.size(); ++i) {
      EXPECT_GE(f(i), ref_.lo(i));
      EXPECT_LE(f(i), ref_.hi(i));
    }
    EXPECT_FALSE(a.saturated);
    const test::BruteForceResult best = ref_.optimum(tau);
    const double mine = ref_.objective(f, tau);
    EXPECT_GE(mine, best.objective * (1.0 - 1e-12)) << "beat the global optimum: reference broken";
    EXPECT_LE(mine, best.objective * 1.02 + 1e-9) << "trial " << trial;
  }
  EXPECT_GT(worst_plain_residual, 1e-6) << "the finite-Q QP alone would not track tau";
}

// The plain finite-Q QP is the global optimum of Fossen's problem for any tau.
TEST_P(Allocation, QpMatchesBruteForceOnRandomTau) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int saturated = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double scale = trial % 2 == 0 ? 0.5 : 2.5;  // half inside, half far outside the limits
    const Eigen::Vector3d tau(scale * 150.0 * u(rng), scale * 40.0 * u(rng), scale * 30.0 * u(rng));
    int iterations = 0;
    const Eigen::VectorXd f = set_.qp_thrust(tau, &iterations);
    const test::BruteForceResult best = ref_.optimum(tau);
    EXPECT_NEAR(ref_.objective(f, tau), best.objective, 1e-9 * (1.0 + best.objective))
        << "trial " << trial;
    EXPECT_LT((f - best.x).cwiseAbs().maxCoeff(), 1e-6);
    saturated += iterations > 0;
  }
  EXPECT_GT(saturated, 100);
}

// Demands beyond the thrusters: limits hold, the result is flagged, and the shortfall is shared
// exactly as Fossen's QP shares it.
TEST_P(Allocation, SaturatedDemandsAreFlaggedAndOptimal) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d tau = ref_.T * ref_.random_thrust(rng, 1.0) * 3.0;
    const Eigen::VectorXd exact = ref_.T.completeOrthogonalDecomposition().solve(tau);
    const bool out = (exact.array() < ref_.lo.array() - 1e-9).any() ||
                     (exact.array() > ref_.hi.array() + 1e-9).any();
    if (!out) continue;
    const AllocationResult a = set_.allocate(tau);
    EXPECT_TRUE(a.saturated) << "trial " << trial;
    const Eigen::VectorXd f = a.thrust_n;
    for (int i = 0; i < f.size(); ++i) {
      EXPECT_GE(f(i), ref_.lo(i));
      EXPECT_LE(f(i), ref_.hi(i));
    }
    const test::BruteForceResult best = ref_.optimum(tau);
    EXPECT_NEAR(ref_.objective(f, tau), best.objective, 1e-9 * (1.0 + best.objective));
  }
}

TEST_P(Allocation, DutyCyclesFollowTheCommandMap) {
  std::mt19937_64 rng(14);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d tau(120.0 * u(rng), 30.0 * u(rng), 20.0 * u(rng));
    const AllocationResult a = set_.allocate(tau);
    for (int i = 0; i < set_.size(); ++i) {
      const double f = a.thrust_n(i), d = a.duty(i);
      const protocol::CommandMap& map = vessel_.thrusters[i].command;
      ASSERT_GE(d, -1.0);
      ASSERT_LE(d, 1.0);
      if (d != 0.0) {
        EXPECT_EQ(d > 0.0, f > 0.0) << "duty sign must follow the thrust";
      }
      double command = 0.0;
      if (map.law == protocol::CommandLaw::kLinear) {
        command = map.k1 * std::abs(f) + map.k0;
      } else {
        command = std::sqrt(std::abs(f) / (f > 0.0 ? map.k1 : map.k1_reverse));
      }
      const double expected =
          f == 0.0 || command < map.dead_band
              ? 0.0
              : std::clamp(std::copysign(command / map.full_scale, f), -1.0, 1.0);
      EXPECT_NEAR(d, expected, 1e-12);
    }
  }
}

TEST(AllocationPresets, DutyCycleSpotValues) {
  const protocol::Vessel asv = test::load_preset("waverley-asv");
  const ThrusterSet set(asv, AllocationMode::kAutopilot);
  // Port thruster: pwm = 2.444 * 20 + 40 = 88.88 of 255.
  EXPECT_NEAR(set.duty_cycle(1, 20.0), 88.88 / 255.0, 1e-12);
  EXPECT_NEAR(set.duty_cycle(1, -20.0), -88.88 / 255.0, 1e-12);
  // Bow: 16 * 0.5 + 40 = 48 < dead band 50 -> off.
  EXPECT_EQ(set.duty_cycle(0, 0.5), 0.0);
  const protocol::Vessel otter = test::load_preset("otter");
  const ThrusterSet otter_set(otter, AllocationMode::kAutopilot);
  // Full forward thrust is n_max = 103.9 rad/s: duty 1. Full reverse (66.7 N) needs only
  // sqrt(66.7 / 0.006445) = 101.7 rad/s, as in Fossen's otter.py (n_min = -101.7).
  EXPECT_NEAR(otter_set.duty_cycle(0, 119.7), 1.0, 1e-3);
  EXPECT_NEAR(otter_set.duty_cycle(0, -66.7), -std::sqrt(66.7 / 0.006445) / 103.9, 1e-12);
}

TEST(AllocationPresets, OtterCannotMakeSwayButTracksSurgeAndYaw) {
  const protocol::Vessel otter = test::load_preset("otter");
  const ThrusterSet set(otter, AllocationMode::kAutopilot);
  const AllocationResult a = set.allocate(Eigen::Vector3d(50.0, 10.0, 5.0));
  EXPECT_NEAR(a.tau_achieved(0), 50.0, 1e-9);
  EXPECT_NEAR(a.tau_achieved(1), 0.0, 1e-12);
  EXPECT_NEAR(a.tau_achieved(2), 5.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Presets, Allocation,
    ::testing::Values(Case{"waverley-asv", AllocationMode::kAutopilot},
                      Case{"waverley-asv", AllocationMode::kDynamicPositioning},
                      Case{"otter", AllocationMode::kAutopilot},
                      Case{"otter", AllocationMode::kDynamicPositioning}),
    [](const ::testing::TestParamInfo<Case>& param) {
      std::string name = param.param.vessel +
                         (param.param.mode == AllocationMode::kAutopilot ? "_autopilot" : "_dp");
      std::replace(name.begin(), name.end(), '-', '_');
      return name;
    });

}  // namespace
}  // namespace waverley::energy
