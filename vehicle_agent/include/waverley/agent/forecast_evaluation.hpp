// Forecasters evaluated on agent logs as the paper evaluates its hybrid (SPEC §6), and past it:
// each log is replayed at the forecasters' step, every forecaster observing every row; from an
// origin every `origin_every_s` (after `feed_in_s` of observations) each forecasts the energy
// ahead, flying a pilot copy set to the logged manoeuvre (a transit's segment, a hold's pose),
// (its controllers replayed on the logged estimates since the manoeuvre began),
// and the forecast is compared with the energy the log then records, at each horizon, for as
// long as the manoeuvre lasts. The planner's belief about the same energy, sigma_E(t), is the
// relative spread of the plan's leg (std / mean, from plans.jsonl) times the energy the vehicle
// drew over t: errors are reported both in joules and in units of it. And per task leg: the
// leg's whole energy as forecast when it starts, against what it took.
#pragma once

#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/forecast/reliable_horizon.hpp"
#include "waverley/protocol/vessel.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

struct ForecastEvaluationOptions {
  std::vector<double> horizons_s = {0.1, 0.5, 1, 2, 5, 10, 15, 20, 30, 45, 60};  // increasing
  double origin_every_s = 1.0;                                                   // > 0
  double feed_in_s = 5.0;  // >= 0: observations before a log's first origin
  bool IsValid(std::string* error) const;
};

// What one forecaster did at one horizon, over every origin that reached it.
struct HorizonEvaluation {
  double horizon_s = 0.0;
  std::vector<double> error_j;     // actual - forecast energy over the horizon
  std::vector<double> actual_j;    // the energy the vehicle drew over it
  std::vector<double> normalised;  // error / sigma_E(t), where the plan gives sigma
};

struct ForecasterEvaluation {
  std::string forecaster;
  std::vector<HorizonEvaluation> horizons;  // as options.horizons_s
  double forecast_cpu_s = 0.0;              // spent in forecast() (the onboard cost)
  long forecasts = 0;
  long forecast_steps = 0;  // steps flown ahead, over all forecasts
  // Per task leg (each transit the log holds from its start to its end, after the feed-in): the
  // energy of the whole leg as forecast at its start (to the pilot copy's arrival; a forecaster
  // that knows no arrival, at the leg's real duration), against the energy the leg took.
  std::vector<double> leg_error_j, leg_actual_j;
};

// The figures of one horizon: bias and RMSE of the error, its central 95 % band, the RMSE as a
// fraction of the mean energy drawn, and the skill over persistence and physics at the same
// origins (1 - RMSE / their RMSE; NaN when that forecaster was not evaluated).
struct HorizonFigures {
  double horizon_s = 0.0;
  long samples = 0;
  double bias_j = 0.0, rmse_j = 0.0, band_low_j = 0.0, band_high_j = 0.0;
  double relative_rmse = 0.0;
  double skill_vs_persistence = 0.0, skill_vs_physics = 0.0;
  // The errors in units of the planner's sigma_E(t): the largest of |2.5 %| and |97.5 %|
  // quantiles, and of |25 %| and |75 %| (what the reliable horizon compares with 1.96 and
  // 0.674); NaN without a plan's sigma.
  double sigma_band_95 = 0.0, sigma_band_50 = 0.0;
};

struct ForecasterFigures {
  std::string forecaster;
  std::vector<HorizonFigures> horizons;
  // By the paper's definition on errors in units of the planner's sigma_E(t); absent when no
  // plan gave a sigma.
  std::optional<forecast::ReliableHorizon> reliable_95, reliable_50;
  double cpu_us_per_step = 0.0;  // forecast() CPU time per step flown ahead
  // The integrated energy per task leg: legs, bias and RMSE (J), RMSE over the mean leg energy.
  long legs = 0;
  double leg_bias_j = 0.0, leg_rmse_j = 0.0, leg_relative_rmse = 0.0;
};

std::vector<ForecasterFigures> summarise(const std::vector<ForecasterEvaluation>& evaluations);

// Throws waverley::Error naming the log for a log without the columns a replay needs.
std::vector<ForecasterEvaluation> evaluate_forecasters(
    const std::vector<std::string>& logs, const protocol::Vessel& vessel,
    const std::vector<EnergyForecaster*>& forecasters, const ForecastEvaluationOptions& options,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace waverley::agent
