// 3-DOF manoeuvring model: steady-state force balance, RK4 against the steady speed, mirror
// symmetry, the mass matrix, the Coriolis term doing no work, and angle wrapping.
#include "waverley/energy_model/dynamics.hpp"
#include "test_support.hpp"
#include "waverley/energy_model/scenario.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <numbers>
#include <random>

namespace waverley::energy {
namespace {

class Dynamics : public ::testing::TestWithParam<std::string> {
 protected:
  Dynamics() : vessel_(test::load_preset(GetParam())), hull_(HullModel::from(vessel_.hull)) {}
  // Steady surge resistance from the hull file: -(X_u U + X_|u|u |U| U) (SNAME derivatives < 0).
  double resistance(double u) const {
    return -(vessel_.hull.x_u * u + vessel_.hull.x_uu * std::abs(u) * u);
  }
  protocol::Vessel vessel_;
  HullModel hull_;
};

TEST_P(Dynamics, SteadySurgeForceEqualsDamping) {
  for (double u : {-0.6, 0.05, 0.3, 0.7, 1.2, 2.0}) {
    for (double psi : {0.0, 1.0, -2.5}) {
      const Vector3 tau =
          required_force(hull_, {u, 0.0, 0.0}, Vector3::Zero(), psi, 0.0, 0.0, Vector3::Zero());
      EXPECT_NEAR(tau[0], resistance(u), 1e-12 * (1.0 + std::abs(resistance(u))));
      EXPECT_EQ(tau[1], 0.0);
      EXPECT_EQ(tau[2], 0.0);
    }
  }
  EXPECT_GT(resistance(0.7), 0.0);
}

TEST_P(Dynamics, Rk4UnderConstantThrustSettlesAtTheSteadySpeed) {
  const double target = vessel_.control.cruise_speed_mps;
  const Vector3 tau(resistance(target), 0.0, 0.0);
  const Eigen::Matrix3d minv = hull_.mass_matrix().inverse();
  VesselState s;
  double previous = 0.0;
  const double dt = 0.05;
  for (int k = 0; k < 4000; ++k) {  // 200 s: many surge time constants (M11 / |X_u| ~ 5 s)
    s = rk4_step(hull_, minv, s, tau, Vector3::Zero(), 0.0, 0.0, dt);
    ASSERT_GE(s.nu[0], previous - 1e-12) << "surge speed must rise monotonically from rest";
    previous = s.nu[0];
  }
  EXPECT_NEAR(s.nu[0], target, 1e-9);
  EXPECT_NEAR(s.nu[1], 0.0, 1e-12);
  EXPECT_NEAR(s.nu[2], 0.0, 1e-12);
  EXPECT_NEAR(s.eta[1], 0.0, 1e-9);  // heading east the whole way
}

// Fourth order: halving the step divides the error of a turning manoeuvre by about 16. The run
// starts under way so that no velocity passes through zero, where the |v|v damping terms are not
// smooth enough for the asymptotic rate.
TEST_P(Dynamics, Rk4IsFourthOrder) {
  const Eigen::Matrix3d minv = hull_.mass_matrix().inverse();
  const Vector3 tau(0.6 * resistance(1.0), 0.2 * resistance(1.0), 0.05 * resistance(1.0));
  auto run = [&](double dt) {
    VesselState s;
    s.nu = {0.8, 0.15, 0.1};
    const int steps = static_cast<int>(std::lround(8.0 / dt));
    for (int k = 0; k < steps; ++k)
      s = rk4_step(hull_, minv, s, tau, Vector3::Zero(), 0.1, 0.05, dt);
    return s;
  };
  const VesselState truth = run(0.0025);
  const double e1 = (run(0.2).nu - truth.nu).norm() + (run(0.2).eta - truth.eta).norm();
  const double e2 = (run(0.1).nu - truth.nu).norm() + (run(0.1).eta - truth.eta).norm();
  EXPECT_GT(e1 / e2, 10.0);
  EXPECT_LT(e1 / e2, 24.0);
}

// rk4_step takes the stages' headings from the step's first by angle addition: the classical
// scheme built from state_derivative (its own cos and sin at every stage) must give the same
// state, at a slow turn and at one fast enough to leave the series (0.05 rad per step).
TEST_P(Dynamics, Rk4MatchesTheClassicalSchemeOnStateDerivative) {
  const Eigen::Matrix3d minv = hull_.mass_matrix().inverse();
  const Vector3 tau(0.6 * resistance(1.0), 0.2 * resistance(1.0), 0.05 * resistance(1.0));
  const Vector3 wind(0.3, -0.2, 0.05);
  for (const double r : {0.1, 4.0}) {
    for (const double dt : {1.0 / 120.0, 0.05}) {
      VesselState s0;
      s0.eta = {1.0, 2.0, 3.1};  // steps across the +-pi seam
      s0.nu = {0.8, 0.15, r};
      const auto f = [&](const VesselState& s) {
        return state_derivative(hull_, minv, s, tau, wind, 0.1, -0.05);
      };
      const auto advance = [](const VesselState& s, const StateDerivative& d, double h) {
        return VesselState{s.eta + h * d.eta_dot, s.nu + h * d.nu_dot};
      };
      const StateDerivative k1 = f(s0), k2 = f(advance(s0, k1, 0.5 * dt)),
                            k3 = f(advance(s0, k2, 0.5 * dt)), k4 = f(advance(s0, k3, dt));
      VesselState expected;
      expected.eta =
          s0.eta + dt / 6.0 * (k1.eta_dot + 2.0 * k2.eta_dot + 2.0 * k3.eta_dot + k4.eta_dot);
      expected.nu = s0.nu + dt / 6.0 * (k1.nu_dot + 2.0 * k2.nu_dot + 2.0 * k3.nu_dot + k4.nu_dot);
      expected.eta[2] = wrap_angle(expected.eta[2]);
      const VesselState got = rk4_step(hull_, minv, s0, tau, wind, 0.1, -0.05, dt);
      EXPECT_LT((got.eta - expected.eta).cwiseAbs().maxCoeff(), 1e-14) << r << " " << dt;
      EXPECT_LT((got.nu - expected.nu).cwiseAbs().maxCoeff(), 1e-14) << r << " " << dt;
    }
  }
}

// Port/starboard symmetric hull: mirroring sway and yaw inputs mirrors the motion.
TEST_P(Dynamics, MirrorSymmetricInSwayAndYaw) {
  const Eigen::Matrix3d minv = hull_.mass_matrix().inverse();
  const Vector3 tau(30.0, 8.0, 3.0), mirrored(30.0, -8.0, -3.0);
  VesselState a, b;
  for (int k = 0; k < 400; ++k) {
    a = rk4_step(hull_, minv, a, tau, Vector3::Zero(), 0.0, 0.0, 0.05);
    b = rk4_step(hull_, minv, b, mirrored, Vector3::Zero(), 0.0, 0.0, 0.05);
  }
  EXPECT_GT(std::abs(a.nu[2]), 1e-3) << "the manoeuvre should turn";
  EXPECT_NEAR(a.nu[0], b.nu[0], 1e-9);
  EXPECT_NEAR(a.nu[1], -b.nu[1], 1e-9);
  EXPECT_NEAR(a.nu[2], -b.nu[2], 1e-9);
  EXPECT_NEAR(a.eta[0], b.eta[0], 1e-9);
  EXPECT_NEAR(a.eta[1], -b.eta[1], 1e-9);
  EXPECT_NEAR(a.eta[2], -b.eta[2], 1e-9);
  // Inverse dynamics have the same symmetry.
  const Vector3 f =
      required_force(hull_, {0.5, 0.1, 0.2}, {0.1, -0.05, 0.02}, 0.3, 0.0, 0.0, Vector3::Zero());
  const Vector3 g =
      required_force(hull_, {0.5, -0.1, -0.2}, {0.1, 0.05, -0.02}, -0.3, 0.0, 0.0, Vector3::Zero());
  EXPECT_NEAR(f[0], g[0], 1e-12);
  EXPECT_NEAR(f[1], -g[1], 1e-12);
  EXPECT_NEAR(f[2], -g[2], 1e-12);
}

// Forward and inverse dynamics agree: the force required for (nu, nu_dot) makes the simulator
// produce that nu_dot, with a current as well.
TEST_P(Dynamics, InverseAndForwardDynamicsAgree) {
  const Eigen::Matrix3d minv = hull_.mass_matrix().inverse();
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    VesselState s;
    s.eta = {0.0, 0.0, 3.0 * u(rng)};
    s.nu = {u(rng), 0.3 * u(rng), 0.3 * u(rng)};
    const Vector3 nu_dot(0.2 * u(rng), 0.1 * u(rng), 0.1 * u(rng));
    const Vector3 wind(2.0 * u(rng), u(rng), 0.5 * u(rng));
    const double ce = 0.3 * u(rng), cn = 0.3 * u(rng);
    const Vector3 tau = required_force(hull_, s.nu, nu_dot, s.eta[2], ce, cn, wind);
    const StateDerivative d = state_derivative(hull_, minv, s, tau, wind, ce, cn);
    EXPECT_LT((d.nu_dot - nu_dot).norm(), 1e-10);
  }
}

TEST_P(Dynamics, MassMatrixIsSymmetricPositiveDefiniteAlsoWhenSampled) {
  const protocol::Environment calm;
  for (int k = 0; k < 300; ++k) {
    const HullModel h = k == 0 ? hull_ : make_sample_model(vessel_, calm, draw_scenario(5, k)).hull;
    const Eigen::Matrix3d m = h.mass_matrix();
    EXPECT_LT((m - m.transpose()).cwiseAbs().maxCoeff(), 1e-12) << "sample " << k;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(m);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0) << "sample " << k;
    // inertia_force is M a without forming M.
    const Vector3 a(0.3, -0.2, 0.1);
    EXPECT_LT((h.inertia_force(a) - m * a).norm(), 1e-12);
  }
}

// C(nu) is skew-symmetric, so the Coriolis/centripetal force does no work: nu' C(nu) nu = 0.
TEST_P(Dynamics, CoriolisDoesNoWork) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 nu(2.0 * u(rng), u(rng), u(rng));
    EXPECT_NEAR(nu.dot(hull_.coriolis_force(nu)), 0.0, 1e-10);
  }
  // Damping dissipates.
  for (int trial = 0; trial < 100; ++trial) {
    const Vector3 nu(2.0 * u(rng), u(rng), u(rng));
    EXPECT_GE(nu.dot(hull_.damping_force(nu)), 0.0);
  }
}

TEST_P(Dynamics, DriftingWithTheCurrentNeedsNoForce) {
  // A vessel moving with a 0.4 m/s current (north-east) at any heading: zero relative flow.
  const double ce = 0.4 / std::sqrt(2.0), cn = 0.4 / std::sqrt(2.0);
  for (double psi : {0.0, 0.7, 2.0}) {
    const Vector3 nu = current_in_body(ce, cn, psi);
    const Vector3 tau = required_force(hull_, nu, Vector3::Zero(), psi, ce, cn, Vector3::Zero());
    EXPECT_LT(tau.norm(), 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(Presets, Dynamics, ::testing::Values("waverley-asv", "otter"),
                         test::preset_test_name);

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  constexpr double pi = std::numbers::pi;
  EXPECT_NEAR(wrap_angle(0.0), 0.0, 1e-15);
  EXPECT_NEAR(wrap_angle(pi), pi, 1e-15);
  EXPECT_NEAR(wrap_angle(-pi), pi, 1e-15);
  EXPECT_NEAR(wrap_angle(3.0 * pi / 2.0), -pi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(-3.0 * pi / 2.0), pi / 2.0, 1e-12);
  EXPECT_NEAR(wrap_angle(20.0 * pi + 0.1), 0.1, 1e-12);
  for (double a = -50.0; a < 50.0; a += 0.37) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -pi);
    EXPECT_LE(w, pi);
    EXPECT_NEAR(std::remainder(w - a, 2.0 * pi), 0.0, 1e-10);
  }
}

}  // namespace
}  // namespace waverley::energy
