// `waverley campaign`: outcome campaigns (issue 12). Every run draws a true vessel and weather,
// every policy flies that same draw, and the outputs say how much each collected and how often
// it stranded (campaign/).
#include "campaign_mpi.hpp"
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/report.hpp"
#include "waverley/core/threads.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <chrono>
#include <iostream>

namespace waverley::cli {
namespace {

struct CampaignArguments {
  std::vector<std::string> missions;
  int runs = 100;
  std::string weather = "forecast";
  std::string policies = "fixed-margin,paper,waverley,hindsight";
  std::uint64_t seed = 1;
  int threads = 0;
  double max_duration_s = 7200.0;
  double battery_margin = -1.0;
  std::string forecaster;
  std::string out;
};

void run_campaign_command(const CampaignArguments& a) {
  const auto start = std::chrono::steady_clock::now();
  const CampaignProcesses processes;
  campaign::CampaignOptions o;
  o.runs = a.runs;
  o.weather = campaign_weather(a.weather);
  o.policies = campaign::parse_policies(a.policies, "--policies");
  o.seed = a.seed;
  o.threads = a.threads;
  o.max_duration_s = a.max_duration_s;
  o.battery_margin = a.battery_margin;
  if (!a.forecaster.empty()) o.forecaster.emplace(a.forecaster);
  const std::vector<campaign::NamedMission> missions = load_named_missions(a.missions);
  check_battery_margin(missions, o);
  std::vector<campaign::MissionCampaign> mine;
  try {
    // The bar is rank 0's share: the others' are the same size.
    ProgressBar bar(processes.size() > 1
                        ? "campaign runs (rank 0 of " + std::to_string(processes.size()) + ")"
                        : "campaign runs");
    mine = campaign::run_campaign(missions, processes.share(o),
                                  [&](std::size_t done, std::size_t total) {
                                    if (processes.root()) bar.update(done, total);
                                  });
  } catch (...) {
    processes.abort_all(1);  // the other ranks would wait in the gather for ever
    throw;
  }
  const std::vector<campaign::MissionCampaign> result = processes.gather(std::move(mine));
  if (!processes.root()) return;
  campaign::CampaignTimings timings;
  timings.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timings.processes = processes.size();
  timings.threads = core::resolve_threads(o.threads);
  campaign::write_campaign_outputs(a.out, result, o, &timings);
  // The headline per mission and policy on stdout; everything else is in --out.
  for (const campaign::MissionCampaign& m : result) {
    for (const campaign::PolicySummary& s : campaign::summarise(m)) {
      std::cout << m.name << "  " << campaign::to_string(s.policy) << ": reward " << s.reward.mean
                << " [" << s.reward.ci95.low << ", " << s.reward.ci95.high << "], stranded "
                << s.stranded << "/" << s.runs << " [" << s.stranded_wilson95.low << ", "
                << s.stranded_wilson95.high << "], reward home " << s.reward_home.mean;
      if (s.belief.boundaries > 0) {
        std::cout << ", belief 90 % band held " << s.belief_coverage90 << " of "
                  << s.belief.boundaries << " boundaries";
      }
      std::cout << "\n";
    }
  }
  std::cout << "outputs in " << a.out << "\n";
}

void add_campaign_command(CLI::App& app) {
  const auto [c, args] = add_command<CampaignArguments>(
      app, "campaign",
      "Outcome campaign: fly each mission many times, every policy in the same drawn truth "
      "(vessel, battery, weather, gusts, sensor noise), and report reward and stranding per "
      "policy (runs.csv, summary.json, timings.json, SVG plots in --out); under mpirun -np N the "
      "runs are split over the ranks with the same outputs",
      run_campaign_command);
  c->add_option("--mission", args->missions, "Mission files (native JSON or GeoJSON)")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--runs", args->runs, "Runs per mission")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_weather_option(*c, args->weather);
  c->add_option("--policies", args->policies,
                "Comma-separated policies: fixed-margin (today's practice), paper, waverley, "
                "hindsight (planned knowing the truth)")
      ->capture_default_str();
  c->add_option("--seed", args->seed, "Campaign seed: run r's truth is a function of (seed, r)")
      ->capture_default_str();
  c->add_option("--threads", args->threads, "Worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  c->add_option("--max-duration", args->max_duration_s,
                "Mission time limit in seconds; a vehicle still out then is stranded")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_battery_margin_option(*c, args->battery_margin);
  c->add_option("--forecaster", args->forecaster,
                "The waverley policy's onboard forecaster for forecast-triggered recourse: "
                "physics, persistence or a model file (default: none; the other policies fly "
                "without). The same --seed without it flies the same truths");
  c->add_option("--out", args->out, "Output directory (created)")->required();
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("campaign", add_campaign_command);

}  // namespace waverley::cli
