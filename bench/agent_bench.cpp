// `waverley-bench agent`: what the onboard loop costs (issue 5: the 20 Hz control loop within
// 2 % of one core) and how fast a mission simulates (a 10-minute mission within 1 s of wall time).
// The medium example is planned in process, then flown by the agent against the simulated plant
// as fast as possible; the plant sits behind a decorator that keeps its own time out of the
// agent's, so the per-tick figures are the agent alone (EKF, monitor, supervisor, guidance,
// control, allocation, telemetry and log rows) as it would run on the vehicle.
#include "bench_commands.hpp"
#include "waverley/agent/agent.hpp"
#include "waverley/mission_sim/in_process_link.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/plant.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

namespace waverley::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

// Times the plant's calls so that they can be taken out of the agent's tick.
class TimedIo : public agent::VehicleIo {
 public:
  explicit TimedIo(agent::VehicleIo& inner) : inner_(inner) {}
  agent::SensorFrame read(double t_s) override {
    const auto start = Clock::now();
    agent::SensorFrame frame = inner_.read(t_s);
    spent_ += Clock::now() - start;
    return frame;
  }
  void write(const agent::ActuatorCommand& command) override {
    const auto start = Clock::now();
    inner_.write(command);
    spent_ += Clock::now() - start;
  }
  Clock::duration take() {
    const auto d = spent_;
    spent_ = {};
    return d;
  }

 private:
  agent::VehicleIo& inner_;
  Clock::duration spent_{};
};

struct AgentBenchArgs {
  std::string mission =
      std::string(WAVERLEY_SOURCE_DIR) + "/examples/missions/waverley-medium.geojson";
  std::string mode = "paper";
  double wind = 5.0;
  std::uint64_t seed = 1;
};

void run_agent_bench(const AgentBenchArgs& a) {
  protocol::MissionParseOptions parse;
  parse.resolve_vessel =
      protocol::default_vessel_resolver(WAVERLEY_SOURCE_DIR "/examples/missions");
  protocol::Mission mission = protocol::parse_mission(protocol::read_json_file(a.mission), parse);
  mission.planner.samples = 1000;
  mission.planner.scenarios = 500;
  mission.planner.mode = a.mode == "realistic" ? protocol::TrajectoryMode::kRealistic
                                               : protocol::TrajectoryMode::kPaper;
  auto shared = std::make_shared<const protocol::Mission>(mission);
  planner::PlannedMission planned = planner::plan_mission_with_state(*shared);
  const protocol::Vehicle& vehicle = mission.vehicles.front();
  mission_sim::InProcessLink link(shared, std::move(planned), vehicle.id);
  const nlohmann::json document = link.plan_document();

  simulation::PlantOptions plant_options;
  plant_options.seed = a.seed;
  plant_options.weather.wind_speed_mps = a.wind;
  plant_options.weather.wind_from_deg = 250.0;
  plant_options.weather.gust_std_mps = a.wind * 0.3;
  simulation::SimulatedPlant plant(vehicle.vessel, plant_options);
  TimedIo io(plant);
  agent::Agent onboard(vehicle.vessel, document, io, link);

  std::vector<double> tick_us;
  tick_us.reserve(40000);
  const double dt = 1.0 / onboard.rate_hz();
  const auto wall_start = Clock::now();
  Clock::duration plant_total{};
  for (long k = 0; onboard.running() && k < 72000; ++k) {
    const auto start = Clock::now();
    onboard.tick(static_cast<double>(k) * dt);
    const auto in_plant = io.take();
    plant_total += in_plant;
    tick_us.push_back(1e6 * seconds(Clock::now() - start - in_plant));
  }
  const double wall = seconds(Clock::now() - wall_start);
  std::vector<double> sorted = tick_us;
  std::sort(sorted.begin(), sorted.end());
  double sum = 0.0;
  for (double v : tick_us) sum += v;
  const double mean = sum / static_cast<double>(tick_us.size());
  const auto pct = [&](double p) {
    return sorted[static_cast<std::size_t>(p * static_cast<double>(sorted.size() - 1))];
  };
  const agent::AgentSummary s = onboard.summary();
  std::printf("mission %s (%s mode), wind %.1f m/s, %zu ticks at %.0f Hz = %.0f s of mission\n",
              a.mission.c_str(), a.mode.c_str(), a.wind, tick_us.size(), onboard.rate_hz(),
              s.duration_s);
  std::printf("agent per tick: mean %.1f us, p50 %.1f, p99 %.1f, max %.1f\n", mean, pct(0.5),
              pct(0.99), sorted.back());
  std::printf("agent CPU at %.0f Hz: %.3f %% of one core (mean), %.3f %% at the p99 tick\n",
              onboard.rate_hz(), mean * onboard.rate_hz() * 1e-4,
              pct(0.99) * onboard.rate_hz() * 1e-4);
  std::printf(
      "simulation wall: %.3f s in all (plant %.3f s, agent %.3f s) for %.0f s of mission; "
      "%.3f s per 10 minutes\n",
      wall, seconds(plant_total), sum * 1e-6, s.duration_s, wall * 600.0 / s.duration_s);
  std::printf("outcome: %zu tasks done, %zu skipped, %d replans, home %s\n",
              s.tasks_completed.size(), s.tasks_skipped.size(), s.replans,
              s.returned_home ? "yes" : "no");
}

void add_agent_bench(CLI::App& app) {
  auto args = std::make_shared<AgentBenchArgs>();
  CLI::App* c = app.add_subcommand(
      "agent", "Onboard loop cost per tick (CPU share at 20 Hz) and mission simulation speed");
  c->add_option("--mission", args->mission, "Mission file (default: the medium example)");
  c->add_option("--mode", args->mode, "Planner trajectories: paper or realistic")
      ->check(CLI::IsMember({"paper", "realistic"}));
  c->add_option("--wind", args->wind, "Wind speed (m/s) from 250 deg, gusts 0.3 of it")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--seed", args->seed, "Plant seed");
  c->callback([args] { run_agent_bench(*args); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("agent", add_agent_bench);

}  // namespace waverley::bench
