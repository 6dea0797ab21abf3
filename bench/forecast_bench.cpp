// `waverley-bench forecast`: what a forecast costs onboard (issue 13: a 15 s forecast at 10 Hz,
// 150 steps, within 1 ms of one core). The trial ASV flies a transit in gusty wind on the
// simulator's physics while the forecasters observe it at 10 Hz; then each forecaster forecasts
// `--steps` ahead `--repeats` times from the same state, timed by the thread's CPU clock.
#include "bench_commands.hpp"
#include "waverley/agent/forecaster_choice.hpp"
#include "waverley/agent/physics_forecaster.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/forecast/model_file.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/vessel_physics.hpp"

#include <cstdio>
#include <memory>
#include <vector>

namespace waverley::bench {
namespace {

struct ForecastBenchArgs {
  std::string model;  // optional: a model file's learned forecaster too
  int steps = 150;
  int repeats = 2000;
};

void run_forecast_bench(const ForecastBenchArgs& a) {
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver()("waverley-asv"), "waverley-asv");
  simulation::WorldSpec world;
  world.vessel = energy::nominal_sample_model(vessel, {});
  world.weather.wind_speed_mps = 4.0;
  world.weather.gust_std_mps = 0.8;
  world.battery_capacity_j = vessel.battery.capacity_j;
  world.battery.draw_capacity = false;
  constexpr double kPhysicsStep = 1.0 / 120.0, kTick = 0.05;
  simulation::VesselPhysics physics(vessel, world, kPhysicsStep, {});
  agent::Pilot pilot(vessel);
  pilot.transit({0.0, 0.0}, {300.0, 0.0});

  std::vector<std::unique_ptr<agent::EnergyForecaster>> forecasters;
  forecasters.push_back(std::make_unique<agent::PhysicsForecaster>(vessel));
  if (!a.model.empty()) {
    forecasters.push_back(agent::forecaster_for(
        std::make_shared<const forecast::ForecastModel>(forecast::read_forecast_model(a.model)),
        vessel));
  }
  for (int tick = 0; tick < 600; ++tick) {  // 30 s at 20 Hz, observed at 10 Hz
    const agent::PilotStep step = pilot.step(physics.state().eta, physics.state().nu, kTick);
    physics.command(step.command.mode,
                    std::span<const double>(step.command.duty.data(), step.command.duty.size()));
    for (int k = 0; k < 6; ++k) physics.step();
    if (tick % 2 == 1) {
      agent::ForecastObservation o;
      o.eta = physics.state().eta;
      o.nu = physics.state().nu;
      o.tau = step.command.tau_achieved;
      o.duty =
          Eigen::Map<const Eigen::VectorXd>(step.command.duty.data(), step.command.duty.size());
      o.power_w = physics.power_w();
      o.curve_power_w = step.command.power_w;
      for (auto& f : forecasters) f->observe(o);
    }
  }
  std::printf("forecast cost: %d steps of %.2f s ahead (%.0f s), %d repeats, one thread\n", a.steps,
              forecasters.front()->step_s(), a.steps * forecasters.front()->step_s(), a.repeats);
  agent::EnergyForecast out;
  for (auto& f : forecasters) {
    f->forecast(pilot, a.steps, out);  // warm: the output's storage
    const double start = thread_cpu_s();
    for (int r = 0; r < a.repeats; ++r) f->forecast(pilot, a.steps, out);
    const double per = (thread_cpu_s() - start) / a.repeats;
    std::printf("  %-12s %8.1f us per forecast (%.2f us per step), %.1f J ahead\n",
                std::string(f->name()).c_str(), 1e6 * per, 1e6 * per / a.steps,
                out.energy_j.empty() ? 0.0 : out.energy_j.back());
  }
}

void add_forecast_bench(CLI::App& app) {
  auto args = std::make_shared<ForecastBenchArgs>();
  CLI::App* c = app.add_subcommand(
      "forecast", "The onboard cost of one energy forecast (physics; and --model's)");
  c->add_option("--model", args->model, "A model file (waverley forecast train) to time too");
  c->add_option("--steps", args->steps, "Steps ahead per forecast")->capture_default_str();
  c->add_option("--repeats", args->repeats, "Forecasts timed")->capture_default_str();
  c->callback([args] { run_forecast_bench(*args); });
}

}  // namespace

WAVERLEY_REGISTER_BENCH("forecast", add_forecast_bench);

}  // namespace waverley::bench
