// waverley-agent: the onboard program. Fetches its plan from the planning server, then runs the
// GNC loop, energy monitor and supervisor at the control rate against the vehicle (--sim: the
// simulated vessel), sending telemetry at 1 Hz and asking for replans over the link. Events are
// printed as JSON lines on stdout as they happen, the summary at the end.
// Exit status: 0 when the mission ran (the summary says how it ended), 2 for bad arguments or a
// refused plan, 1 otherwise.
#include "agent_arguments.hpp"
#include "plan_fetch.hpp"
#include "waverley/agent/agent_log.hpp"
#include "waverley/agent/range_limited_link.hpp"
#include "waverley/protocol/command_line.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/plant.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

namespace {

std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

void print(const nlohmann::json& j) {
  std::cout << j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << std::endl;
}

int run(const waverley::agent::AgentArguments& a) {
  using namespace waverley;
  if (!a.sim) {
    throw Error(ErrorCode::kUnsupported,
                "this build has no hardware driver: run with --sim (the simulated vessel)",
                "--sim");
  }
  const protocol::Vessel vessel =
      protocol::parse_vessel(protocol::default_vessel_resolver(".")(a.vessel));
  agent::HttpShoreLink http(a.link_options());
  // Simulated Wi-Fi: beyond the range nothing reaches the shore (the real radio does this).
  agent::RangeLimitedLink link(http, Eigen::Vector2d::Zero(), a.shore_range_m);

  const nlohmann::json document =
      agent::fetch_first_plan(link, a.plan_timeout_s, 2.0, [](const std::string& note) {
        print({{"note", note}});
      });
  const agent::OnboardPlan plan = agent::parse_onboard_plan(document);
  std::vector<std::string> ids;
  for (const auto& t : plan.tasks) ids.push_back(t.id);
  print({{"kind", "plan_received"},
         {"plan_version", plan.plan_version},
         {"tasks", ids},
         {"energy_mean_j", plan.energy_mean_j}});

  simulation::SimulatedPlant plant(vessel, a.plant_options(plan));
  std::optional<agent::AgentLog> log;
  if (!a.log_dir.empty()) log.emplace(a.log_dir, static_cast<int>(vessel.thrusters.size()));
  agent::Agent onboard(vessel, document, plant, link, a.agent_options(), log ? &*log : nullptr);
  onboard.set_event_sink(print);
  std::unique_ptr<agent::EnergyForecaster> forecaster;
  if (const auto choice = a.forecast.choice()) {
    forecaster = choice->make(vessel);
    onboard.set_forecaster(forecaster.get());
  }

  agent::RunOptions run = a.run_options();
  run.stop_requested = &g_stop;
  agent::run_agent(onboard, run);
  // Whatever the shore has not acknowledged yet gets a last chance (in range or not).
  if (!link.flush(10.0)) {
    print({{"note", "telemetry not delivered"}, {"samples", link.telemetry_backlog()}});
  }
  nlohmann::json summary = onboard.summary().to_json();
  summary["mission"] = a.mission;
  summary["vehicle"] = a.vehicle;
  if (log) {
    log->summary(summary);
    summary["logs"] = a.log_dir;
  }
  std::cout << summary.dump(2) << std::endl;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "waverley-agent: the onboard agent. Follows the vehicle's plan from the planning server "
      "with LOS guidance, PID autopilot and DP, thrust allocation and an EKF; measures the energy "
      "it spends and lets the supervisor continue, skip a task, ask for a replan (holding "
      "position), return home or cut power."};
  waverley::agent::AgentArguments args;
  args.add_to(app);
  waverley::add_version_flag(app, "waverley-agent");
  if (const auto code = waverley::parse_command_line(app, argc, argv)) return *code;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return run(args);
  } catch (const waverley::Error& e) {
    std::cerr << "error: " << (e.field().empty() ? "" : e.field() + ": ") << e.what() << '\n';
    const auto code = e.code();
    return code == waverley::ErrorCode::kInternal ? 1 : 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << '\n';
    return 1;
  }
}
