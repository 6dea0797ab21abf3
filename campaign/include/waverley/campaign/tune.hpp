// Threshold tuning (issue 12, part 3): the waverley policy's supervisor thresholds (delta_b,
// delta_p, delta_t) and the planner's risk level (alpha) chosen by derivative-free optimisation
// (NLopt's COBYLA) of the mean reward over a campaign, subject to a stranded rate of at most P,
// every evaluation flying the same runs (common random numbers). The optimiser sees only a
// black-box evaluation, so it is tested without flights; the campaign-backed evaluation is
// separate.
#pragma once

#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/statistics.hpp"
#include "waverley/core/enum_names.hpp"
#include "waverley/protocol/mission.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace waverley::campaign {

enum class TuneParameter { kDeltaB, kDeltaP, kDeltaT, kAlpha };
inline constexpr core::EnumName<TuneParameter> kTuneParameterNames[] = {
    {TuneParameter::kDeltaB, "delta_b"},
    {TuneParameter::kDeltaP, "delta_p"},
    {TuneParameter::kDeltaT, "delta_t"},
    {TuneParameter::kAlpha, "alpha"}};
constexpr const auto& enum_names(TuneParameter) { return kTuneParameterNames; }
inline std::string_view to_string(TuneParameter p) { return core::name_of(p); }
// Comma-separated names ("delta_b,alpha"); throws waverley::Error naming `field` for an unknown
// one, one named twice or an empty list.
std::vector<TuneParameter> parse_tune_parameters(const std::string& list, const std::string& field);

// A point of the search: the planner settings the waverley policy flies with (a negative
// threshold disables its check, as in protocol::PlannerOptions).
struct TuneParameters {
  double delta_b = 0.5, delta_p = 0.85, delta_t = -1.0;
  double alpha = 0.05;
};
double get(const TuneParameters& p, TuneParameter which);
void set(TuneParameters& p, TuneParameter which, double value);

// What one evaluation measured.
struct TuneEvaluation {
  double mean_reward = 0.0;
  double stranded_rate = 0.0;  // in [0, 1]
  // The runs behind stranded_rate, when it is a count over runs (a step function of the
  // parameters); 0 for a continuous rate. The constraint given to COBYLA uses it (tune()).
  std::size_t runs = 0;
};
using TuneObjective = std::function<TuneEvaluation(const TuneParameters&)>;

// The box one parameter is searched in. The search runs in coordinates scaled to [0, 1] per
// parameter, logarithmic when log_scale (alpha's range spans orders of magnitude).
struct TuneBound {
  TuneParameter parameter = TuneParameter::kDeltaB;
  double low = 0.0, high = 1.0;
  bool log_scale = false;
};
// The documented bounds of each parameter: delta_b, delta_p, delta_t in [0, 1] (0 is a check
// switched off in effect: a survival probability is never below 0, so the tuner needs no
// separate "off" and never writes a negative threshold); alpha in [0.001, 0.5], log-scaled.
TuneBound default_bound(TuneParameter p);
std::vector<TuneBound> default_bounds(const std::vector<TuneParameter>& params);

struct TuneOptions {
  double max_stranded_rate = 0.05;  // P, in [0, 1]: the constraint stranded_rate <= P
  int max_evaluations = 30;         // of the objective, >= 1 (each a campaign when flown)
  // Stop when a step moves every parameter by less than this fraction of its range, in (0, 1).
  double tolerance = 0.01;
  // The first simplex's size as a fraction of each range, in (0, 1]: large, because the
  // campaign's figures are step functions of the thresholds and a small simplex sees no step.
  double initial_step = 0.25;

  bool IsValid(std::string* error) const;
};

enum class TuneStatus {
  kConverged,       // COBYLA's step fell below the tolerance
  kMaxEvaluations,  // stopped at max_evaluations
  kInfeasible,      // no point evaluated met the constraint (best is empty)
};
inline constexpr core::EnumName<TuneStatus> kTuneStatusNames[] = {
    {TuneStatus::kConverged, "converged"},
    {TuneStatus::kMaxEvaluations, "max_evaluations"},
    {TuneStatus::kInfeasible, "infeasible"}};
constexpr const auto& enum_names(TuneStatus) { return kTuneStatusNames; }
inline std::string_view to_string(TuneStatus s) { return core::name_of(s); }

struct TuneRecord {
  TuneParameters parameters;
  TuneEvaluation evaluation;
  bool feasible = false;  // stranded_rate <= max_stranded_rate
};

struct TuneResult {
  TuneStatus status = TuneStatus::kConverged;
  // The feasible point of highest mean reward in the history (the earliest of equals), not
  // COBYLA's last iterate, which may sit just outside the constraint.
  std::optional<TuneRecord> best;
  std::vector<TuneRecord> history;  // every evaluation, in order
};

// Called after each evaluation with its record, its number (1-based) and max_evaluations.
using TuneProgress = std::function<void(const TuneRecord&, int evaluation, int max_evaluations)>;

// Maximises evaluate(x).mean_reward subject to evaluate(x).stranded_rate <= P over the box
// `bounds` (the parameters not in bounds stay as in `start`), from `start` clamped into the box.
// The constraint COBYLA sees, for a rate over n runs, is the stranded count less the count
// allowed (floor(P n)) less half a run, over n: a step function whose value is never 0, -1/(2n)
// or less when feasible and +1/(2n) or more when not, so COBYLA's linear model between a
// feasible and an infeasible vertex puts the boundary halfway between the counts rather than
// on the infeasible side; for a continuous rate (runs 0) it is rate - P. Throws
// std::invalid_argument for invalid options or bounds (empty, reversed, a parameter twice,
// log-scaled through 0); exceptions from `evaluate` propagate.
TuneResult tune(const TuneObjective& evaluate, const TuneParameters& start,
                const std::vector<TuneBound>& bounds, const TuneOptions& options,
                const TuneProgress& progress = {});

// The missions' own settings as a point (the first mission's; a tuned threshold that is
// disabled there starts at kDisabledThresholdStart).
inline constexpr double kDisabledThresholdStart = 0.5;
TuneParameters mission_parameters(const protocol::PlannerOptions& planner);
TuneParameters start_parameters(const protocol::PlannerOptions& planner,
                                const std::vector<TuneParameter>& tuned);

// The risk mode a tuned alpha is planned with: alpha acts only under gaussian or scenarios, so
// gaussian when every mission chose it, else scenarios (the product's scenario survival).
protocol::RiskMode tuned_risk_mode(const std::vector<NamedMission>& missions);

// The missions with the tuned parameters set (and, when alpha is tuned, the risk mode).
std::vector<NamedMission> apply_parameters(const std::vector<NamedMission>& missions,
                                           const TuneParameters& p,
                                           const std::vector<TuneParameter>& tuned);

// The waverley policy's campaign over `missions` (options.policies is replaced by waverley
// alone): mean reward the mean over missions of each mission's mean, stranded rate pooled over
// every run (runs = all runs).
struct CampaignFigures {
  TuneEvaluation evaluation;
  MeanEstimate reward;         // pooled over every run of every mission
  std::size_t stranded = 0;    // of evaluation.runs
  Interval stranded_wilson95;  // of the pooled rate
  std::vector<MissionCampaign> campaigns;
};
CampaignFigures waverley_figures(const std::vector<NamedMission>& missions,
                                 const CampaignOptions& options,
                                 const CampaignProgress& progress = {});

// The campaign-backed evaluation: the missions with the point applied, flown on
// options.seed's runs every time (common random numbers).
TuneObjective campaign_objective(std::vector<NamedMission> missions,
                                 std::vector<TuneParameter> tuned, CampaignOptions options);

// {"planner": {...}}: the tuned keys, and with alpha the risk block {"mode", "alpha"}, as a
// mission's planner block takes them.
nlohmann::json tuned_planner_block(const TuneParameters& p, const std::vector<TuneParameter>& tuned,
                                   protocol::RiskMode risk_mode);

}  // namespace waverley::campaign
