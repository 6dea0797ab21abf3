// LocalFrame: UTM in the origin's zone (forced), offset by the origin's easting/northing.
#include "waverley/protocol/geo.hpp"

#include <GeographicLib/UTMUPS.hpp>

#include <cmath>

namespace waverley::protocol {

LocalFrame::LocalFrame(LatLon origin) : origin_(origin) {
  GeographicLib::UTMUPS::Forward(origin.lat_deg, origin.lon_deg, zone_, northp_, origin_easting_,
                                 origin_northing_);
}

LocalPoint LocalFrame::to_local(LatLon p) const {
  int zone = 0;
  bool northp = false;
  double x = 0.0, y = 0.0;
  // Forcing the origin's zone keeps the frame continuous across a zone boundary; forcing the
  // hemisphere is done by hand because Forward picks it from the latitude.
  GeographicLib::UTMUPS::Forward(p.lat_deg, p.lon_deg, zone, northp, x, y, zone_);
  if (northp != northp_) {
    y += northp ? GeographicLib::UTMUPS::UTMShift() : -GeographicLib::UTMUPS::UTMShift();
  }
  return {x - origin_easting_, y - origin_northing_};
}

LatLon LocalFrame::to_latlon(LocalPoint p) const {
  LatLon out;
  GeographicLib::UTMUPS::Reverse(zone_, northp_, p.east_m + origin_easting_,
                                 p.north_m + origin_northing_, out.lat_deg, out.lon_deg);
  return out;
}

double distance_m(LocalPoint a, LocalPoint b) {
  return std::hypot(b.east_m - a.east_m, b.north_m - a.north_m);
}

}  // namespace waverley::protocol
