// Reference trajectories: paper mode, realistic mode (turn, accelerate, cruise, stop on the
// radius of acceptance) and station keeping.
#include "waverley/energy_model/trajectory.hpp"
#include "test_support.hpp"
#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/scenario.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace waverley::energy {
namespace {

TrajectoryOptions realistic_options() {
  TrajectoryOptions o;
  o.mode = protocol::TrajectoryMode::kRealistic;
  return o;
}

// At each preset's own cruise speed and limits the realistic leg takes longer than the paper leg.
TEST(Trajectory, RealisticLegIsSlowerThanPaperForThePresets) {
  for (const std::string& name : test::preset_names()) {
    const protocol::Vessel v = test::load_preset(name);
    protocol::PlannerOptions planner;
    TrajectoryOptions o = TrajectoryOptions::from(v, v.control.cruise_speed_mps, planner);
    TrajectoryOptions r = o;
    r.mode = protocol::TrajectoryMode::kRealistic;
    for (double length : {10.0, 40.0, 90.0}) {
      const protocol::LocalPoint a{0.0, 0.0}, b{0.0, length};
      EXPECT_GT(leg_trajectory(a, b, r).duration_s, leg_trajectory(a, b, o).duration_s)
          << name << " " << length << " m";
    }
  }
}

TEST(Trajectory, PaperLegIsOneStateOfLengthOverSpeed) {
  TrajectoryOptions o;
  o.speed_mps = 0.7;
  const Trajectory t = leg_trajectory({0.0, 0.0}, {30.0, 40.0}, o);
  ASSERT_EQ(t.states.size(), 1u);
  EXPECT_NEAR(t.length_m, 50.0, 1e-12);
  EXPECT_NEAR(t.duration_s, 50.0 / 0.7, 1e-12);
  EXPECT_NEAR(t.states[0].duration_s, 50.0 / 0.7, 1e-12);
  EXPECT_NEAR(t.states[0].psi, std::atan2(40.0, 30.0), 1e-15);
  EXPECT_EQ(t.states[0].nu, Vector3(0.7, 0.0, 0.0));
  EXPECT_EQ(t.states[0].mode, AllocationMode::kAutopilot);
  EXPECT_TRUE(leg_trajectory({1.0, 2.0}, {1.0, 2.0}, o).states.empty());
}

struct LegCase {
  double length;
  double speed;
};

class RealisticLeg : public ::testing::TestWithParam<LegCase> {};

TEST_P(RealisticLeg, LongerThanPaperCoversDistanceAndRespectsLimits) {
  TrajectoryOptions o = realistic_options();
  o.speed_mps = GetParam().speed;
  TrajectoryOptions paper = o;
  paper.mode = protocol::TrajectoryMode::kPaper;
  const double heading = 0.9;
  const protocol::LocalPoint to{GetParam().length * std::cos(heading),
                                GetParam().length * std::sin(heading)};
  const Trajectory t = leg_trajectory({0.0, 0.0}, to, o);
  // Longer in time than a paper leg over the distance it sails (it turns and accelerates first);
  // against the full leg only when the turn and ramps outlast the r_a / U the radius saves.
  const double sailed = std::max(0.0, GetParam().length - o.arrival_radius_m);
  const Trajectory p =
      leg_trajectory({0.0, 0.0}, {sailed * std::cos(heading), sailed * std::sin(heading)}, paper);
  EXPECT_GT(t.duration_s, p.duration_s);
  // Closed form: the trapezoidal turn plus the trapezoidal (or triangular) surge.
  auto profile_time = [](double d, double v, double a) {
    return d >= v * v / a ? d / v + v / a : 2.0 * std::sqrt(d / a);
  };
  EXPECT_NEAR(t.duration_s,
              profile_time(o.expected_turn_rad, o.max_yaw_rate_rps, o.max_yaw_accel_rps2) +
                  profile_time(sailed, o.speed_mps, o.max_accel_mps2),
              1e-9);

  double distance = 0.0, turned = 0.0, duration = 0.0;
  for (const ReferenceState& s : t.states) {
    distance += s.nu[0] * s.duration_s;
    turned += s.nu[2] * s.duration_s;
    duration += s.duration_s;
    EXPECT_LE(s.nu[0], o.speed_mps + 1e-12);
    EXPECT_GE(s.nu[0], 0.0);
    EXPECT_LE(std::abs(s.nu[2]), o.max_yaw_rate_rps + 1e-12);
    EXPECT_LE(std::abs(s.nu_dot[0]), o.max_accel_mps2 + 1e-12);
    EXPECT_LE(std::abs(s.nu_dot[2]), o.max_yaw_accel_rps2 + 1e-12);
    EXPECT_LE(s.duration_s, t.duration_s);
    EXPECT_EQ(s.nu[1], 0.0);
    // Surge only once the heading error is gone (LOS gate).
    if (s.nu[0] > 0.0) {
      EXPECT_EQ(s.nu[2], 0.0);
      EXPECT_NEAR(s.psi, heading, 1e-12);
    }
  }
  EXPECT_NEAR(distance, sailed, 1e-9);
  EXPECT_NEAR(t.length_m, sailed, 1e-12);
  EXPECT_NEAR(turned, o.expected_turn_rad, 1e-9);
  EXPECT_NEAR(duration, t.duration_s, 1e-9);
  // Starts and ends at rest: the speeds change by at most one step's acceleration.
  const ReferenceState& last = t.states.back();
  EXPECT_LE(last.nu[0], o.max_accel_mps2 * o.time_step_s + 1e-12);
  EXPECT_LT(last.nu_dot[0], 0.0);
  // Velocity is the integral of acceleration: sum(nu_dot dt) over the surge phase is 0.
  double dv = 0.0;
  for (const ReferenceState& s : t.states) dv += s.nu_dot[0] * s.duration_s;
  EXPECT_NEAR(dv, 0.0, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Legs, RealisticLeg,
                         ::testing::Values(LegCase{40.0, 0.7}, LegCase{8.0, 0.7}, LegCase{3.0, 0.7},
                                           LegCase{25.0, 1.3}, LegCase{100.0, 0.35}));

// Turning on the spot and accelerating cost extra: a realistic leg needs more energy than a paper
// leg over the distance it actually sails (length minus the radius of acceptance).
TEST(Trajectory, RealisticLegCostsMoreThanPaperOverTheSameDistance) {
  const protocol::Vessel v = test::load_preset("waverley-asv");
  const LegEnergyModel model(v);
  const SampleModel nominal = nominal_sample_model(v, protocol::Environment{});
  TrajectoryOptions o = TrajectoryOptions::from(v, 0.7, protocol::PlannerOptions{});
  TrajectoryOptions r = o;
  r.mode = protocol::TrajectoryMode::kRealistic;
  const protocol::LocalPoint a{0.0, 0.0}, b{40.0, 0.0};
  const protocol::LocalPoint sailed{40.0 - r.arrival_radius_m, 0.0};
  EXPECT_GT(model.energy_j(nominal, leg_trajectory(a, b, r)),
            model.energy_j(nominal, leg_trajectory(a, sailed, o)));
  // And the paper leg's energy is its single state's power times the duration.
  const Trajectory p = leg_trajectory(a, b, o);
  EXPECT_NEAR(model.energy_j(nominal, p), model.power(nominal, p.states[0]).total_w() * 40.0 / 0.7,
              1e-9);
}

TEST(Trajectory, HoldIsDynamicPositioningAtRest) {
  const Trajectory h = hold_trajectory(1.2, 60.0);
  ASSERT_EQ(h.states.size(), 1u);
  EXPECT_EQ(h.states[0].mode, AllocationMode::kDynamicPositioning);
  EXPECT_EQ(h.states[0].nu, Vector3::Zero());
  EXPECT_EQ(h.states[0].nu_dot, Vector3::Zero());
  EXPECT_EQ(h.states[0].psi, 1.2);
  EXPECT_EQ(h.duration_s, 60.0);
  EXPECT_EQ(h.length_m, 0.0);
  EXPECT_TRUE(hold_trajectory(0.0, 0.0).states.empty());

  // In calm water a hold costs the hotel load only; against wind the DP thrust adds to it.
  const protocol::Vessel v = test::load_preset("waverley-asv");
  const LegEnergyModel model(v);
  const SampleModel calm = nominal_sample_model(v, protocol::Environment{});
  EXPECT_NEAR(model.energy_j(calm, h), v.hotel.mean_w * 60.0, 1e-9);
  protocol::Environment e;
  e.wind_speed_mps = 4.0;
  EXPECT_GT(model.energy_j(nominal_sample_model(v, e), h), v.hotel.mean_w * 60.0 + 1.0);
}

TEST(Trajectory, OptionsValidation) {
  std::string why;
  TrajectoryOptions o = realistic_options();
  EXPECT_TRUE(o.IsValid(&why));
  o.speed_mps = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  o = realistic_options();
  o.expected_turn_rad = 4.0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace waverley::energy

namespace waverley::energy {
namespace {

// Every realistic-mode state of both presets must be attainable by the autopilot allocation,
// with margin: also with every damping derivative 25 % larger (a 2.2-sigma Monte Carlo draw).
TEST(Trajectory, RealisticStatesAreWithinThePresetsThrust) {
  for (const std::string& name : test::preset_names()) {
    const protocol::Vessel v = test::load_preset(name);
    const ThrusterSet autopilot(v, AllocationMode::kAutopilot);
    protocol::PlannerOptions planner;
    planner.mode = protocol::TrajectoryMode::kRealistic;
    planner.expected_turn_rad = std::numbers::pi;
    const TrajectoryOptions o = TrajectoryOptions::from(v, v.control.cruise_speed_mps, planner);
    const Trajectory leg = leg_trajectory({0.0, 0.0}, {60.0, 25.0}, o);
    for (const double factor : {1.0, 1.25}) {
      HullModel hull = HullModel::from(v.hull);
      for (double* d :
           {&hull.xu, &hull.yv, &hull.yr, &hull.nv, &hull.nr, &hull.xuu, &hull.yvv, &hull.nrr}) {
        *d *= factor;
      }
      for (const ReferenceState& s : leg.states) {
        const Vector3 tau = required_force(hull, s.nu, s.nu_dot, s.psi, 0.0, 0.0, Vector3::Zero());
        const AllocationResult a = autopilot.allocate(tau);
        EXPECT_FALSE(a.saturated) << name << " x" << factor << " r " << s.nu[2] << " u " << s.nu[0];
        // The Otter's fixed propellers make no sway force (the x_g coupling asks for some in a
        // yaw acceleration): compare surge and yaw there, all three for the ASV.
        Vector3 error = a.tau_achieved - tau;
        if (name == "otter") error[1] = 0.0;
        EXPECT_LT(error.norm(), 1e-6 * (1.0 + tau.norm())) << name;
      }
    }
  }
}

}  // namespace
}  // namespace waverley::energy
