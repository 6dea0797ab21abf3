// `waverley plan`: energy matrix -> TOP solver -> plan JSON (per vehicle: ordered tasks, leg
// mean/std, totals and both risk figures).
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/planner/plan.hpp"
#include "waverley/protocol/error.hpp"

namespace waverley::cli {
namespace {

struct PlanArguments {
  MissionArguments mission;
  std::optional<double> time_limit_s, alpha;
  std::optional<std::string> risk;
  std::string out;
};

void run_plan(const PlanArguments& a) {
  protocol::Mission mission = a.mission.load();
  protocol::PlannerOptions& p = mission.planner;
  if (a.time_limit_s) p.time_limit_s = *a.time_limit_s;
  if (a.alpha) p.risk.alpha = *a.alpha;
  if (a.risk) {
    p.risk.mode = *a.risk == "gaussian"    ? protocol::RiskMode::kGaussian
                  : *a.risk == "scenarios" ? protocol::RiskMode::kScenarios
                                           : protocol::RiskMode::kExpected;
  }
  planner::Plan plan;
  {
    ProgressBar bar("energy legs");
    plan = planner::plan_mission(
        mission, [&](std::size_t done, std::size_t total) { bar.update(done, total); });
  }
  write_document(planner::to_json(plan).dump(2) + "\n", a.out);
}

void add_plan_command(CLI::App& app) {
  const auto [c, args] = add_command<PlanArguments>(
      app, "plan",
      "Plan a mission: Monte Carlo energy matrix, then team orienteering within each "
      "vehicle's budget; prints the routes as JSON",
      run_plan);
  args->mission.add_to(*c);
  c->add_option("--time-limit", args->time_limit_s, "Solver time limit (s)")
      ->check(CLI::PositiveNumber);
  c->add_option("--risk", args->risk,
                "Risk model: expected (plan on means, as the paper), gaussian (mean + z sigma), "
                "scenarios (empirical chance constraint)")
      ->check(CLI::IsMember({"expected", "gaussian", "scenarios"}));
  c->add_option("--alpha", args->alpha, "Largest allowed P(route energy > budget)")
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--out", args->out, "Write the JSON here instead of stdout");
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("plan", add_plan_command);

}  // namespace waverley::cli
