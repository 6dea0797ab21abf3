#include "waverley/flight_model/flight_matrix.hpp"

#include "waverley/core/threads.hpp"
#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/energy_model/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace waverley::flight {
namespace {

constexpr double kPi = std::numbers::pi;

// The turn a matrix entry prices at its start node: the `q` quantile of the turns from each
// possible arrival (type 7), or their mean when q < 0.
double arrival_turn_j(std::vector<double> arrivals, double q) {
  if (arrivals.empty()) return 0.0;
  if (q < 0.0) {
    double sum = 0.0;
    for (double a : arrivals) sum += a;
    return sum / static_cast<double>(arrivals.size());
  }
  std::sort(arrivals.begin(), arrivals.end());
  const double h = q * static_cast<double>(arrivals.size() - 1);
  const auto k = static_cast<std::size_t>(h);
  if (k + 1 >= arrivals.size()) return arrivals.back();
  return arrivals[k] + (h - static_cast<double>(k)) * (arrivals[k + 1] - arrivals[k]);
}
// The turn experiments: an approach long enough to reach cruise speed, a leg after the turn long
// enough for the turn and the speed ramp to be over.
constexpr double kApproachM = 25.0;
constexpr double kLegM = 25.0;
constexpr int kHeadings = 4;         // absolute headings the tables average over (wind and current)
constexpr double kSameNodeM = 0.01;  // a reused calibration's node is at the same place

Eigen::Vector2d at(protocol::LocalPoint p) { return {p.east_m, p.north_m}; }
Eigen::Vector2d unit(double psi) { return {std::cos(psi), std::sin(psi)}; }

// Cruising at speed through `position` with heading psi (how a vehicle leaves a waypoint it did
// not stop at).
energy::VesselState cruising(const Eigen::Vector2d& position, double psi, double speed) {
  energy::VesselState s;
  s.eta = {position.x(), position.y(), psi};
  s.nu = {speed, 0.0, 0.0};
  return s;
}

FlightOptions with_navigation(FlightOptions flight, const protocol::Vessel& vessel) {
  if (flight.navigation_error == nullptr) flight.navigation_error = &navigation_error_for(vessel);
  return flight;
}

// Energy of the one leg to `to` (with its hold) from `start`.
double leg_energy(const protocol::Vessel& vessel, const simulation::WorldSpec& world,
                  const energy::VesselState& start, const RouteStop& to, FlightOptions flight,
                  std::uint64_t stream) {
  flight.navigation_stream = stream;
  const RouteStop stops[] = {to};
  const FlightResult r = fly_route(vessel, world, start, stops, flight);
  return r.legs.empty() ? 0.0 : r.legs.back().energy_j;
}

// The turn angle (0..pi) at `via` between arriving from `from` and leaving for `to`.
double turn_angle(const Eigen::Vector2d& from, const Eigen::Vector2d& via,
                  const Eigen::Vector2d& to) {
  const Eigen::Vector2d a = via - from, b = to - via;
  if (a.squaredNorm() == 0.0 || b.squaredNorm() == 0.0) return 0.0;
  return std::abs(energy::wrap_angle(std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x())));
}

}  // namespace

TurnCosts::TurnCosts(const protocol::Vessel& vessel, const protocol::Environment& environment,
                     const FlightOptions& flight_options, int threads) {
  const FlightOptions flight = with_navigation(flight_options, vessel);
  const simulation::WorldSpec world = nominal_world(vessel, environment);
  const double speed = vessel.control.cruise_speed_mps;
  // Experiments: (table, angle index, heading index, turn direction); each flies the turn and
  // its straight reference on one navigation-error stream, so that the difference is the turn's.
  struct Case {
    int table, angle, heading, side;
  };
  std::vector<Case> cases;
  for (int table = 0; table < 2; ++table) {
    for (int a = 0; a < kAngles; ++a) {
      for (int h = 0; h < kHeadings; ++h) {
        for (int side : {1, -1}) {
          if (side < 0 && (a == 0 || a == kAngles - 1)) continue;  // 0 and pi: one turn
          cases.push_back({table, a, h, side});
        }
      }
    }
  }
  std::vector<double> extra(cases.size(), 0.0);
  energy::parallel_for(cases.size(), core::resolve_threads(threads), [&](std::size_t k) {
    const Case& c = cases[k];
    const double psi_in = 2.0 * kPi * c.heading / kHeadings;
    const double theta = c.side * kPi * c.angle / (kAngles - 1);
    const Eigen::Vector2d a = Eigen::Vector2d::Zero();
    const double psi_out = psi_in + theta;
    const RouteStop b{a + kLegM * unit(psi_out), 0.0};
    const auto stream = static_cast<std::uint64_t>(k);
    double turned = 0.0, straight = 0.0;
    if (c.table == 0) {
      // At speed: approach a from kApproachM behind, then on to b; against leaving a cruising.
      FlightOptions f = flight;
      f.navigation_stream = stream;
      const RouteStop stops[] = {{a, 0.0}, b};
      energy::VesselState start;
      start.eta = {-kApproachM * std::cos(psi_in), -kApproachM * std::sin(psi_in), psi_in};
      const FlightResult r = fly_route(vessel, world, start, stops, f);
      turned = r.legs.size() == 2 ? r.legs[1].energy_j : 0.0;
      straight = leg_energy(vessel, world, cruising(a, psi_out, speed), b, flight, stream);
    } else {
      // From rest at a facing psi_in; against facing b.
      energy::VesselState start;
      start.eta = {a.x(), a.y(), psi_in};
      turned = leg_energy(vessel, world, start, b, flight, stream);
      straight = leg_energy(vessel, world, at_rest_facing(a, b.position_m), b, flight, stream);
    }
    extra[k] = turned - straight;
  });
  at_speed_.assign(kAngles, 0.0);
  from_rest_.assign(kAngles, 0.0);
  std::vector<int> count(2 * kAngles, 0);
  for (std::size_t k = 0; k < cases.size(); ++k) {
    std::vector<double>& table = cases[k].table == 0 ? at_speed_ : from_rest_;
    table[static_cast<std::size_t>(cases[k].angle)] += extra[k];
    ++count[static_cast<std::size_t>(cases[k].table * kAngles + cases[k].angle)];
  }
  for (int a = 0; a < kAngles; ++a) {
    at_speed_[static_cast<std::size_t>(a)] /= count[static_cast<std::size_t>(a)];
    from_rest_[static_cast<std::size_t>(a)] /= count[static_cast<std::size_t>(kAngles + a)];
  }
}

double TurnCosts::interpolate(const std::vector<double>& table, double theta) {
  if (table.empty()) return 0.0;
  const double x = std::clamp(std::abs(theta), 0.0, kPi) / kPi * (kAngles - 1);
  const int i = std::min(static_cast<int>(x), kAngles - 2);
  const double w = x - i;
  return (1.0 - w) * table[static_cast<std::size_t>(i)] +
         w * table[static_cast<std::size_t>(i + 1)];
}

double TurnCosts::from_rest_mean_j() const {
  if (from_rest_.empty()) return 0.0;
  // Trapezoid over the uniform angle on [0, pi].
  double sum = 0.0;
  for (int a = 0; a < kAngles; ++a) {
    const double w = (a == 0 || a == kAngles - 1) ? 0.5 : 1.0;
    sum += w * from_rest_[static_cast<std::size_t>(a)];
  }
  return sum / (kAngles - 1);
}

std::size_t FlightCalibration::node_index(const energy::MatrixNode& node) const {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const energy::MatrixNode& c = nodes[i];
    if (c.id == node.id && c.hold_s == node.hold_s &&
        (at(c.position) - at(node.position)).norm() <= kSameNodeM) {
      return i;
    }
  }
  throw std::invalid_argument("flight calibration: no node \"" + node.id + "\" there");
}

FlightCalibration calibrate_flights(const std::vector<energy::MatrixNode>& nodes,
                                    const std::vector<bool>& at_rest,
                                    const protocol::Vessel& vessel,
                                    const protocol::Environment& environment,
                                    const energy::TrajectoryOptions& paper,
                                    const FlightMatrixOptions& options) {
  if (at_rest.size() != nodes.size()) {
    throw std::invalid_argument("calibrate_flights: one at_rest flag per node");
  }
  if (paper.mode != protocol::TrajectoryMode::kPaper) {
    throw std::invalid_argument("calibrate_flights: the base legs are paper mode");
  }
  const protocol::Vessel flown = at_speed(vessel, paper.speed_mps);
  const int threads = core::resolve_threads(options.threads);
  const FlightOptions flight = with_navigation(options.flight, flown);
  FlightCalibration out;
  out.nodes = nodes;
  out.navigation = flight.navigation_error;
  out.turns = TurnCosts(flown, environment, flight, threads);
  const std::size_t n = nodes.size();
  out.leg_factors.assign(n * n, 1.0);
  const simulation::WorldSpec world = nominal_world(flown, environment);
  const energy::LegEnergyModel paper_model(vessel);
  const energy::SampleModel nominal = energy::nominal_sample_model(vessel, environment);
  energy::parallel_for(n, threads, [&](std::size_t i) {
    const Eigen::Vector2d from = at(nodes[i].position);
    for (std::size_t j = 0; j < n; ++j) {
      const Eigen::Vector2d to = at(nodes[j].position);
      if (i == j || (to - from).norm() == 0.0) continue;
      const double psi = std::atan2(to.y() - from.y(), to.x() - from.x());
      const energy::VesselState start =
          at_rest[i] ? at_rest_facing(from, to) : cruising(from, psi, paper.speed_mps);
      const double flown_j =
          leg_energy(flown, world, start, {to, nodes[j].hold_s}, flight, i * n + j);
      // The turn at i, over arrivals from every other node (none where the vehicle is launched
      // facing its first task: home and starts are left from rest, facing j).
      double turn_j = 0.0;
      if (!at_rest[i] || nodes[i].hold_s > 0.0) {
        std::vector<double> arrivals;
        for (std::size_t k = 0; k < n; ++k) {
          if (k == i || k == j) continue;
          const double theta = turn_angle(at(nodes[k].position), from, to);
          arrivals.push_back(at_rest[i] ? out.turns.from_rest_j(theta)
                                        : out.turns.at_speed_j(theta));
        }
        turn_j = arrival_turn_j(arrivals, options.arrival_turn_quantile);
      }
      const double paper_j =
          paper_model.energy_j(nominal, energy::leg_with_hold(nodes[i], nodes[j], paper));
      if (paper_j > 0.0) out.leg_factors[i * n + j] = std::max(0.0, flown_j + turn_j) / paper_j;
    }
  });
  return out;
}

energy::ScenarioMatrix build_flight_matrix(const std::vector<energy::MatrixNode>& nodes,
                                           const protocol::Vessel& vessel,
                                           const protocol::Environment& environment,
                                           const energy::TrajectoryOptions& paper,
                                           const energy::ScenarioMatrixOptions& matrix,
                                           const FlightCalibration& calibration,
                                           const energy::ProgressCallback& progress) {
  if (paper.mode != protocol::TrajectoryMode::kPaper) {
    throw std::invalid_argument("build_flight_matrix: the base matrix is paper mode");
  }
  std::vector<std::size_t> index(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) index[i] = calibration.node_index(nodes[i]);
  energy::ScenarioMatrix m =
      energy::build_scenario_matrix(nodes, vessel, environment, paper, matrix, progress);
  const std::size_t n = nodes.size(), calibrated = calibration.nodes.size();
  std::vector<double> factor(n * n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      factor[i * n + j] = calibration.leg_factors[index[i] * calibrated + index[j]];
    }
  }
  m.scale_legs(factor);
  return m;
}

void scale_row_to_flights(energy::LegRow& row, protocol::LocalPoint from,
                          const std::vector<energy::MatrixNode>& nodes,
                          const protocol::Vessel& vessel, const protocol::Environment& environment,
                          const energy::TrajectoryOptions& paper,
                          const FlightCalibration& calibration) {
  const protocol::Vessel flown = at_speed(vessel, paper.speed_mps);
  FlightOptions flight;
  flight.navigation_error = calibration.navigation;
  flight = with_navigation(flight, flown);
  const simulation::WorldSpec world = nominal_world(flown, environment);
  const energy::LegEnergyModel paper_model(vessel);
  const energy::SampleModel nominal = energy::nominal_sample_model(vessel, environment);
  const energy::MatrixNode origin{"location", from, 0.0};
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    const Eigen::Vector2d a = at(from), b = at(nodes[j].position);
    if ((b - a).norm() == 0.0) continue;
    const double flown_j = leg_energy(flown, world, at_rest_facing(a, b), {b, nodes[j].hold_s},
                                      flight, static_cast<std::uint64_t>(j));
    const double paper_j =
        paper_model.energy_j(nominal, energy::leg_with_hold(origin, nodes[j], paper));
    if (!(paper_j > 0.0)) continue;
    const double f = std::max(0.0, flown_j + calibration.turns.from_rest_mean_j()) / paper_j;
    row.mean_j[j] *= f;
    row.std_j[j] *= f;
    float* s = row.scenarios_j.data() + j * static_cast<std::size_t>(row.scenarios);
    for (int k = 0; k < row.scenarios; ++k) s[k] = static_cast<float>(s[k] * f);
  }
}

protocol::Vessel at_speed(protocol::Vessel vessel, double cruise_speed_mps) {
  vessel.control.cruise_speed_mps = cruise_speed_mps;
  return vessel;
}

}  // namespace waverley::flight
