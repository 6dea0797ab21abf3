// The scenario matrix in flight mode, for the solver. A matrix entry i -> j cannot know how the
// vehicle arrives at i, so it is what the flight model predicts for the leg:
//  - the leg flown by the flight model from i, heading for j (at cruise speed when i is a
//    waypoint, which the vehicle passes without stopping; at rest when i is home, a start or a
//    hold, where it stands), to j with j's hold, with the identified vessel in the forecast's
//    mean weather and the navigation error of the agent's filter;
//  - plus the turn at i: the extra energy of arriving from the direction of each other node k and
//    turning onto j, a quantile over k (FlightMatrixOptions::arrival_turn_quantile; TurnCosts,
//    measured by flights of the same model).
// The spread across scenarios is the paper-mode matrix's, scaled leg by leg to that level: the
// paper legs (straight at constant speed, every scenario's vessel and weather) carry how the
// uncertain coefficients and weather move a leg's energy, and the flight model where its level
// lies. The plan's own numbers do not come from here: every route the solver picks is flown in
// every scenario (route_evaluation.hpp).
#pragma once

#include "waverley/energy_model/leg_row.hpp"
#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/energy_model/trajectory.hpp"
#include "waverley/flight_model/route_flight.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <vector>

namespace waverley::flight {

// The extra energy of turning through theta (0..pi) at a stop, against leaving it already
// heading for the next one: at cruise speed (a waypoint) and from rest (a hold, or a replan
// location), averaged over headings and both turn directions, in the mean weather.
class TurnCosts {
 public:
  TurnCosts() = default;
  TurnCosts(const protocol::Vessel& vessel, const protocol::Environment& environment,
            const FlightOptions& flight, int threads);
  double at_speed_j(double theta) const { return interpolate(at_speed_, theta); }
  double from_rest_j(double theta) const { return interpolate(from_rest_, theta); }
  // The mean from rest over a uniformly distributed turn (a heading nothing is known of).
  double from_rest_mean_j() const;
  static constexpr int kAngles = 5;  // 0, 45, 90, 135, 180 degrees

 private:
  static double interpolate(const std::vector<double>& table, double theta);
  std::vector<double> at_speed_, from_rest_;
};

struct FlightMatrixOptions {
  FlightOptions flight;  // navigation_error is set by the builder when null
  int threads = 0;       // 0: hardware concurrency
  // The turn an entry i -> j prices at i: this quantile of the turns from every possible
  // arrival at i; < 0: their mean. The routes a solver picks avoid the sharp turns, so the mean
  // over all arrivals overprices them and leaves budget unused; the lower quartile planned 10 %
  // more reward on the long example and a 30-task mission with no route needing repair, where
  // the minimum (0) over-committed and needed repairs that cost more planning time than they
  // won (docs/performance.md, "Calibration"). The route's own flights price the real turns.
  double arrival_turn_quantile = 0.25;
};

// What flight-mode planning measures by flying, for one vessel in one weather: per leg, the
// factor from its paper-mode energy (the identified vessel in the mean weather) to its flown
// energy with the turn at its start; the turn costs; the navigation error the pilot flies with.
// A world near the one measured (a draw of the same vessel, the weather of one run: a campaign's
// hindsight) can be planned on it without flying the legs again: its own paper legs scaled by
// these factors. Its routes are still flown in its own world (route_evaluation.hpp), which prices
// what the factors carry over wrongly.
struct FlightCalibration {
  std::vector<energy::MatrixNode> nodes;  // the legs' ends (matched by id when reused)
  std::vector<double> leg_factors;        // nodes.size()^2, row-major (from, to)
  TurnCosts turns;
  const NavigationErrorModel* navigation = nullptr;  // kept for the process
  // The index of the node with this id at this position and hold; throws std::invalid_argument
  // when there is none (the calibration is of other nodes).
  std::size_t node_index(const energy::MatrixNode& node) const;
};

// `vessel` is flown with its cruise speed set to paper.speed_mps (the vehicle's), in the
// environment's mean weather. `at_rest[i]`: node i is left from rest (home, starts, holds).
FlightCalibration calibrate_flights(const std::vector<energy::MatrixNode>& nodes,
                                    const std::vector<bool>& at_rest,
                                    const protocol::Vessel& vessel,
                                    const protocol::Environment& environment,
                                    const energy::TrajectoryOptions& paper,
                                    const FlightMatrixOptions& options = {});

// The paper-mode matrix of `vessel` in `environment`, each leg scaled by its factor in
// `calibration` (measured for this vessel and weather, or for a world near them).
energy::ScenarioMatrix build_flight_matrix(const std::vector<energy::MatrixNode>& nodes,
                                           const protocol::Vessel& vessel,
                                           const protocol::Environment& environment,
                                           const energy::TrajectoryOptions& paper,
                                           const energy::ScenarioMatrixOptions& matrix,
                                           const FlightCalibration& calibration,
                                           const energy::ProgressCallback& progress = {});
// The vessel as the vehicle flies it: its cruise speed set to the vehicle's.
protocol::Vessel at_speed(protocol::Vessel vessel, double cruise_speed_mps);

// A replan row in flight mode: the paper row from `from` scaled to the legs flown from rest at
// `from` (heading unknown: the mean turn from rest added).
// The legs are flown with the calibration's navigation error and priced with its turns.
void scale_row_to_flights(energy::LegRow& row, protocol::LocalPoint from,
                          const std::vector<energy::MatrixNode>& nodes,
                          const protocol::Vessel& vessel, const protocol::Environment& environment,
                          const energy::TrajectoryOptions& paper,
                          const FlightCalibration& calibration);

}  // namespace waverley::flight
