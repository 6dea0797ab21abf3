// The forecast-triggered recourse options of `waverley-agent` and `waverley sim`, on the
// command line (CLI11, header-only like protocol/command_line.hpp):
//   --forecaster physics|persistence|MODEL.json   (default: none)
//   --forecast-horizon S   --forecast-period S
//   --forecast-delta-b X   --forecast-delta-p Y   (default: the measured thresholds)
//   --forecast-delta-t Z                          (default: off; supervisor.hpp says why)
#pragma once

#include "waverley/agent/agent.hpp"
#include "waverley/agent/forecaster_choice.hpp"

#include <CLI/CLI.hpp>

#include <optional>
#include <string>

namespace waverley::agent {

struct ForecastArguments {
  std::string forecaster;
  double horizon_s = AgentOptions{}.forecast_horizon_s;
  double period_s = AgentOptions{}.forecast_period_s;
  std::optional<double> delta_b, delta_p, delta_t;

  void add_to(CLI::App& app) {
    app.add_option("--forecaster", forecaster,
                   "Forecast-triggered recourse: physics (the planner's model), persistence, or a "
                   "model file from `waverley forecast train` (default: none)");
    app.add_option("--forecast-horizon", horizon_s,
                   "Seconds ahead the forecast checks look (to the leg's end when sooner)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--forecast-period", period_s, "Seconds between forecasts")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_option("--forecast-delta-b", delta_b,
                   "Battery threshold on the forecast (default: --delta-b's; < 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--forecast-delta-p", delta_p,
                   "Replan threshold on the forecast (default: --delta-p's; < 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
    app.add_option("--forecast-delta-t", delta_t,
                   "Task-skip threshold on the forecast (default: off; < 0 disables)")
        ->check(CLI::Range(-1.0, 1.0));
  }

  void apply(AgentOptions& o) const {
    o.forecast_horizon_s = horizon_s;
    o.forecast_period_s = period_s;
    o.forecast_delta_b = delta_b;
    o.forecast_delta_p = delta_p;
    o.forecast_delta_t = delta_t;
  }

  // The chosen forecaster, read once; none without --forecaster.
  std::optional<ForecasterChoice> choice() const {
    if (forecaster.empty()) return std::nullopt;
    return ForecasterChoice(forecaster);
  }
};

}  // namespace waverley::agent
