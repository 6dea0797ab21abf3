// The belief checks' correction for weather the plan's worlds did not hold (home_flight.hpp): where
// the anemometer's mean wind is further from the worlds' mean than twice their spread (and 1 m/s),
// the vehicle's own physics flies each leg still ahead, and the way home from here, once in the
// measured wind and once in the worlds' mean wind; the differences are the weather's extra energy
// on those legs, added to the worlds' (MissionBelief's leg_extra_j and home_extra_j: a
// difference, not a ratio, because the worlds' flights hold what the physics leaves out, such as
// navigation noise, and a short leg's ratio is all turn). The legs ahead are flown again when the
// plan or the measured wind (by 0.3 m/s) has changed, the current leg and the way home every
// period. Within the worlds' spread every extra is 0: the worlds are the better description.
#pragma once

#include "waverley/agent/home_flight.hpp"
#include "waverley/agent/pilot.hpp"
#include "waverley/protocol/plan.hpp"
#include "waverley/protocol/replan.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace waverley::agent {

// What the correction needs of the vehicle at one update.
struct WeatherCorrectionInput {
  double t_s = 0.0;
  const protocol::RouteWorlds* worlds = nullptr;  // the plan's (their winds)
  std::vector<Eigen::Vector2d> stops;  // the route's stops: the leg starts, then home last
  int leg = 0;                         // the current leg (0 .. stops.size() - 2)
  bool returning_home = false;         // the route is the leg home from where it turned
  Eigen::Vector3d eta = Eigen::Vector3d::Zero(), nu = Eigen::Vector3d::Zero();
  const Pilot* pilot = nullptr;  // the vehicle's (copied for the flights)
  std::optional<protocol::MeasuredWind> wind;
};

class WeatherCorrection {
 public:
  explicit WeatherCorrection(const protocol::Vessel& vessel) : flight_(vessel) {}

  void update(const WeatherCorrectionInput& in);
  // Per leg of the input's route (empty: none): the current leg's for its rest from where the
  // vehicle is, the others' for the whole leg; and for the way home from here (0: none). J.
  const std::vector<double>& leg_extra_j() const { return legs_; }
  double home_extra_j() const { return home_; }
  // Per leg, for the whole leg from its start: what a completed leg is measured against.
  const std::vector<double>& whole_leg_extra_j() const { return whole_; }

  // Whether the measured wind has been long enough to correct for (or to find nothing to).
  bool ready() const { return ready_; }

  static constexpr double kPeriodS = 10.0;

 private:
  // The measured less the worlds' flight from (eta, nu) to `to`; 0 when the worlds' flight does
  // not arrive, kNoArrivalJ when only the measured one does not.
  double extra(const Pilot& pilot, const Eigen::Vector3d& eta, const Eigen::Vector3d& nu,
               const Eigen::Vector2d& to, const Eigen::Vector2d& measured,
               const Eigen::Vector2d& forecast, double gust) const;

  HomeFlight flight_;
  std::vector<double> legs_, whole_;
  double home_ = 0.0;
  double next_s_ = 0.0;
  bool ready_ = false;
  // What the legs ahead were last flown for.
  std::vector<Eigen::Vector2d> stops_;
  Eigen::Vector2d wind_ = Eigen::Vector2d::Zero();
};

}  // namespace waverley::agent
