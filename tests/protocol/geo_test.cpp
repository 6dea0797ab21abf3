// The local frame against an independent computation: WGS-84 local radii of curvature give true
// east/north offsets; UTM differs from them by the grid convergence (a rotation) and the point
// scale factor, both computed here from their textbook formulas, not from GeographicLib.
#include "waverley/protocol/geo.hpp"
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::protocol::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kA = 6378137.0;
constexpr double kF = 1.0 / 298.257223563;

double rad(double deg) { return deg * kPi / 180.0; }
double deg(double r) { return r * 180.0 / kPi; }

// The point `distance` metres from `origin` on true bearing `bearing_deg`, by the local
// meridional (M) and prime-vertical (N) radii: exact to about a millimetre over 100 m.
LatLon offset(LatLon origin, double bearing_deg, double distance) {
  const double e2 = kF * (2 - kF);
  const double phi = rad(origin.lat_deg);
  const double s = 1 - e2 * std::sin(phi) * std::sin(phi);
  const double m = kA * (1 - e2) / std::pow(s, 1.5);
  const double n = kA / std::sqrt(s);
  const double north = distance * std::cos(rad(bearing_deg));
  const double east = distance * std::sin(rad(bearing_deg));
  return {origin.lat_deg + deg(north / m), origin.lon_deg + deg(east / (n * std::cos(phi)))};
}

struct UtmGeometry {
  double convergence_rad;  // bearing of grid north, clockwise from true north
  double scale;            // point scale factor
};

UtmGeometry utm_geometry(LatLon p) {
  const int zone = static_cast<int>(std::floor((p.lon_deg + 180.0) / 6.0)) + 1;
  const double dlon = rad(p.lon_deg - (zone * 6.0 - 183.0));
  const double phi = rad(p.lat_deg);
  const double e2 = kF * (2 - kF);
  const double eta2 = e2 / (1 - e2) * std::cos(phi) * std::cos(phi);
  const double l = dlon * std::cos(phi);
  return {std::atan(std::tan(dlon) * std::sin(phi)), 0.9996 * (1 + l * l * (1 + eta2) / 2)};
}

TEST(LocalFrame, AgreesWithIndependentComputationWithin2cmOver100m) {
  const LatLon datum{kDatumLat, kDatumLon};
  const LocalFrame frame(datum);
  EXPECT_EQ(frame.utm_zone(), 55);
  const UtmGeometry g = utm_geometry(datum);
  // Grid north is about 0.125 deg anticlockwise of true north at the datum (south of the
  // equator, east of the central meridian 147 E).
  EXPECT_NEAR(deg(g.convergence_rad), -0.1249, 0.001);
  double worst = 0.0, worst_naive = 0.0;
  for (double bearing = 0.0; bearing < 360.0; bearing += 22.5) {
    for (double d : {10.0, 50.0, 100.0}) {
      const LocalPoint p = frame.to_local(offset(datum, bearing, d));
      const double grid_bearing = rad(bearing) - g.convergence_rad;
      const double e = g.scale * d * std::sin(grid_bearing);
      const double n = g.scale * d * std::cos(grid_bearing);
      worst = std::max(worst, std::hypot(p.east_m - e, p.north_m - n));
      // Ignoring convergence and scale is what a naive ENU comparison would do.
      worst_naive = std::max(worst_naive, std::hypot(p.east_m - d * std::sin(rad(bearing)),
                                                     p.north_m - d * std::cos(rad(bearing))));
      // Distances are rotation-free: only the scale factor (0.04 % here) separates them.
      EXPECT_NEAR(distance_m({0, 0}, p), d, 0.05) << "bearing " << bearing << " d " << d;
    }
  }
  EXPECT_LT(worst, 0.02);
  // The comparison above must be able to fail: without the convergence the error is ~0.2 m.
  EXPECT_GT(worst_naive, 0.15);
}

TEST(LocalFrame, LatLonRoundTrip) {
  const LocalFrame frame({kDatumLat, kDatumLon});
  for (double e : {-90.0, -3.5, 0.0, 41.0, 88.8}) {
    for (double n : {-75.0, 0.0, 12.25, 90.0}) {
      const LatLon geo = frame.to_latlon({e, n});
      const LocalPoint back = frame.to_local(geo);
      EXPECT_NEAR(back.east_m, e, 1e-6);
      EXPECT_NEAR(back.north_m, n, 1e-6);
    }
  }
  const LocalPoint origin = frame.to_local({kDatumLat, kDatumLon});
  EXPECT_NEAR(origin.east_m, 0.0, 1e-9);
  EXPECT_NEAR(origin.north_m, 0.0, 1e-9);
}

TEST(LocalFrame, ContinuousAcrossZoneBoundary) {
  // Zone 55 ends at 150 E; the point is in zone 56 but must stay in the origin's zone.
  const LatLon origin{kDatumLat, 149.9995};
  const LocalFrame frame(origin);
  const LatLon east_of_edge = offset(origin, 90.0, 80.0);
  ASSERT_GT(east_of_edge.lon_deg, 150.0);
  const LocalPoint p = frame.to_local(east_of_edge);
  EXPECT_NEAR(distance_m({0, 0}, p), 80.0, 0.1);
  EXPECT_GT(p.east_m, 79.0);
}

TEST(LocalFrame, ContinuousAcrossEquator) {
  const LatLon origin{0.0001, 30.0};
  const LocalFrame frame(origin);
  const LatLon south = offset(origin, 180.0, 50.0);
  ASSERT_LT(south.lat_deg, 0.0);
  const LocalPoint p = frame.to_local(south);
  EXPECT_NEAR(p.north_m, -50.0, 0.1);
  EXPECT_NEAR(p.east_m, 0.0, 0.1);
  const LatLon back = frame.to_latlon(p);
  EXPECT_NEAR(back.lat_deg, south.lat_deg, 1e-9);
}

}  // namespace
}  // namespace waverley::protocol::test
