#include "waverley/campaign/tune.hpp"

#include "waverley/campaign/report.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <sstream>
#include <stdexcept>

namespace waverley::campaign {
namespace {

// A rate within this of P meets the constraint (a rate is a ratio of counts, not exact).
constexpr double kRateSlack = 1e-12;

double to_unit(const TuneBound& b, double v) {
  v = std::clamp(v, b.low, b.high);
  return b.log_scale ? std::log(v / b.low) / std::log(b.high / b.low)
                     : (v - b.low) / (b.high - b.low);
}

double from_unit(const TuneBound& b, double u) {
  u = std::clamp(u, 0.0, 1.0);
  const double v = b.log_scale ? b.low * std::pow(b.high / b.low, u) : b.low + u * (b.high - b.low);
  return std::clamp(v, b.low, b.high);
}

void check_bounds(const std::vector<TuneBound>& bounds) {
  if (bounds.empty()) throw std::invalid_argument("tune: bounds must name at least one parameter");
  for (std::size_t i = 0; i < bounds.size(); ++i) {
    const TuneBound& b = bounds[i];
    const std::string name(to_string(b.parameter));
    if (!(std::isfinite(b.low) && std::isfinite(b.high) && b.low < b.high)) {
      throw std::invalid_argument("tune: bounds of " + name + " must be finite with low < high");
    }
    if (b.log_scale && !(b.low > 0.0)) {
      throw std::invalid_argument("tune: log-scaled bounds of " + name + " must be > 0");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (bounds[j].parameter == b.parameter) {
        throw std::invalid_argument("tune: bounds name " + name + " twice");
      }
    }
  }
}

// The state NLopt's callbacks share. COBYLA asks for the objective and then the constraint at
// the same x: one black-box evaluation answers both.
struct Search {
  const TuneObjective* evaluate = nullptr;
  const TuneProgress* progress = nullptr;
  const std::vector<TuneBound>* bounds = nullptr;
  const TuneOptions* options = nullptr;
  TuneParameters start;
  nlopt::opt* opt = nullptr;
  std::vector<double> last_u;
  TuneResult result;
  std::exception_ptr failure;

  const TuneEvaluation& at(const double* u) {
    const std::size_t n = bounds->size();
    if (!result.history.empty() && std::equal(u, u + n, last_u.begin())) {
      return result.history.back().evaluation;
    }
    TuneRecord r;
    r.parameters = start;
    for (std::size_t i = 0; i < n; ++i) {
      set(r.parameters, (*bounds)[i].parameter, from_unit((*bounds)[i], u[i]));
    }
    r.evaluation = (*evaluate)(r.parameters);
    r.feasible = r.evaluation.stranded_rate <= options->max_stranded_rate + kRateSlack;
    last_u.assign(u, u + n);
    result.history.push_back(r);
    if (r.feasible &&
        (!result.best || r.evaluation.mean_reward > result.best->evaluation.mean_reward)) {
      result.best = r;
    }
    if (*progress) {
      (*progress)(r, static_cast<int>(result.history.size()), options->max_evaluations);
    }
    return result.history.back().evaluation;
  }

  // The constraint (<= 0 when feasible): see tune() in the header for why half a run.
  double constraint(const TuneEvaluation& e) const {
    const double p = options->max_stranded_rate;
    if (e.runs == 0) return e.stranded_rate - p;
    const double n = static_cast<double>(e.runs);
    const double allowed = std::floor(p * n + 1e-9);
    const double count = std::round(e.stranded_rate * n);
    return (count - allowed - 0.5) / n;
  }
};

double objective_callback(unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<Search*>(data);
  if (grad != nullptr) std::fill(grad, grad + n, 0.0);  // derivative-free
  try {
    return s->at(u).mean_reward;
  } catch (...) {
    // NLopt's wrapper would swallow the exception's type: keep it and stop.
    s->failure = std::current_exception();
    s->opt->force_stop();
    return 0.0;
  }
}

double constraint_callback(unsigned n, const double* u, double* grad, void* data) {
  auto* s = static_cast<Search*>(data);
  if (grad != nullptr) std::fill(grad, grad + n, 0.0);
  try {
    return s->constraint(s->at(u));
  } catch (...) {
    s->failure = std::current_exception();
    s->opt->force_stop();
    return 0.0;
  }
}

}  // namespace

std::vector<TuneParameter> parse_tune_parameters(const std::string& list,
                                                 const std::string& field) {
  std::vector<TuneParameter> out;
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto p = core::parse<TuneParameter>(name);
    if (!p) {
      throw Error(
          ErrorCode::kInvalidField,
          "unknown parameter \"" + name + "\" (expected delta_b, delta_p, delta_t or alpha)",
          field);
    }
    if (std::find(out.begin(), out.end(), *p) != out.end()) {
      throw Error(ErrorCode::kInvalidField, "parameter \"" + name + "\" named twice", field);
    }
    out.push_back(*p);
  }
  if (out.empty()) throw Error(ErrorCode::kInvalidField, "expected at least one parameter", field);
  return out;
}

double get(const TuneParameters& p, TuneParameter which) {
  switch (which) {
    case TuneParameter::kDeltaB:
      return p.delta_b;
    case TuneParameter::kDeltaP:
      return p.delta_p;
    case TuneParameter::kDeltaT:
      return p.delta_t;
    case TuneParameter::kAlpha:
      return p.alpha;
  }
  return 0.0;
}

void set(TuneParameters& p, TuneParameter which, double value) {
  switch (which) {
    case TuneParameter::kDeltaB:
      p.delta_b = value;
      break;
    case TuneParameter::kDeltaP:
      p.delta_p = value;
      break;
    case TuneParameter::kDeltaT:
      p.delta_t = value;
      break;
    case TuneParameter::kAlpha:
      p.alpha = value;
      break;
  }
}

TuneBound default_bound(TuneParameter p) {
  if (p == TuneParameter::kAlpha) return {p, 0.001, 0.5, true};
  return {p, 0.0, 1.0, false};
}

std::vector<TuneBound> default_bounds(const std::vector<TuneParameter>& params) {
  std::vector<TuneBound> out;
  for (TuneParameter p : params) out.push_back(default_bound(p));
  return out;
}

bool TuneOptions::IsValid(std::string* error) const {
  if (!(max_stranded_rate >= 0.0 && max_stranded_rate <= 1.0)) {
    return invalid(error, "max_stranded_rate must be in [0, 1]");
  }
  if (max_evaluations < 1) return invalid(error, "max_evaluations must be >= 1");
  if (!(tolerance > 0.0 && tolerance < 1.0)) return invalid(error, "tolerance must be in (0, 1)");
  if (!(initial_step > 0.0 && initial_step <= 1.0)) {
    return invalid(error, "initial_step must be in (0, 1]");
  }
  return true;
}

TuneResult tune(const TuneObjective& evaluate, const TuneParameters& start,
                const std::vector<TuneBound>& bounds, const TuneOptions& options,
                const TuneProgress& progress) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("tune options: " + why);
  check_bounds(bounds);
  if (!evaluate) throw std::invalid_argument("tune: no evaluation given");

  const unsigned n = static_cast<unsigned>(bounds.size());
  // COBYLA: derivative-free, bounded, and it takes the inequality constraint itself (BOBYQA
  // would need a penalty, which a step function makes a cliff).
  nlopt::opt opt(nlopt::LN_COBYLA, n);
  Search search;
  search.evaluate = &evaluate;
  search.progress = &progress;
  search.bounds = &bounds;
  search.options = &options;
  search.start = start;
  search.opt = &opt;
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_max_objective(objective_callback, &search);
  opt.add_inequality_constraint(constraint_callback, &search, 0.0);
  opt.set_xtol_abs(options.tolerance);
  opt.set_maxeval(options.max_evaluations);
  opt.set_initial_step(options.initial_step);

  std::vector<double> u(n);
  for (unsigned i = 0; i < n; ++i) u[i] = to_unit(bounds[i], get(start, bounds[i].parameter));
  double f = 0.0;
  nlopt::result r = nlopt::SUCCESS;
  try {
    r = opt.optimize(u, f);
  } catch (const nlopt::forced_stop&) {
    // Only our callbacks stop it, after storing what they caught.
  } catch (const nlopt::roundoff_limited&) {
    r = nlopt::ROUNDOFF_LIMITED;  // as far as it can go: converged for our purpose
  }
  if (search.failure) std::rethrow_exception(search.failure);

  TuneResult result = std::move(search.result);
  if (!result.best) {
    result.status = TuneStatus::kInfeasible;
  } else if (r == nlopt::MAXEVAL_REACHED) {
    result.status = TuneStatus::kMaxEvaluations;
  } else {
    result.status = TuneStatus::kConverged;
  }
  return result;
}

TuneParameters mission_parameters(const protocol::PlannerOptions& planner) {
  TuneParameters p;
  p.delta_b = planner.delta_b;
  p.delta_p = planner.delta_p;
  p.delta_t = planner.delta_t;
  p.alpha = planner.risk.alpha;
  return p;
}

TuneParameters start_parameters(const protocol::PlannerOptions& planner,
                                const std::vector<TuneParameter>& tuned) {
  TuneParameters p = mission_parameters(planner);
  for (TuneParameter t : tuned) {
    if (t != TuneParameter::kAlpha && get(p, t) < 0.0) set(p, t, kDisabledThresholdStart);
  }
  return p;
}

protocol::RiskMode tuned_risk_mode(const std::vector<NamedMission>& missions) {
  const bool all_gaussian =
      !missions.empty() && std::all_of(missions.begin(), missions.end(), [](const auto& m) {
        return m.mission.planner.risk.mode == protocol::RiskMode::kGaussian;
      });
  return all_gaussian ? protocol::RiskMode::kGaussian : protocol::RiskMode::kScenarios;
}

std::vector<NamedMission> apply_parameters(const std::vector<NamedMission>& missions,
                                           const TuneParameters& p,
                                           const std::vector<TuneParameter>& tuned) {
  const protocol::RiskMode mode = tuned_risk_mode(missions);
  std::vector<NamedMission> out = missions;
  for (NamedMission& m : out) {
    protocol::PlannerOptions& planner = m.mission.planner;
    for (TuneParameter t : tuned) {
      switch (t) {
        case TuneParameter::kDeltaB:
          planner.delta_b = p.delta_b;
          break;
        case TuneParameter::kDeltaP:
          planner.delta_p = p.delta_p;
          break;
        case TuneParameter::kDeltaT:
          planner.delta_t = p.delta_t;
          break;
        case TuneParameter::kAlpha:
          planner.risk.alpha = p.alpha;
          planner.risk.mode = mode;
          break;
      }
    }
  }
  return out;
}

CampaignFigures waverley_figures(const std::vector<NamedMission>& missions,
                                 const CampaignOptions& options, const CampaignProgress& progress) {
  CampaignOptions o = options;
  o.policies = {Policy::kWaverley};
  CampaignFigures out;
  out.campaigns = run_campaign(missions, o, progress);
  std::vector<double> rewards;
  double mean_of_means = 0.0;
  for (const MissionCampaign& c : out.campaigns) {
    const PolicySummary s = summarise(c).front();
    mean_of_means += s.reward.mean / static_cast<double>(out.campaigns.size());
    out.stranded += s.stranded;
    for (const RunRecord& r : c.runs) rewards.push_back(r.reward);
  }
  out.reward = estimate_mean(rewards);
  out.evaluation.mean_reward = mean_of_means;
  out.evaluation.runs = rewards.size();
  if (!rewards.empty()) {
    out.evaluation.stranded_rate =
        static_cast<double>(out.stranded) / static_cast<double>(rewards.size());
    out.stranded_wilson95 = wilson_interval(out.stranded, rewards.size());
  }
  return out;
}

TuneObjective campaign_objective(std::vector<NamedMission> missions,
                                 std::vector<TuneParameter> tuned, CampaignOptions options) {
  return [missions = std::move(missions), tuned = std::move(tuned),
          options = std::move(options)](const TuneParameters& p) {
    return waverley_figures(apply_parameters(missions, p, tuned), options).evaluation;
  };
}

nlohmann::json tuned_planner_block(const TuneParameters& p, const std::vector<TuneParameter>& tuned,
                                   protocol::RiskMode risk_mode) {
  nlohmann::json planner = nlohmann::json::object();
  for (TuneParameter t : tuned) {
    if (t == TuneParameter::kAlpha) {
      planner["risk"] = {{"mode", std::string(protocol::to_string(risk_mode))}, {"alpha", p.alpha}};
    } else {
      planner[std::string(to_string(t))] = get(p, t);
    }
  }
  return {{"planner", planner}};
}

}  // namespace waverley::campaign
