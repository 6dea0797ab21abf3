// A replan in the wind the vehicle measured (protocol::VehicleBelief::wind): whether the forecast
// missed it, the forecast re-centred on it, and the group's legs re-priced in it, so that the
// solver picks the tasks that pay in the wind that is blowing rather than in the one forecast
// (the route flights that follow can only drop tasks). Private to planner/src.
#pragma once

#include "waverley/energy_model/leg_row.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/replan.hpp"
#include "waverley/solver/problem.hpp"
#include "waverley/solver/risk.hpp"  // solver::ScenarioMatrix, the problem's samples

#include <optional>
#include <vector>

namespace waverley::planner::detail {

// Whether the measured mean wind is further from the forecast's mean than twice the forecast's
// spread of it (and 1 m/s): a wind the forecast's worlds do not hold. Within it the worlds and
// what the vehicle learned of them are the better description.
bool outside_forecast(const protocol::Environment& forecast, const protocol::MeasuredWind& wind);

// The forecast with its mean wind replaced by the measured one (speed, direction and gusts), and
// the mean's uncertainty that of a measurement (docs/energy-model.md §14). The current stays the
// forecast's.
protocol::Environment measured_weather(protocol::Environment forecast,
                                       const protocol::MeasuredWind& wind);

// The weather a replan's legs are flown in: the measured one when the vehicle reports a wind
// measured long enough (protocol::kMinMeasuredWindS) outside the forecast; else none.
std::optional<protocol::Environment> replan_weather(const protocol::Environment& forecast,
                                                    const std::optional<VehicleBelief>& belief);

// The group's legs re-priced in `weather`: each leg's cost, spread and risk samples scaled by its
// paper-mode energy (the vessel's nominal model along the straight leg, with the hold at its end)
// in `weather` over the same in the forecast. The flight matrix is that paper leg times a
// calibration factor for the turns and the guidance (flight_model/flight_matrix.hpp), which the
// wind changes far less than the leg itself.
struct RepricedLegs {
  std::vector<double> factor;  // [i * n + j]
  solver::Problem problem;     // owns its scenario samples
  energy::LegRow location_row;
  double cost(int from, int to) const;  // the problem's, from may be solver's kLocation
};
RepricedLegs reprice_legs(const protocol::Vessel& vessel, const GroupState& g,
                          const protocol::Environment& forecast,
                          const protocol::Environment& weather, const energy::LegRow& location_row,
                          const protocol::LocalPoint& location);

}  // namespace waverley::planner::detail
