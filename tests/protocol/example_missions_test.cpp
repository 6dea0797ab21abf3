// The shipped example missions: they parse, and their geometry is what the issue asks for
// (task counts, reach from home, holds, the ordered rectangle).
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace waverley::protocol::test {
namespace {

struct Example {
  const char* name;
  double max_reach_m;  // every task within this distance of home
  double min_reach_m;  // ... and the farthest at least this far
  int min_holds;
  bool ordered;
};

class ExampleMission : public ::testing::TestWithParam<Example> {
 protected:
  Mission load() const {
    return read_mission_file(
        source_path(std::string("examples/missions/") + GetParam().name + ".geojson"));
  }
};

TEST_P(ExampleMission, ParsesWithTheRequestedShape) {
  const Example& ex = GetParam();
  const Mission m = load();
  EXPECT_EQ(m.name, ex.name);
  EXPECT_EQ(m.ordered, ex.ordered);
  EXPECT_DOUBLE_EQ(m.home_geo.lat_deg, kDatumLat);
  EXPECT_DOUBLE_EQ(m.home_geo.lon_deg, kDatumLon);
  EXPECT_GE(m.tasks.size(), 8u);
  EXPECT_LE(m.tasks.size(), 20u);

  double reach = 0.0;
  int holds = 0;
  for (const auto& t : m.tasks) {
    reach = std::max(reach, distance_m({0, 0}, t.position.local));
    EXPECT_GE(t.reward, 1.0) << t.id;
    EXPECT_LE(t.reward, 10.0) << t.id;
    EXPECT_EQ(t.reward, std::floor(t.reward)) << t.id;
    if (t.kind == TaskKind::kHold) {
      ++holds;
      EXPECT_GE(t.hold_s, 20.0) << t.id;
      EXPECT_LE(t.hold_s, 60.0) << t.id;
    }
  }
  EXPECT_LE(reach, ex.max_reach_m);
  EXPECT_GE(reach, ex.min_reach_m);
  EXPECT_GE(holds, ex.min_holds);

  // Distinct tasks: farther apart than the 2.5 m arrival radius, or one arrival reaches both.
  for (std::size_t i = 0; i < m.tasks.size(); ++i) {
    for (std::size_t j = i + 1; j < m.tasks.size(); ++j) {
      EXPECT_GT(distance_m(m.tasks[i].position.local, m.tasks[j].position.local), 5.0)
          << m.tasks[i].id << " " << m.tasks[j].id;
    }
  }

  ASSERT_EQ(m.vehicles.size(), 1u);
  const Vehicle& v = m.vehicles[0];
  EXPECT_EQ(v.id, "asv-1");
  EXPECT_EQ(v.vessel_ref, "waverley-asv");
  EXPECT_GT(v.budget_j, 0.0);
  EXPECT_LE(v.budget_j, v.launch_energy_j());
  EXPECT_DOUBLE_EQ(m.environment.wind_speed_mps, 3.0);
  EXPECT_DOUBLE_EQ(m.environment.wind_from_deg, 270.0);
  EXPECT_DOUBLE_EQ(m.environment.gust_mps, 1.0);
  EXPECT_GT(m.environment.current_speed_mps, 0.0);
}

TEST_P(ExampleMission, RoundTrips) {
  const Mission m = load();
  const json native = to_json(m);
  EXPECT_EQ(to_json(parse(native)), native);
  EXPECT_EQ(to_json(parse(to_geojson(m))), native);
}

INSTANTIATE_TEST_SUITE_P(Missions, ExampleMission,
                         ::testing::Values(Example{"waverley-close", 25.5, 20.0, 0, false},
                                           Example{"waverley-medium", 46.0, 40.0, 2, false},
                                           Example{"waverley-long", 92.0, 85.0, 2, false},
                                           Example{"waverley-rectangle", 60.0, 30.0, 0, true},
                                           Example{"waverley-medium-low-charge", 46.0, 40.0, 2,
                                                   false}),
                         [](const auto& param_info) {
                           std::string name = param_info.param.name;
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name;
                         });

// The campaigns' mission: the medium tasks on a battery whose launch energy is near the budget,
// so that a plan that underestimates strands the vehicle (issue 12).
TEST(ExampleMission, LowChargeMediumHasItsBudgetNearItsBattery) {
  const Mission low =
      read_mission_file(source_path("examples/missions/waverley-medium-low-charge.geojson"));
  const Mission medium =
      read_mission_file(source_path("examples/missions/waverley-medium.geojson"));
  ASSERT_EQ(low.tasks.size(), medium.tasks.size());
  for (std::size_t k = 0; k < low.tasks.size(); ++k) {
    EXPECT_EQ(low.tasks[k].id, medium.tasks[k].id);
    EXPECT_EQ(low.tasks[k].position.geo.lat_deg, medium.tasks[k].position.geo.lat_deg);
  }
  const Vehicle& v = low.vehicles[0];
  EXPECT_EQ(v.budget_j, medium.vehicles[0].budget_j);
  EXPECT_GT(v.budget_j, 0.85 * v.launch_energy_j());
  EXPECT_LT(v.budget_j, 0.95 * v.launch_energy_j());
}

TEST(ExampleMission, RectangleCornersAreARectangle) {
  const Mission m = read_mission_file(source_path("examples/missions/waverley-rectangle.geojson"));
  ASSERT_EQ(m.tasks.size(), 8u);
  // Corners r1, r4, r5, r8 in driving order; edges r1-r4 and r5-r8 carry two points each.
  const LocalPoint c[4] = {m.tasks[0].position.local, m.tasks[3].position.local,
                           m.tasks[4].position.local, m.tasks[7].position.local};
  for (int k = 0; k < 4; ++k) {
    const LocalPoint& p = c[k];
    const LocalPoint& prev = c[(k + 3) % 4];
    const LocalPoint& next = c[(k + 1) % 4];
    const double dot = (prev.east_m - p.east_m) * (next.east_m - p.east_m) +
                       (prev.north_m - p.north_m) * (next.north_m - p.north_m);
    EXPECT_NEAR(dot / (distance_m(p, prev) * distance_m(p, next)), 0.0, 0.01) << "corner " << k;
  }
  EXPECT_NEAR(distance_m(c[0], c[1]), 36.0, 0.1);
  EXPECT_NEAR(distance_m(c[1], c[2]), 20.0, 0.1);
  // Edge points at thirds of the long edges.
  EXPECT_NEAR(distance_m(c[0], m.tasks[1].position.local), 12.0, 0.1);
  EXPECT_NEAR(distance_m(c[0], m.tasks[2].position.local), 24.0, 0.1);
}

}  // namespace
}  // namespace waverley::protocol::test
