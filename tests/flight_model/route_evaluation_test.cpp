// The route-exact evaluation: a route flown whole in each scenario world is the sum of its legs,
// each leg flown from the state (position, heading, speed) the vehicle really has when it starts
// it; and a leg's energy depends on that incoming state, which is why a matrix entry cannot be
// exact.
#include "waverley/flight_model/route_evaluation.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

namespace waverley::flight {
namespace {

protocol::Vessel asv() {
  return protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"));
}

// A zig-zag with a right angle, a reversal and a hold in a crosswind, then home.
std::vector<RouteStop> zigzag() {
  return {{{30.0, 0.0}, 0.0}, {{30.0, 25.0}, 0.0}, {{5.0, 20.0}, 20.0}, {{0.0, 0.0}, 0.0}};
}

protocol::Environment breezy() {
  protocol::Environment env;
  env.wind_speed_mps = 4.0;
  env.wind_from_deg = 200.0;
  env.current_speed_mps = 0.1;
  env.current_to_deg = 45.0;
  return env;
}

TEST(RouteEvaluation, RouteIsThePerScenarioSumOfItsLegs) {
  const protocol::Vessel vessel = asv();
  const std::vector<RouteStop> stops = zigzag();
  RouteEvaluationOptions o;
  o.scenarios = 6;
  o.threads = 2;
  const RouteEvaluation e =
      evaluate_route(vessel, breezy(), at_rest_facing({0.0, 0.0}, stops[0].position_m), stops, o);
  ASSERT_EQ(e.leg_j.size(), stops.size());
  ASSERT_EQ(e.incomplete, 0);
  for (int s = 0; s < o.scenarios; ++s) {
    double sum = 0.0;
    for (const auto& leg : e.leg_j) sum += leg[static_cast<std::size_t>(s)];
    EXPECT_NEAR(e.route_j[static_cast<std::size_t>(s)], sum, 1e-9 * sum) << "scenario " << s;
  }
  // The scenarios are different worlds (vessel and weather drawn per scenario).
  EXPECT_NE(e.route_j[0], e.route_j[1]);
}

// A battery at part charge sags further under load, so the ESCs' current limit cuts thrust
// sooner: the same route, in the same worlds, is flown slower and for less energy than on a full
// battery (what the medium mission at 17 % charge showed against a plan flown full).
TEST(RouteEvaluation, FliesFromTheChargeItIsGiven) {
  const protocol::Vessel vessel = asv();
  const std::vector<RouteStop> stops = zigzag();
  const energy::VesselState launch = at_rest_facing({0.0, 0.0}, stops[0].position_m);
  RouteEvaluationOptions o;
  o.scenarios = 2;
  const RouteEvaluation full = evaluate_route(vessel, breezy(), launch, stops, o);
  o.state_of_charge = 0.2;
  const RouteEvaluation low = evaluate_route(vessel, breezy(), launch, stops, o);
  ASSERT_EQ(full.incomplete, 0);
  ASSERT_EQ(low.incomplete, 0);
  for (std::size_t s = 0; s < 2; ++s) {
    EXPECT_GT(low.duration_s[s], full.duration_s[s]) << "scenario " << s;
    EXPECT_LT(low.route_j[s], full.route_j[s]) << "scenario " << s;
  }
  o.state_of_charge = 0.0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("state_of_charge"), std::string::npos) << why;
}

TEST(RouteEvaluation, EachLegIsItsFlightFromTheIncomingState) {
  // Without gusts or navigation error a flight is deterministic, so restarting it at a leg's
  // start state reproduces the leg, up to what the vessel state does not carry: the restart has
  // a full battery again (more voltage, so more power at the ESCs' current limit in a turn) and
  // thrusters at rest (their lag state), measured at under 1 % of a leg.
  const protocol::Vessel vessel = asv();
  protocol::Environment env = breezy();
  env.gust_mps = 0.0;
  const simulation::WorldSpec world = scenario_world(vessel, env, 1, 3);
  const std::vector<RouteStop> stops = zigzag();
  const energy::VesselState launch = at_rest_facing({0.0, 0.0}, stops[0].position_m);
  const FlightResult whole = fly_route(vessel, world, launch, stops);
  ASSERT_EQ(whole.status, FlightStatus::kCompleted);
  ASSERT_EQ(whole.legs.size(), stops.size());

  energy::VesselState state = launch;
  for (std::size_t k = 0; k < stops.size(); ++k) {
    const FlightResult leg =
        fly_route(vessel, world, state, std::span<const RouteStop>(&stops[k], 1));
    ASSERT_EQ(leg.status, FlightStatus::kCompleted);
    EXPECT_NEAR(leg.legs[0].energy_j, whole.legs[k].energy_j, 1e-2 * whole.legs[k].energy_j)
        << "leg " << k;
    state = whole.legs[k].end;
  }

  // The same leg entered already heading for its stop, at the same speed (what a matrix entry
  // cannot tell apart from the real arrival): without the right-angle turn it costs less.
  energy::VesselState aligned = whole.legs[0].end;
  const Eigen::Vector2d d = stops[1].position_m - aligned.eta.head<2>();
  aligned.eta.z() = std::atan2(d.y(), d.x());
  aligned.nu.y() = aligned.nu.z() = 0.0;
  const FlightResult straight =
      fly_route(vessel, world, aligned, std::span<const RouteStop>(&stops[1], 1));
  ASSERT_EQ(straight.status, FlightStatus::kCompleted);
  EXPECT_LT(straight.legs[0].energy_j, 0.98 * whole.legs[1].energy_j);
}

}  // namespace
}  // namespace waverley::flight
