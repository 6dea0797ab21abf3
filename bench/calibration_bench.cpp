// `waverley-bench calibration`: does the plan predict what the vehicle spends? Each example
// mission is planned once at its default settings (timed), then flown many times by the onboard
// agent against the simulated plant, with the truth drawn from the planner's own uncertainty:
// the vessel's coefficients and battery (the plant's draw) and the weather (the forecast's
// errors on the mission's wind and current, and gusts). Two passes per weather case:
//  - calibration flights with the supervisor's recourse off, so that every planned task is
//    flown as planned: per task and for the route, measured / predicted, the coverage of the
//    plan's 50, 90 and 95 % intervals and the PIT histogram;
//  - operational flights with the supervisor on: the reward collected against the planned.
// Weather cases: as forecast, and a drift (wind 2 m/s stronger and 45 degrees off the forecast)
// the planner did not know of.
#include "bench_commands.hpp"
#include "calibration_report.hpp"
#include "example_flights.hpp"
#include "waverley/core/threads.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/mission_sim/simulate.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>

namespace waverley::bench {
namespace {

struct CalibrationArgs {
  std::vector<std::string> missions = {"close", "medium", "long"};
  int flights = 200;
  int reward_flights = 50;
  std::string mode;  // empty: the mission's (flight by default)
  int threads = 0;
  std::uint64_t seed = 1;
  std::string out;      // JSON report
  std::string svg_dir;  // PIT plots
};

struct FlightRecord {
  std::map<std::string, double> task_j;  // task id -> energy the agent's monitor counted
  double route_j = 0.0;
  bool home = false, stranded = false;
  double reward = 0.0;
  int replans = 0;
};

FlightRecord fly_once(const std::shared_ptr<const protocol::Mission>& mission,
                      const planner::PlannedMission& planned, const WeatherCase& weather,
                      std::uint64_t seed, bool recourse) {
  mission_sim::MissionSimOptions o;
  o.plant.seed = seed;
  o.plant.draw_true_model = true;
  o.weather_from_mission = false;
  o.plant.weather =
      simulation::WeatherOptions::from(true_weather(mission->environment, weather, seed));
  if (!recourse) o.agent.delta_b = o.agent.delta_p = o.agent.delta_t = o.agent.delta_r = -1.0;
  FlightRecord r;
  const mission_sim::MissionSimResult result =
      mission_sim::fly_plan(mission, planned, o, [&](const nlohmann::json& e) {
        if (e.value("kind", "") == "task_done") {
          r.task_j[e.value("task", "")] = e.value("energy_j", 0.0);
        }
      });
  r.route_j = result.summary.energy_used_j;
  r.home = result.summary.returned_home;
  r.stranded = result.summary.stranded;
  r.reward = result.summary.reward;
  r.replans = result.summary.replans;
  return r;
}

// Flights 0 .. n-1 of a case, in parallel, with a progress line on stderr.
std::vector<FlightRecord> fly_many(const std::shared_ptr<const protocol::Mission>& mission,
                                   const planner::PlannedMission& planned,
                                   const WeatherCase& weather, int n, std::uint64_t seed,
                                   bool recourse, int threads, const std::string& label) {
  std::vector<FlightRecord> records(static_cast<std::size_t>(n));
  std::mutex progress;
  int done = 0;
  energy::parallel_for(static_cast<std::size_t>(n), threads, [&](std::size_t f) {
    records[f] = fly_once(mission, planned, weather, seed * 1'000'003ULL + f, recourse);
    const std::lock_guard<std::mutex> lock(progress);
    std::fprintf(stderr, "\r%s: %d/%d flights", label.c_str(), ++done, n);
  });
  std::fprintf(stderr, "\n");
  return records;
}

struct CaseReport {
  std::vector<std::string> targets;
  std::vector<CalibrationFigures> figures;
  nlohmann::json json;
};

CaseReport calibrate(const planner::VehiclePlan& plan, const std::vector<FlightRecord>& flights) {
  std::vector<Calibration> per_task(plan.tasks.size());
  Calibration route, all;
  int completed = 0;
  for (const FlightRecord& f : flights) {
    for (std::size_t k = 0; k < plan.tasks.size() && k < plan.legs.size(); ++k) {
      const auto it = f.task_j.find(plan.tasks[k]);
      if (it == f.task_j.end()) continue;  // not reached (battery depleted)
      const planner::PlannedLeg& leg = plan.legs[k];
      per_task[k].add(Prediction(leg.mean_j, leg.std_j, leg.scenarios_j), it->second);
    }
    if (f.home) {
      ++completed;
      route.add(Prediction(plan.energy_mean_j, plan.energy_std_j, plan.route_scenarios_j),
                f.route_j);
    }
  }
  CaseReport report;
  report.json["flights"] = flights.size();
  report.json["completed"] = completed;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t k = 0; k < per_task.size(); ++k) {
    all.merge(per_task[k]);
    report.targets.push_back(plan.tasks[k]);
    report.figures.push_back(figures(per_task[k]));
  }
  report.targets.push_back("all tasks");
  report.figures.push_back(figures(all));
  report.targets.push_back("route");
  report.figures.push_back(figures(route));
  for (std::size_t k = 0; k < report.targets.size(); ++k) {
    rows.push_back(to_json(report.targets[k], report.figures[k]));
  }
  report.json["targets"] = rows;
  return report;
}

nlohmann::json operations(const planner::VehiclePlan& plan,
                          const std::vector<FlightRecord>& flights) {
  double reward = 0.0, replans = 0.0, used = 0.0;
  int stranded = 0;
  for (const FlightRecord& f : flights) {
    reward += f.reward;
    replans += f.replans;
    used += f.route_j;
    stranded += f.stranded ? 1 : 0;
  }
  const double n = std::max<std::size_t>(1, flights.size());
  return {{"flights", flights.size()},
          {"reward_mean", reward / n},
          {"reward_planned", plan.reward},
          {"reward_fraction", plan.reward > 0.0 ? reward / n / plan.reward : 0.0},
          {"replans_mean", replans / n},
          {"energy_used_mean_j", used / n},
          {"budget_j", plan.budget_j},
          {"stranded", stranded}};
}

void run_calibration(const CalibrationArgs& a) {
  const WeatherCase cases[] = {kForecastWeather, kDriftWeather};
  const int threads = core::resolve_threads(a.threads);
  nlohmann::json report = {{"flights", a.flights}, {"reward_flights", a.reward_flights}};
  nlohmann::json missions = nlohmann::json::array();
  for (const std::string& name : a.missions) {
    protocol::Mission m = read_example(name);
    if (!a.mode.empty()) m.planner.mode = *protocol::trajectory_mode(a.mode);
    auto mission = std::make_shared<const protocol::Mission>(m);
    const auto start = std::chrono::steady_clock::now();
    const planner::PlannedMission planned = planner::plan_mission_with_state(*mission);
    const double planning_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const planner::VehiclePlan& plan = planned.plan.vehicles.front();
    std::printf("%s: %zu tasks planned, reward %.0f, route %.0f J (p95 %.0f), planned in %.2f s\n",
                name.c_str(), plan.tasks.size(), plan.reward, plan.energy_mean_j, plan.energy_p95_j,
                planning_s);
    nlohmann::json entry = {{"mission", name},
                            {"mode", std::string(protocol::to_string(m.planner.mode))},
                            {"planning_s", planning_s},
                            {"tasks_planned", plan.tasks.size()},
                            {"reward_planned", plan.reward},
                            {"energy_mean_j", plan.energy_mean_j}};
    for (const WeatherCase& c : cases) {
      const std::string label = name + " (" + c.name + ")";
      const CaseReport cal =
          calibrate(plan, fly_many(mission, planned, c, a.flights, a.seed, false, threads, label));
      const nlohmann::json ops =
          operations(plan, fly_many(mission, planned, c, a.reward_flights, a.seed + 7919, true,
                                    threads, label + " with recourse"));
      std::printf(" weather %s: %d flights without recourse\n", c.name.c_str(), a.flights);
      std::printf("  %-10s %5s  %6s   %5s %5s %5s   %s\n", "target", "n", "ratio", "c50", "c90",
                  "c95", "PIT (5 = flat)");
      for (std::size_t k = 0; k < cal.targets.size(); ++k) {
        std::printf("%s\n", text_row(cal.targets[k], cal.figures[k]).c_str());
      }
      std::printf(
          "  with recourse (%d flights): reward %.1f / %.0f planned (%.0f %%), energy used %.2f "
          "x the budget, %d stranded, %.2f replans per flight\n",
          a.reward_flights, ops["reward_mean"].get<double>(), plan.reward,
          100.0 * ops["reward_fraction"].get<double>(),
          ops["energy_used_mean_j"].get<double>() / plan.budget_j, ops["stranded"].get<int>(),
          ops["replans_mean"].get<double>());
      entry[c.name] = {{"calibration", cal.json}, {"operations", ops}};
      if (!a.svg_dir.empty()) {
        std::filesystem::create_directories(a.svg_dir);
        std::ofstream(a.svg_dir + "/pit-" + name + "-" + c.name + ".svg")
            << pit_svg(label, cal.targets, cal.figures);
      }
    }
    missions.push_back(entry);
  }
  report["missions"] = missions;
  if (!a.out.empty()) {
    std::ofstream(a.out) << report.dump(1) << "\n";
    std::cerr << "wrote " << a.out << "\n";
  }
}

void add_calibration_bench(CLI::App& app) {
  auto args = std::make_shared<CalibrationArgs>();
  CLI::App* c = app.add_subcommand(
      "calibration",
      "Planned against flown energy: per task and route, median measured/predicted, interval "
      "coverage and PIT, with the weather as forecast and drifted; reward with recourse");
  c->add_option("--missions", args->missions,
                "Example names (close, medium, long, rectangle) or mission files");
  c->add_option("--flights", args->flights, "Calibration flights per weather case")
      ->check(CLI::PositiveNumber);
  c->add_option("--reward-flights", args->reward_flights,
                "Flights with the supervisor on, per weather case")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--mode", args->mode, "Override the planner's mode: flight, paper, realistic")
      ->check(CLI::IsMember({"flight", "paper", "realistic"}));
  c->add_option("--threads", args->threads, "Flights in parallel (0: all cores)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--seed", args->seed, "Seed of the truth draws");
  c->add_option("--out", args->out, "Write the JSON report here");
  c->add_option("--svg-dir", args->svg_dir, "Write PIT plots (pit-MISSION-CASE.svg) here");
  c->callback([args] { run_calibration(*args); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("calibration", add_calibration_bench);

}  // namespace waverley::bench
