// Positions: WGS-84 latitude/longitude in files, local east/north metres (ENU about the mission
// home, through UTM in the home's zone) inside the product.
#pragma once

namespace waverley::protocol {

struct LatLon {
  double lat_deg = 0.0;
  double lon_deg = 0.0;
};

struct LocalPoint {
  double east_m = 0.0;
  double north_m = 0.0;
};

// A local tangent frame whose origin is a WGS-84 point. Points are projected with UTM in the
// origin's zone (forced, so a mission that straddles a zone boundary stays continuous) and
// offset by the origin's easting/northing. UTM grid north differs from true north by the
// meridian convergence (a fraction of a degree near the central meridian); headings inside the
// product are grid headings.
class LocalFrame {
 public:
  explicit LocalFrame(LatLon origin);
  LocalPoint to_local(LatLon p) const;
  LatLon to_latlon(LocalPoint p) const;
  LatLon origin() const { return origin_; }
  int utm_zone() const { return zone_; }

 private:
  LatLon origin_;
  int zone_ = 0;
  bool northp_ = false;
  double origin_easting_ = 0.0;
  double origin_northing_ = 0.0;
};

double distance_m(LocalPoint a, LocalPoint b);

}  // namespace waverley::protocol
