// `waverley tune`: threshold tuning (issue 12, part 3). COBYLA over the waverley policy's
// thresholds (and the planner's risk level) maximising the campaign's mean reward subject to the
// stranded rate, on fixed seeds, then the defaults and the tuned point flown again on fresh
// seeds; writes a planner block a mission can include (campaign/README.md, "Threshold tuning").
#include "commands.hpp"
#include "mission_loading.hpp"
#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/tune.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>

namespace waverley::cli {
namespace {

struct TuneArguments {
  std::vector<std::string> missions;
  int runs = 50;
  double max_stranded = 0.05;
  std::string params = "delta_b,delta_p,delta_t";
  std::uint64_t seed = 1;
  int validation_runs = 0;
  int max_evaluations = 30;
  int threads = 0;
  std::string weather = "forecast";
  double battery_margin = -1.0;
  std::string out;
};

nlohmann::json parameters_json(const campaign::TuneParameters& p,
                               const std::vector<campaign::TuneParameter>& tuned) {
  nlohmann::json j = nlohmann::json::object();
  for (campaign::TuneParameter t : tuned) j[std::string(to_string(t))] = get(p, t);
  return j;
}

nlohmann::json evaluation_json(const campaign::TuneEvaluation& e) {
  return {{"mean_reward", e.mean_reward}, {"stranded_rate", e.stranded_rate}, {"runs", e.runs}};
}

nlohmann::json figures_json(const campaign::CampaignFigures& f) {
  return {{"runs", f.evaluation.runs},
          {"mean_reward", f.evaluation.mean_reward},
          {"reward_ci95", {f.reward.ci95.low, f.reward.ci95.high}},
          {"stranded", f.stranded},
          {"stranded_rate", f.evaluation.stranded_rate},
          {"stranded_wilson95", {f.stranded_wilson95.low, f.stranded_wilson95.high}}};
}

std::string describe(const campaign::TuneParameters& p,
                     const std::vector<campaign::TuneParameter>& tuned) {
  std::string s;
  for (campaign::TuneParameter t : tuned) {
    if (!s.empty()) s += ' ';
    s += std::string(to_string(t)) + " " + std::to_string(get(p, t));
  }
  return s;
}

void run_tune_command(const TuneArguments& a) {
  const auto start_time = std::chrono::steady_clock::now();
  const std::vector<campaign::TuneParameter> tuned =
      campaign::parse_tune_parameters(a.params, "--params");
  const std::vector<campaign::NamedMission> missions = load_named_missions(a.missions);
  campaign::TuneOptions options;
  options.max_stranded_rate = a.max_stranded;
  options.max_evaluations = a.max_evaluations;
  std::string why;
  if (!options.IsValid(&why)) {
    throw Error(ErrorCode::kInvalidField, why,
                why.rfind("max_evaluations", 0) == 0 ? "--max-evaluations" : "--max-stranded");
  }

  campaign::CampaignOptions tuning;
  tuning.runs = a.runs;
  tuning.seed = a.seed;
  tuning.threads = a.threads;
  tuning.weather = campaign_weather(a.weather);
  tuning.battery_margin = a.battery_margin;
  check_battery_margin(missions, tuning);
  // Fresh runs: a different campaign seed draws different truths (truth.hpp hashes it).
  campaign::CampaignOptions validation = tuning;
  validation.seed = a.seed + 1;
  validation.runs = a.validation_runs > 0 ? a.validation_runs : a.runs;

  std::cerr << "tune: the missions' own settings on the tuning runs\n";
  const campaign::CampaignFigures defaults = campaign::waverley_figures(missions, tuning);
  const campaign::TuneParameters start =
      campaign::start_parameters(missions.front().mission.planner, tuned);
  // When the start is the missions' own settings its campaign is the defaults': not flown twice.
  bool start_is_defaults = true;
  for (const campaign::NamedMission& m : missions) {
    const campaign::TuneParameters own = campaign::mission_parameters(m.mission.planner);
    for (campaign::TuneParameter t : tuned) {
      start_is_defaults = start_is_defaults && get(own, t) == get(start, t);
    }
  }
  const bool alpha_tuned =
      std::find(tuned.begin(), tuned.end(), campaign::TuneParameter::kAlpha) != tuned.end();
  for (const campaign::NamedMission& m : missions) {
    start_is_defaults =
        start_is_defaults &&
        (!alpha_tuned || m.mission.planner.risk.mode == campaign::tuned_risk_mode(missions));
  }
  const campaign::TuneObjective flown = campaign::campaign_objective(missions, tuned, tuning);
  const campaign::TuneObjective objective = [&](const campaign::TuneParameters& p) {
    bool at_start = start_is_defaults;
    for (campaign::TuneParameter t : tuned) at_start = at_start && get(p, t) == get(start, t);
    return at_start ? defaults.evaluation : flown(p);
  };
  const campaign::TuneResult result = campaign::tune(
      objective, start, campaign::default_bounds(tuned), options,
      [&](const campaign::TuneRecord& r, int k, int max) {
        std::cerr << "tune: evaluation " << k << "/" << max << ": " << describe(r.parameters, tuned)
                  << ": reward " << r.evaluation.mean_reward << ", stranded "
                  << r.evaluation.stranded_rate << (r.feasible ? "" : " (infeasible)") << "\n";
      });

  const protocol::RiskMode mode = campaign::tuned_risk_mode(missions);
  nlohmann::json doc;
  nlohmann::json tuning_json = {
      {"status", std::string(to_string(result.status))},
      {"parameters",
       [&] {
         std::vector<std::string> names;
         for (campaign::TuneParameter t : tuned) names.emplace_back(to_string(t));
         return names;
       }()},
      {"max_stranded_rate", a.max_stranded},
      {"runs", a.runs},
      {"seed", a.seed},
      {"evaluations", result.history.size()},
      {"start", parameters_json(start, tuned)},
      {"defaults", {{"tuning_seeds", evaluation_json(defaults.evaluation)}}}};
  nlohmann::json history = nlohmann::json::array();
  for (const campaign::TuneRecord& r : result.history) {
    history.push_back({{"parameters", parameters_json(r.parameters, tuned)},
                       {"evaluation", evaluation_json(r.evaluation)},
                       {"feasible", r.feasible}});
  }
  tuning_json["history"] = history;

  std::cerr << "tune: validation on fresh runs (seed " << validation.seed << ")\n";
  const campaign::CampaignFigures defaults_validation =
      campaign::waverley_figures(missions, validation);
  tuning_json["defaults"]["validation"] = figures_json(defaults_validation);
  if (result.best) {
    doc = campaign::tuned_planner_block(result.best->parameters, tuned, mode);
    const campaign::CampaignFigures tuned_validation = campaign::waverley_figures(
        campaign::apply_parameters(missions, result.best->parameters, tuned), validation);
    tuning_json["tuned"] = {{"tuning_seeds", evaluation_json(result.best->evaluation)},
                            {"validation", figures_json(tuned_validation)}};
    tuning_json["validation_seed"] = validation.seed;
    tuning_json["validation_runs"] = validation.runs;
    std::cout << "tuned (" << to_string(result.status) << ", " << result.history.size()
              << " evaluations): " << describe(result.best->parameters, tuned) << "\n";
    std::cout << "tuning runs:     defaults reward " << defaults.evaluation.mean_reward
              << ", stranded " << defaults.evaluation.stranded_rate << "; tuned reward "
              << result.best->evaluation.mean_reward << ", stranded "
              << result.best->evaluation.stranded_rate << "\n";
    const auto line = [](const char* name, const campaign::CampaignFigures& f) {
      std::cout << "  " << name << " reward " << f.evaluation.mean_reward << " ["
                << f.reward.ci95.low << ", " << f.reward.ci95.high << "], stranded " << f.stranded
                << "/" << f.evaluation.runs << " [" << f.stranded_wilson95.low << ", "
                << f.stranded_wilson95.high << "]\n";
    };
    // The search starts from the missions' values but need not revisit them (a disabled check
    // starts at 0.5; a tuned alpha changes the risk mode), so it can end below them: say so.
    const bool beats_defaults =
        result.best->evaluation.mean_reward >= defaults.evaluation.mean_reward;
    tuning_json["tuned_at_least_defaults"] = beats_defaults;
    if (!beats_defaults && defaults.evaluation.stranded_rate <= a.max_stranded) {
      std::cout << "note: the tuned point collects less than the missions' own settings on the "
                   "tuning runs; keep those\n";
    }
    std::cout << "validation runs (seed " << validation.seed << "):\n";
    line("defaults", defaults_validation);
    line("tuned   ", tuned_validation);
  } else {
    // Nothing to recommend: the block is empty, so including it changes nothing.
    doc = {{"planner", nlohmann::json::object()}};
    tuning_json["validation_seed"] = validation.seed;
    tuning_json["validation_runs"] = validation.runs;
    std::cout << "infeasible: no point evaluated had a stranded rate <= " << a.max_stranded << " ("
              << result.history.size() << " evaluations); the planner block is empty\n";
  }
  tuning_json["wall_s"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
  doc["tuning"] = tuning_json;

  std::ofstream out(a.out);
  if (!(out << doc.dump(2) << "\n")) {
    throw Error(ErrorCode::kInvalidField, "cannot write \"" + a.out + "\"", "--out");
  }
  std::cout << "planner block in " << a.out << "\n";
}

void add_tune_command(CLI::App& app) {
  const auto [c, args] = add_command<TuneArguments>(
      app, "tune",
      "Threshold tuning: maximise the waverley policy's mean reward over a campaign subject to "
      "a stranded rate of at most --max-stranded (COBYLA on fixed seeds), validate on fresh "
      "seeds, and write a planner block a mission can include (--out)",
      run_tune_command);
  c->add_option("--mission", args->missions, "Mission files (native JSON or GeoJSON)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--runs", args->runs, "Tuning runs per mission (the same runs every evaluation)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--max-stranded", args->max_stranded,
                "The largest stranded rate allowed, pooled over the missions' runs")
      ->required()
      ->check(CLI::Range(0.0, 1.0));
  c->add_option("--params", args->params,
                "Comma-separated parameters to tune: delta_b, delta_p, delta_t (in [0, 1]; 0 "
                "switches a check off) and alpha (in [0.001, 0.5]; plans with risk mode "
                "scenarios unless every mission chose gaussian)")
      ->capture_default_str();
  c->add_option("--seed", args->seed, "Campaign seed of the tuning runs; validation flies seed + 1")
      ->capture_default_str();
  c->add_option("--validation-runs", args->validation_runs,
                "Validation runs per mission on fresh seeds (0: as --runs)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--max-evaluations", args->max_evaluations,
                "Campaigns the optimiser may fly (each --runs runs per mission)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--threads", args->threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_weather_option(*c, args->weather);
  add_battery_margin_option(*c, args->battery_margin);
  c->add_option("--out", args->out, "Output JSON file: {\"planner\": {...}, \"tuning\": {...}}")
      ->required();
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("tune", add_tune_command);

}  // namespace waverley::cli
