// `waverley-bench belief`: what the onboard belief costs (issue 26: one update within 1 ms at
// 128 worlds x 30 legs). A route of `--legs` legs in `--worlds` worlds (each world's legs a
// random factor of a base leg, its wind random), a third of the legs flown as evidence and the
// anemometer's wind observed; then, from the middle of the next leg, timed by the thread's CPU
// clock over `--repeats`: the supervisor's evaluation (remaining route, its 90 % band, P(fit),
// P(safe return)), a leg's evidence added, and a replan request's report.
#include "bench_commands.hpp"
#include "waverley/agent/mission_belief.hpp"
#include "waverley/energy_model/random.hpp"

#include <cmath>
#include <memory>

#include <cstdio>

namespace waverley::bench {
namespace {

struct BeliefBenchArgs {
  int worlds = 128;
  int legs = 30;
  int repeats = 2000;
};

agent::BeliefRoute random_route(int worlds, int legs) {
  energy::Rng rng(7, 0);
  agent::BeliefRoute r;
  r.legs.resize(static_cast<std::size_t>(legs));
  for (int i = 0; i < worlds; ++i) {
    r.worlds.push_back(i);
    r.wind.emplace_back(3.0 + 0.6 * rng.normal(), 0.6 * rng.normal());
    const double world = std::exp(0.08 * rng.normal());
    for (agent::BeliefLeg& leg : r.legs) {
      const double e = 4000.0 * world * std::exp(0.05 * rng.normal());
      leg.energy_j.push_back(e);
      leg.home_j.push_back(0.8 * e);
    }
  }
  return r;
}

// Seconds of thread CPU per call of f, over `repeats` calls.
template <typename F>
double per_call_s(int repeats, F f) {
  const double start = thread_cpu_s();
  for (int k = 0; k < repeats; ++k) f();
  return (thread_cpu_s() - start) / repeats;
}

void run_belief_bench(const BeliefBenchArgs& a) {
  agent::MissionBelief belief;
  belief.set_route(random_route(a.worlds, a.legs));
  const int flown = a.legs / 3;
  for (int leg = 0; leg < flown; ++leg) belief.leg_completed(leg, 4400.0);
  belief.observe_wind({4.0, 1.0});
  agent::BeliefQuery q;
  q.leg = flown;
  q.leg_fraction = 0.5;
  q.leg_energy_j = 2500.0;
  q.usable_j = 4400.0 * a.legs;
  q.usable_std_j = 1500.0;
  double sink = 0.0;
  const double evaluate = per_call_s(a.repeats, [&] { sink += belief.evaluate(q).p_fit; });
  agent::MissionBelief learning = belief;
  const double evidence = per_call_s(a.repeats, [&] { learning.leg_completed(flown, 4400.0); });
  const double report = per_call_s(a.repeats, [&] { sink += belief.report(q).energy_scale; });
  const agent::BeliefSummary s = belief.evaluate(q);
  std::printf("belief cost: %d worlds x %d legs, %d flown, %d repeats, one thread\n", a.worlds,
              a.legs, flown, a.repeats);
  std::printf("  evaluation (remaining, 90 %% band, P(fit), P(home)) %8.1f us\n", 1e6 * evaluate);
  std::printf("  a leg's evidence                                    %8.1f us\n", 1e6 * evidence);
  std::printf("  a replan request's report                           %8.1f us\n", 1e6 * report);
  // (sink keeps the timed calls from being optimised away)
  std::printf("  (remaining %.0f J [%.0f, %.0f], P(fit) %.4f, ESS %.1f, scale %.3f%s)\n",
              s.remaining_mean_j, s.remaining_p05_j, s.remaining_p95_j, s.p_fit, s.ess,
              s.scale_mean, sink > 0.0 ? "" : " ");
}

void add_belief_bench(CLI::App& app) {
  auto args = std::make_shared<BeliefBenchArgs>();
  CLI::App* c = app.add_subcommand(
      "belief", "The onboard belief's CPU per update at --worlds x --legs (issue 26: 1 ms)");
  c->add_option("--worlds", args->worlds, "Worlds")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  c->add_option("--legs", args->legs, "Legs of the route")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  c->add_option("--repeats", args->repeats, "Calls timed per figure")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->callback([args] { run_belief_bench(*args); });
}

WAVERLEY_REGISTER_BENCH("belief", add_belief_bench);

}  // namespace
}  // namespace waverley::bench
