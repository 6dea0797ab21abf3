// `waverley-bench belief-horizon`: the belief as a mission-scale energy forecaster, evaluated as
// the paper evaluates its forecaster (SPEC §6): each example mission is planned once, then flown
// `--flights` times with the supervisor's recourse off (so that the planned route is flown) in the
// weather as forecast or drifted, the truth drawn as in the calibration benchmark. Every second
// of each flight the belief forecasts the energy over each horizon ahead; when the flight is
// over, error = actual - forecast. The reliable horizon is where the band of the errors crosses
// the plan's confidence offsets: the 95 % band 1.96 sigma_E(t), the 50 % band 0.67 sigma_E(t),
// sigma_E(t) the plan's own spread of the energy over the next t seconds (its flown worlds, not a
// leg's relative spread).
#include "bench_commands.hpp"
#include "example_flights.hpp"
#include "waverley/core/threads.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/mission_sim/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace waverley::bench {
namespace {

struct HorizonArgs {
  std::vector<std::string> missions = {"medium", "long"};
  int flights = 50;
  std::string weather = "forecast";  // or drift
  int threads = 0;
};

const std::vector<double>& horizons() {
  static const std::vector<double> h = {5, 10, 15, 20, 30, 45, 60, 90, 120, 180};
  return h;
}

// What one horizon's errors say.
struct HorizonFigures {
  std::vector<double> error_j, sigma_j;
};

double quantile(std::vector<double> x, double q) {
  if (x.empty()) return std::nan("");
  std::sort(x.begin(), x.end());
  const double h = q * static_cast<double>(x.size() - 1);
  const auto i = static_cast<std::size_t>(h);
  return i + 1 < x.size() ? x[i] + (h - static_cast<double>(i)) * (x[i + 1] - x[i]) : x.back();
}

double mean(const std::vector<double>& x) {
  double s = 0.0;
  for (double v : x) s += v;
  return x.empty() ? std::nan("") : s / static_cast<double>(x.size());
}

// One flight: the belief's forecasts every second, scored against the energy then spent.
void fly(const std::shared_ptr<const protocol::Mission>& mission,
         const planner::PlannedMission& planned, std::uint64_t seed, bool drift,
         std::vector<HorizonFigures>& out, std::mutex& mutex) {
  mission_sim::MissionSimOptions o;
  o.plant.seed = seed;
  o.plant.draw_true_model = true;
  o.weather_from_mission = false;
  o.plant.weather = simulation::WeatherOptions::from(
      true_weather(mission->environment, drift ? kDriftWeather : kForecastWeather, seed));
  o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
  o.run.speedup = 0.0;
  struct Forecast {
    double t, used_j;
    std::vector<agent::EnergyAhead> ahead;
  };
  std::vector<Forecast> forecasts;
  std::vector<double> used;  // at every tick
  double next_s = 0.0, dt = 0.0;
  o.run.after_tick = [&](const agent::Agent& a, double t) {
    if (used.size() == 1) dt = t;
    used.push_back(a.energy().battery_energy_j());
    if (t < next_s || a.activity() == agent::Activity::kStarting) return;
    next_s = t + 1.0;
    std::vector<agent::EnergyAhead> ahead = a.supervisor().belief_energy_ahead(horizons());
    if (!ahead.empty()) forecasts.push_back({t, used.back(), std::move(ahead)});
  };
  const mission_sim::MissionSimResult r = mission_sim::fly_plan(mission, planned, o, {});
  if (!r.summary.returned_home || !(dt > 0.0)) return;
  const std::lock_guard lock(mutex);
  for (const Forecast& f : forecasts) {
    for (std::size_t h = 0; h < f.ahead.size(); ++h) {
      const auto tick = static_cast<std::size_t>(std::lround((f.t + f.ahead[h].horizon_s) / dt));
      if (tick >= used.size()) continue;  // home before the horizon
      out[h].error_j.push_back(used[tick] - f.used_j - f.ahead[h].mean_j);
      out[h].sigma_j.push_back(f.ahead[h].plan_std_j);
    }
  }
}

void run_horizon_bench(const HorizonArgs& a) {
  const bool drift = a.weather == "drift";
  const int threads = core::resolve_threads(a.threads);
  std::printf("belief as a forecaster: %d flights per mission, weather %s, recourse off\n",
              a.flights, a.weather.c_str());
  for (const std::string& name : a.missions) {
    auto mission = std::make_shared<const protocol::Mission>(read_example(name));
    const planner::PlannedMission planned = planner::plan_mission_with_state(*mission);
    std::vector<HorizonFigures> figures(horizons().size());
    std::mutex mutex;
    energy::parallel_for(static_cast<std::size_t>(a.flights), threads, [&](std::size_t i) {
      fly(mission, planned, 1000 + i, drift, figures, mutex);
    });
    std::printf(
        "%s\n  horizon_s  n      bias_j  err_p2.5   err_p97.5  1.96sigma  err_p25  err_p75  "
        "0.67sigma\n",
        name.c_str());
    double reliable95 = std::nan(""), reliable50 = std::nan("");
    for (std::size_t h = 0; h < horizons().size(); ++h) {
      const HorizonFigures& f = figures[h];
      const double s = mean(f.sigma_j);
      const double lo95 = quantile(f.error_j, 0.025), hi95 = quantile(f.error_j, 0.975);
      const double lo50 = quantile(f.error_j, 0.25), hi50 = quantile(f.error_j, 0.75);
      std::printf("  %9.0f %5zu %10.1f %9.1f %10.1f %10.1f %8.1f %8.1f %10.1f\n", horizons()[h],
                  f.error_j.size(), mean(f.error_j), lo95, hi95, 1.96 * s, lo50, hi50, 0.67 * s);
      // The band inside the offsets on both sides: reliable that far.
      if (std::isnan(reliable95) && (hi95 > 1.96 * s || lo95 < -1.96 * s)) {
        reliable95 = horizons()[h];
      }
      if (std::isnan(reliable50) && (hi50 > 0.67 * s || lo50 < -0.67 * s)) {
        reliable50 = horizons()[h];
      }
    }
    const auto say = [](double t) {
      return std::isnan(t) ? std::string("beyond the longest horizon")
                           : "crossed at " + std::to_string(static_cast<int>(t)) + " s";
    };
    std::printf("  reliable horizon: 95 %% band %s; 50 %% band %s\n", say(reliable95).c_str(),
                say(reliable50).c_str());
  }
}

void add_horizon_bench(CLI::App& app) {
  auto args = std::make_shared<HorizonArgs>();
  CLI::App* c = app.add_subcommand(
      "belief-horizon",
      "The belief as a mission-scale forecaster: errors against horizon, the reliable horizon");
  c->add_option("--missions", args->missions, "Example names or mission files")
      ->capture_default_str();
  c->add_option("--flights", args->flights, "Flights per mission")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--weather", args->weather, "forecast or drift")
      ->check(CLI::IsMember({"forecast", "drift"}))
      ->capture_default_str();
  c->add_option("--threads", args->threads, "Flights at once (0: every core)")
      ->capture_default_str();
  c->callback([args] { run_horizon_bench(*args); });
}

WAVERLEY_REGISTER_BENCH("belief-horizon", add_horizon_bench);

}  // namespace
}  // namespace waverley::bench
