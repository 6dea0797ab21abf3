// The supervisor's options of `waverley-agent` and `waverley sim`, on the command line (CLI11,
// header-only like forecast_arguments.hpp); each overrides the plan's, which the mission set:
//   --checks belief|paper   --delta-b X   --delta-p Y   --delta-t Z   --delta-r R
//   --low-voltage V   --low-voltage-timer S   --gaussian-survival
#pragma once

#include "waverley/agent/agent.hpp"
#include "waverley/core/enum_names.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace waverley::agent {

struct SupervisorArguments {
  std::string checks;
  std::optional<double> delta_b, delta_p, delta_t, delta_r;
  std::optional<double> low_voltage_v, low_voltage_timer_s;
  bool gaussian_survival = false;

  void add_to(CLI::App& app) {
    app.add_option("--checks", checks,
                   "Override the plan's supervisor checks: belief (a belief that learns, the "
                   "point of safe return, usable energy) or paper (the paper's survival "
                   "functions)")
        ->check(CLI::IsMember({"belief", "paper"}));
    app.add_option("--delta-b", delta_b,
                   "Override the plan's battery threshold, paper checks (< 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--delta-p", delta_p,
                   "Override the plan's replan threshold: paper checks S_p, belief checks "
                   "P(the route fits) (< 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--delta-t", delta_t, "Override the plan's task-skip threshold (< 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--delta-r", delta_r,
                   "Override the plan's safe-return threshold, belief checks: home when P(the "
                   "energy home fits the usable energy left) falls below it (< 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--low-voltage", low_voltage_v,
                   "Low-voltage failsafe in volts: below it for --low-voltage-timer, return home "
                   "(default: off; <= 0 disables; must be above the plan's limit voltage)");
    app.add_option("--low-voltage-timer", low_voltage_timer_s,
                   "Seconds the voltage must stay below --low-voltage before it acts (default 10)")
        ->check(CLI::NonNegativeNumber);
    app.add_flag("--gaussian-survival", gaussian_survival,
                 "Paper checks: survivals from the legs' Gaussians even when the plan has "
                 "scenario energies (the paper's policy)");
  }

  void apply(AgentOptions& o) const {
    if (!checks.empty()) o.checks = core::parse<protocol::SupervisorChecks>(checks);
    o.delta_b = delta_b;
    o.delta_p = delta_p;
    o.delta_t = delta_t;
    o.delta_r = delta_r;
    o.low_voltage_v = low_voltage_v;
    o.low_voltage_timer_s = low_voltage_timer_s;
    if (gaussian_survival) o.use_scenarios = false;
  }
};

}  // namespace waverley::agent
