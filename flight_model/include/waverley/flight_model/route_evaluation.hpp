// A planned route flown in the planner's Monte Carlo worlds: in scenario s the flight model flies
// the whole route with the vessel and weather of the matrix's scenario s (common random numbers,
// so that routes of one mission, and the matrix, see the same worlds), its own gusts and its own
// navigation error. Each leg is flown after the one before it, with the heading, speed and turn
// the vehicle really has there, so a leg's energy is its exact energy on this route, which a
// matrix entry (not knowing how the vehicle arrives) can only estimate.
#pragma once

#include "waverley/flight_model/route_flight.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace waverley::flight {

struct RouteEvaluationOptions {
  // Worlds flown: 128 puts the standard error of a leg's or route's 5 % and 95 % quantiles
  // near 2 % of probability, at about 0.1 s of flight per minute of route on two cores.
  int scenarios = 128;
  std::uint64_t seed = 1;  // the matrix's seed: scenario s is its draw s
  int threads = 0;         // 0: hardware concurrency
  FlightOptions flight;    // navigation_error null: the vessel's measured one
  // The battery's state of charge where the route starts, (0, 1]: a partly charged battery sags
  // further, and the ESCs' current limit then cuts thrust sooner.
  double state_of_charge = 1.0;
  // Also fly, in every world, straight home from the start of every leg (the route's start, and
  // where each leg before the last ended, at the heading, speed and charge the vehicle has
  // there): what turning home there would cost (RouteEvaluation::home_j).
  bool home_legs = false;

  bool IsValid(std::string* why) const;
};

struct RouteEvaluation {
  int scenarios = 0;
  // [leg][scenario]: the energy of each leg of the route (home last). NaN where the flight
  // ended before the leg (battery depleted, or a leg that could not be flown).
  std::vector<std::vector<double>> leg_j;
  std::vector<std::vector<double>> leg_s;  // [leg][scenario]: each leg's duration, NaN as above
  // [leg][scenario], with home_legs: the energy straight home from the leg's start (the last
  // leg's own energy); NaN where not flown, or home could not be reached. Empty otherwise.
  std::vector<std::vector<double>> home_j;
  // [scenario]: the route's energy; +infinity when the flight did not complete (it exceeds any
  // budget).
  std::vector<double> route_j;
  std::vector<double> duration_s;  // [scenario], of the completed flights (NaN otherwise)
  int incomplete = 0;              // flights that did not complete
  // [scenario]: the world's mean wind, where the air moves to (east, north, m/s): what an
  // anemometer on the vehicle would read there, gusts averaged out.
  std::vector<double> wind_east_mps, wind_north_mps;
};

// The vessel flown is `vessel` with its control.cruise_speed_mps as given (the caller sets the
// vehicle's speed). Throws std::invalid_argument for invalid options.
RouteEvaluation evaluate_route(const protocol::Vessel& vessel,
                               const protocol::Environment& environment,
                               const energy::VesselState& start, std::span<const RouteStop> stops,
                               const RouteEvaluationOptions& options = {});

// Order statistics of a sample, NaN values ignored; quantile by linear interpolation between
// order statistics (type 7).
struct SampleSummary {
  int count = 0;
  double mean = 0.0, std = 0.0;
  double p05 = 0.0, p50 = 0.0, p95 = 0.0;
};
SampleSummary summarise(std::vector<double> sample);
double quantile_sorted(const std::vector<double>& sorted, double q);

}  // namespace waverley::flight
