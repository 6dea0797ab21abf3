#include "waverley/flight_model/route_evaluation.hpp"

#include "waverley/core/threads.hpp"
#include "waverley/energy_model/environment.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace waverley::flight {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Navigation-error streams of the route flights: scenario s uses kNavigationStreams + s.
constexpr std::uint64_t kNavigationStreams = 0x4e41'0000'0000ULL;

// Navigation-error and gust streams of the flights home, flight k of world s at kHome... + s n + k
// (n the route's legs): apart from the route flights' streams.
constexpr std::uint64_t kHomeNavigationStreams = 0x484e'0000'0000ULL;
constexpr std::uint64_t kHomeGustStreams = 0x4847'0000'0000ULL;

// In world `s`, straight home from the route's start and from where each leg but the last
// ended, with the battery's charge there; the last leg is its own way home.
void fly_home_legs(const protocol::Vessel& vessel, simulation::WorldSpec world,
                   const energy::VesselState& start, std::span<const RouteStop> stops,
                   FlightOptions f, const FlightResult& route, std::size_t s,
                   RouteEvaluation& out) {
  const std::size_t n = stops.size();
  if (n == 0) return;
  const RouteStop home[] = {stops.back()};
  const double soc0 = world.battery.initial_state_of_charge;
  double used = 0.0;
  energy::VesselState from = start;
  f.navigation_from_start = false;
  for (std::size_t k = 0; k + 1 < n && k <= route.legs.size(); ++k) {
    if (k > 0) {
      if (!route.legs[k - 1].finished) return;
      used += route.legs[k - 1].energy_j;
      from = route.legs[k - 1].end;
    }
    world.battery.initial_state_of_charge = soc0 - used / world.battery_capacity_j;
    if (!(world.battery.initial_state_of_charge > 0.0)) return;
    f.navigation_stream = kHomeNavigationStreams + s * n + k;
    world.gust_stream = kHomeGustStreams + s * n + k;
    const FlightResult h = fly_route(vessel, world, from, home, f);
    if (h.status == FlightStatus::kCompleted) out.home_j[k][s] = h.energy_j();
  }
  if (route.legs.size() == n && route.legs.back().finished) {
    out.home_j[n - 1][s] = route.legs.back().energy_j;
  }
}

}  // namespace

bool RouteEvaluationOptions::IsValid(std::string* why) const {
  if (scenarios < 1 || scenarios > 100000) return invalid(why, "scenarios must be in [1, 100000]");
  if (threads < 0) return invalid(why, "threads must be >= 0 (0: all hardware threads)");
  if (!(state_of_charge > 0.0 && state_of_charge <= 1.0)) {
    return invalid(why, "state_of_charge must be in (0, 1]");
  }
  std::string flight_why;
  if (!flight.IsValid(&flight_why)) return invalid(why, "flight: " + flight_why);
  return true;
}

RouteEvaluation evaluate_route(const protocol::Vessel& vessel,
                               const protocol::Environment& environment,
                               const energy::VesselState& start, std::span<const RouteStop> stops,
                               const RouteEvaluationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("RouteEvaluationOptions: " + why);
  FlightOptions flight = options.flight;
  if (flight.navigation_error == nullptr) flight.navigation_error = &navigation_error_for(vessel);
  const int ns = options.scenarios;
  RouteEvaluation out;
  out.scenarios = ns;
  out.leg_j.assign(stops.size(), std::vector<double>(static_cast<std::size_t>(ns), kNaN));
  out.leg_s = out.leg_j;
  if (options.home_legs) out.home_j = out.leg_j;
  out.wind_east_mps.assign(static_cast<std::size_t>(ns), 0.0);
  out.wind_north_mps.assign(static_cast<std::size_t>(ns), 0.0);
  out.route_j.assign(static_cast<std::size_t>(ns), kNaN);
  out.duration_s.assign(static_cast<std::size_t>(ns), kNaN);
  const int threads = core::resolve_threads(options.threads);
  energy::parallel_for(static_cast<std::size_t>(ns), threads, [&](std::size_t s) {
    FlightOptions f = flight;
    f.navigation_seed = options.seed;
    f.navigation_stream = kNavigationStreams + s;
    simulation::WorldSpec world = scenario_world(vessel, environment, options.seed, s);
    world.battery.initial_state_of_charge = options.state_of_charge;
    const double wind_to = energy::compass_to_enu(world.weather.wind_from_deg + 180.0);
    out.wind_east_mps[s] = world.weather.wind_speed_mps * std::cos(wind_to);
    out.wind_north_mps[s] = world.weather.wind_speed_mps * std::sin(wind_to);
    const FlightResult r = fly_route(vessel, world, start, stops, f);
    for (std::size_t k = 0; k < r.legs.size(); ++k) {
      if (!r.legs[k].finished) continue;
      out.leg_j[k][s] = r.legs[k].energy_j;
      out.leg_s[k][s] = r.legs[k].duration_s;
    }
    if (options.home_legs) fly_home_legs(vessel, world, start, stops, f, r, s, out);
    if (r.status == FlightStatus::kCompleted) {
      out.route_j[s] = r.energy_j();
      out.duration_s[s] = r.duration_s();
    } else {
      out.route_j[s] = std::numeric_limits<double>::infinity();
    }
  });
  out.incomplete = static_cast<int>(std::count_if(out.route_j.begin(), out.route_j.end(),
                                                  [](double e) { return std::isinf(e); }));
  return out;
}

double quantile_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return kNaN;
  const double h = q * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (h - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

SampleSummary summarise(std::vector<double> sample) {
  sample.erase(std::remove_if(sample.begin(), sample.end(), [](double x) { return std::isnan(x); }),
               sample.end());
  SampleSummary s;
  s.count = static_cast<int>(sample.size());
  if (sample.empty()) {
    s.mean = s.std = s.p05 = s.p50 = s.p95 = kNaN;
    return s;
  }
  std::sort(sample.begin(), sample.end());
  const auto n = static_cast<double>(sample.size());
  double sum = 0.0;
  for (double x : sample) sum += x;
  s.mean = sum / n;
  double var = 0.0;
  for (double x : sample) var += (x - s.mean) * (x - s.mean);
  s.std = sample.size() > 1 ? std::sqrt(var / (n - 1.0)) : 0.0;
  if (std::isinf(s.mean)) s.std = kNaN;
  s.p05 = quantile_sorted(sample, 0.05);
  s.p50 = quantile_sorted(sample, 0.50);
  s.p95 = quantile_sorted(sample, 0.95);
  return s;
}

}  // namespace waverley::flight
