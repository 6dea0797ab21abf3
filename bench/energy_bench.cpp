// `waverley-bench energy`: throughput of the Monte Carlo scenario matrix. Missions are synthetic
// (tasks uniformly in a disc around home, fixed seed) so that the scaling table has any size; the
// medium example mission is measured too when its file parses.
#include "bench_commands.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/energy_model/random.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cmath>
#include <cstdio>
#include <memory>

namespace waverley::bench {
namespace {

struct EnergyBenchArguments {
  std::string vessel = "waverley-asv";
  int paper_samples = 10000;
  int realistic_samples = 1000;
  int tasks = 30;
  double radius_m = 45.0;
  std::string mission = "examples/missions/waverley-medium.geojson";
  bool quick = false;
};

std::vector<energy::MatrixNode> disc_nodes(int tasks, double radius, std::uint64_t seed) {
  energy::Rng rng(seed, 0);
  std::vector<energy::MatrixNode> nodes{{"home", {0, 0}, 0}};
  for (int k = 0; k < tasks; ++k) {
    const double r = radius * std::sqrt(rng.uniform()), a = 6.283185307179586 * rng.uniform();
    nodes.push_back({"t" + std::to_string(k), {r * std::cos(a), r * std::sin(a)}, 0});
  }
  return nodes;
}

protocol::Environment breezy() {
  protocol::Environment env;
  env.wind_speed_mps = 3.0;
  env.wind_from_deg = 270.0;
  env.gust_mps = 1.0;
  env.current_speed_mps = 0.05;
  env.current_to_deg = 90.0;
  return env;
}

struct MatrixTiming {
  double seconds, sample_legs_per_s;
  std::size_t bytes;
};

MatrixTiming measure(const std::vector<energy::MatrixNode>& nodes, const protocol::Vessel& vessel,
                     const protocol::Environment& env, protocol::TrajectoryMode mode, int samples,
                     int threads) {
  protocol::PlannerOptions planner;
  planner.mode = mode;
  const auto trajectory =
      energy::TrajectoryOptions::from(vessel, vessel.control.cruise_speed_mps, planner);
  energy::ScenarioMatrixOptions o;
  o.samples = samples;
  o.scenarios = std::min(samples, 1000);
  o.threads = threads;
  const auto m = energy::build_scenario_matrix(nodes, vessel, env, trajectory, o);
  return {m.timings().total_s, m.timings().sample_legs_per_s, m.scenario_bytes()};
}

const char* name(protocol::TrajectoryMode mode) {
  return mode == protocol::TrajectoryMode::kPaper ? "paper" : "realistic";
}

void run(const EnergyBenchArguments& a) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver(".")(a.vessel));
  const auto env = breezy();
  const double scale = a.quick ? 0.1 : 1.0;
  const int paper_samples = std::max(1, static_cast<int>(a.paper_samples * scale));
  const int realistic_samples = std::max(1, static_cast<int>(a.realistic_samples * scale));
  auto samples_for = [&](protocol::TrajectoryMode m) {
    return m == protocol::TrajectoryMode::kPaper ? paper_samples : realistic_samples;
  };
  const protocol::TrajectoryMode modes[] = {protocol::TrajectoryMode::kPaper,
                                            protocol::TrajectoryMode::kRealistic};

  if (!a.mission.empty()) {
    protocol::MissionParseOptions parse;
    parse.resolve_vessel = protocol::default_vessel_resolver(".");
    const protocol::Mission m = protocol::parse_mission(protocol::read_json_file(a.mission), parse);
    const auto nodes = energy::mission_nodes(m);
    std::printf("# %s: %zu tasks (n = %zu nodes), its own environment and vehicle\n\n",
                a.mission.c_str(), m.tasks.size(), nodes.size());
    std::printf("| mode | samples | threads | wall s | sample-legs/s |\n|---|---|---|---|---|\n");
    for (auto mode : modes) {
      for (int threads : {1, 2}) {
        const MatrixTiming r = measure(nodes, m.vehicles.at(0).vessel, m.environment, mode,
                                       samples_for(mode), threads);
        std::printf("| %s | %d | %d | %.3f | %.3g |\n", name(mode), samples_for(mode), threads,
                    r.seconds, r.sample_legs_per_s);
        std::fflush(stdout);
      }
    }
    std::printf("\n");
  }
  std::printf("# energy matrix, vessel %s, wind 3 m/s from W, gust 1 m/s\n", vessel.name.c_str());
  std::printf("\n## %d tasks within %.0f m (n = %d nodes, %d legs)\n\n", a.tasks, a.radius_m,
              a.tasks + 1, a.tasks * (a.tasks + 1));
  std::printf(
      "| mode | samples | threads | wall s | sample-legs/s | speed-up | scenario MB | "
      "4 n^2 NS MB |\n|---|---|---|---|---|---|---|---|\n");
  const auto nodes = disc_nodes(a.tasks, a.radius_m, 11);
  for (auto mode : modes) {
    double one = 0.0;
    for (int threads : {1, 2}) {
      const MatrixTiming r = measure(nodes, vessel, env, mode, samples_for(mode), threads);
      if (threads == 1) one = r.seconds;
      const double n = nodes.size();
      std::printf("| %s | %d | %d | %.3f | %.3g | %.2f | %.2f | %.2f |\n", name(mode),
                  samples_for(mode), threads, r.seconds, r.sample_legs_per_s, one / r.seconds,
                  r.bytes / 1e6, 4.0 * n * n * std::min(samples_for(mode), 1000) / 1e6);
      std::fflush(stdout);
    }
  }

  std::printf(
      "\n## scaling, 2 threads\n\n| tasks | legs | paper s (%d samples) | realistic s "
      "(%d samples) |\n|---|---|---|---|\n",
      paper_samples, realistic_samples);
  for (int tasks : {10, 20, 40, 80}) {
    const auto scaled = disc_nodes(tasks, a.radius_m, 11);
    const double p = measure(scaled, vessel, env, modes[0], paper_samples, 2).seconds;
    const double r = measure(scaled, vessel, env, modes[1], realistic_samples, 2).seconds;
    std::printf("| %d | %d | %.3f | %.3f |\n", tasks, tasks * (tasks + 1), p, r);
    std::fflush(stdout);
  }
}

void add_energy_bench(CLI::App& app) {
  auto args = std::make_shared<EnergyBenchArguments>();
  CLI::App* c = app.add_subcommand("energy",
                                   "Scenario-matrix throughput: both trajectory modes, "
                                   "1 and 2 threads, scaling with the task count");
  c->add_option("--vessel", args->vessel, "Vessel preset or file");
  c->add_option("--tasks", args->tasks, "Tasks in the main measurement");
  c->add_option("--radius", args->radius_m, "Radius (m) of the disc the tasks lie in");
  c->add_option("--paper-samples", args->paper_samples, "Samples in paper mode");
  c->add_option("--realistic-samples", args->realistic_samples, "Samples in realistic mode");
  c->add_option("--mission", args->mission, "Mission measured first (empty: skip)");
  c->add_flag("--quick", args->quick, "A tenth of the samples (smoke run)");
  c->callback([args] { run(*args); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("energy", add_energy_bench);

}  // namespace waverley::bench
