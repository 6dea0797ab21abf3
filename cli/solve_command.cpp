// `waverley solve INSTANCE [--time-limit S] [--seed N] [--threads T]`: the TOP solver on a
// benchmark or matrix file; prints one JSON object
// {"reward": R, "routes": [[...], ...], "seconds": S, "status": "..."}.
#include <nlohmann/json.hpp>

#include <iostream>

#include "commands.hpp"
#include "solve_instance.hpp"
#include "waverley/planner/solve_json.hpp"

namespace waverley::cli {
namespace {

struct SolveArgs {
  std::string instance;
  double time_limit = 2.0;
  std::uint64_t seed = 1;
  int threads = 0;
};

void run_solve(const SolveArgs& args) {
  solver::Problem problem = load_solve_instance(args.instance);
  solver::SolverOptions options;
  options.time_limit_seconds = args.time_limit;
  options.seed = args.seed;
  options.threads = args.threads;
  // The same document POST /v1/solve answers.
  const nlohmann::ordered_json out = planner::to_json(planner::solve_instance(problem, options));
  const std::string text = out.dump();  // complete before the first byte goes out
  std::cout << text << "\n";
}

void add_solve_command(CLI::App& app) {
  const auto [cmd, args] = add_command<SolveArgs>(
      app, "solve", "Solve a team orienteering instance (Chao .txt or matrix .json); prints JSON",
      run_solve);
  cmd->add_option("instance", args->instance, "instance file (.txt Chao/OP format or .json)")
      ->required();
  cmd->add_option("--time-limit", args->time_limit, "wall-clock limit in seconds (default 2)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", args->seed, "random seed (default 1)");
  cmd->add_option("--threads", args->threads, "worker threads, 0 = all cores (default 0)")
      ->check(CLI::NonNegativeNumber);
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("solve", add_solve_command);

}  // namespace waverley::cli
