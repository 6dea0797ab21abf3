#include "measured_weather.hpp"

#include "waverley/energy_model/environment.hpp"
#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/energy_model/scenario_matrix.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <memory>

namespace waverley::planner::detail {

// The mean's uncertainty is that of a measurement: over T seconds of gusts of standard deviation g
// with an integral time scale of kGustTimeScaleS, the mean's error is g sqrt(2 tau / T); and the
// wind to come may differ from the wind so far by kWindPersistence of its speed (both assumed,
// docs/energy-model.md). The scenarios draw the speed log-normally: its sigma is the one whose
// 3-sigma upper point is the measurement's (a log-normal with the error's relative size as its
// sigma would reach far stronger winds than the error allows). The current stays the forecast's.
namespace {
constexpr double kGustTimeScaleS = 8.0;  // the simulated plant's, a small lake's 5-15 s
constexpr double kWindPersistence = 0.05;
}  // namespace

protocol::Environment measured_weather(protocol::Environment forecast,
                                       const protocol::MeasuredWind& wind) {
  constexpr double kDeg = 180.0 / 3.14159265358979323846;
  const double speed = std::hypot(wind.east_mps, wind.north_mps);
  forecast.wind_speed_mps = speed;
  // Meteorological: the compass direction the air comes from, opposite to where it moves.
  const double to_compass = 90.0 - std::atan2(wind.north_mps, wind.east_mps) * kDeg;
  forecast.wind_from_deg = std::fmod(to_compass + 180.0 + 720.0, 360.0);
  forecast.gust_mps = wind.gust_mps;
  const double mean_error =
      wind.gust_mps * std::sqrt(2.0 * kGustTimeScaleS / std::max(wind.seconds, 1.0));
  const double relative = std::hypot(mean_error / std::max(speed, 0.5), kWindPersistence);
  forecast.wind_speed_sigma = std::log1p(3.0 * relative) / 3.0;
  forecast.wind_direction_sigma_deg = std::min(180.0, std::atan(relative) * kDeg);
  return forecast;
}

bool outside_forecast(const protocol::Environment& forecast, const protocol::MeasuredWind& wind) {
  constexpr double kDeg = 3.14159265358979323846 / 180.0;
  const double to = energy::compass_to_enu(forecast.wind_from_deg + 180.0);
  const Eigen::Vector2d mean =
      forecast.wind_speed_mps * Eigen::Vector2d(std::cos(to), std::sin(to));
  const double spread =
      forecast.wind_speed_mps *
      std::hypot(forecast.wind_speed_sigma, forecast.wind_direction_sigma_deg * kDeg);
  const double away = (Eigen::Vector2d(wind.east_mps, wind.north_mps) - mean).norm();
  return away > std::max(1.0, 2.0 * spread);
}

std::optional<protocol::Environment> replan_weather(const protocol::Environment& forecast,
                                                    const std::optional<VehicleBelief>& belief) {
  if (!belief || !belief->wind || belief->wind->seconds < protocol::kMinMeasuredWindS ||
      !outside_forecast(forecast, *belief->wind)) {
    return std::nullopt;
  }
  return measured_weather(forecast, *belief->wind);
}

double RepricedLegs::cost(int from, int to) const {
  const auto j = static_cast<std::size_t>(to);
  if (from < 0) return location_row.mean_j[j];
  return problem
      .cost[static_cast<std::size_t>(from) * static_cast<std::size_t>(problem.num_nodes) + j];
}

RepricedLegs reprice_legs(const protocol::Vessel& vessel, const GroupState& g,
                          const protocol::Environment& forecast,
                          const protocol::Environment& weather, const energy::LegRow& location_row,
                          const protocol::LocalPoint& location) {
  const energy::LegEnergyModel model(vessel);
  const energy::SampleModel before = energy::nominal_sample_model(vessel, forecast);
  const energy::SampleModel now = energy::nominal_sample_model(vessel, weather);
  const auto factor = [&](const energy::MatrixNode& a, const energy::MatrixNode& b) {
    if (a.position.east_m == b.position.east_m && a.position.north_m == b.position.north_m) {
      return 1.0;
    }
    const energy::Trajectory leg = energy::leg_with_hold(a, b, g.trajectory);
    const double forecast_j = model.energy_j(before, leg);
    return forecast_j > 0.0 ? model.energy_j(now, leg) / forecast_j : 1.0;
  };
  const std::size_t n = g.nodes.size();
  RepricedLegs out;
  out.problem = g.problem;
  out.factor.assign(n * n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) out.factor[i * n + j] = factor(g.nodes[i], g.nodes[j]);
  }
  for (std::size_t k = 0; k < n * n; ++k) out.problem.cost[k] *= out.factor[k];
  if (const auto& samples = g.problem.scenarios) {
    const auto ns = static_cast<std::size_t>(samples->num_scenarios());
    std::vector<float> scaled(n * n * ns);
    std::vector<double> mean(n * n), stddev(n * n);
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t k = i * n + j;
        const float* leg = samples->Leg(static_cast<int>(i), static_cast<int>(j));
        for (std::size_t s = 0; s < ns; ++s) {
          scaled[k * ns + s] = static_cast<float>(leg[s] * out.factor[k]);
        }
        mean[k] = samples->Mean(static_cast<int>(i), static_cast<int>(j)) * out.factor[k];
        stddev[k] = samples->StdDev(static_cast<int>(i), static_cast<int>(j)) * out.factor[k];
      }
    }
    auto matrix = std::make_shared<solver::ScenarioMatrix>(static_cast<int>(n),
                                                           static_cast<int>(ns), std::move(scaled));
    matrix->SetMoments(std::move(mean), std::move(stddev));
    out.problem.scenarios = std::move(matrix);
  }
  out.location_row = location_row;
  if (!location_row.mean_j.empty()) {
    const energy::MatrixNode here{"location", location, 0.0};
    for (std::size_t j = 0; j < n; ++j) {
      const double f = factor(here, g.nodes[j]);
      out.location_row.mean_j[j] *= f;
      if (j < out.location_row.std_j.size()) out.location_row.std_j[j] *= f;
      const auto ns = static_cast<std::size_t>(location_row.scenarios);
      for (std::size_t s = 0; s < ns && (j + 1) * ns <= out.location_row.scenarios_j.size(); ++s) {
        out.location_row.scenarios_j[j * ns + s] =
            static_cast<float>(out.location_row.scenarios_j[j * ns + s] * f);
      }
    }
  }
  return out;
}

}  // namespace waverley::planner::detail
