#include "waverley/agent/mission_belief.hpp"

#include "waverley/core/normal.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

namespace waverley::agent {
namespace {

constexpr double kLog2Pi = 1.8378770664093453;

// log P(Z > x) for a standard normal Z, without underflow far in the tail.
double log_normal_survival(double x) {
  if (x < 5.0) return std::log(core::normal_survival(x));
  // Mills' ratio, three terms: P(Z > x) = phi(x) / x (1 - 1/x^2 + 3/x^4 ...).
  const double x2 = x * x;
  return -0.5 * x2 - 0.5 * kLog2Pi - std::log(x) + std::log1p(-1.0 / x2 + 3.0 / (x2 * x2));
}

double log_sum_exp(const std::vector<double>& x) {
  const double top = *std::max_element(x.begin(), x.end());
  if (!std::isfinite(top)) return top;
  double sum = 0.0;
  for (double v : x) sum += std::exp(v - top);
  return top + std::log(sum);
}

// Normalised weights exp(beta (log_w - max)), and their effective sample size.
double tempered(const std::vector<double>& log_w, double beta, std::vector<double>& w) {
  const double top = *std::max_element(log_w.begin(), log_w.end());
  double sum = 0.0;
  w.resize(log_w.size());
  for (std::size_t i = 0; i < log_w.size(); ++i) sum += w[i] = std::exp(beta * (log_w[i] - top));
  double sum2 = 0.0;
  for (double& v : w) {
    v /= sum;
    sum2 += v * v;
  }
  return 1.0 / sum2;
}

// The largest beta in (0, 1] whose weights keep an effective sample size of at least `target`
// (bisection: the ESS falls as beta grows).
std::vector<double> tempered_weights(const std::vector<double>& log_w, double target) {
  std::vector<double> w;
  if (tempered(log_w, 1.0, w) >= target) return w;
  double lo = 0.0, hi = 1.0;
  for (int k = 0; k < 30; ++k) {
    const double mid = 0.5 * (lo + hi);
    (tempered(log_w, mid, w) >= target ? lo : hi) = mid;
  }
  tempered(log_w, lo, w);
  return w;
}

// A log-normal's mean and standard deviation from its median and log-variance.
std::pair<double, double> log_normal_moments(double median, double log_var) {
  const double mean = median * std::exp(0.5 * log_var);
  return {mean, mean * std::sqrt(std::max(0.0, std::expm1(log_var)))};
}

// P(X <= U) for X with the given mean and spread, U ~ N(usable, usable_std^2), both Gaussian.
double p_within(double mean, double std, double usable, double usable_std) {
  const double spread = std::hypot(std, usable_std);
  if (!(spread > 0.0)) return mean <= usable ? 1.0 : 0.0;
  return core::normal_cdf((usable - mean) / spread);
}

// A world's energy corrected by the weather's extra, held to a fifth of it (a tailwind does not
// make a leg free).
double corrected(double world_j, double extra_j) {
  return std::max(0.2 * world_j, world_j + extra_j);
}

// What is left of the current leg that costs `leg_j` in all: what the world (and its scale) says
// is left. Not a share by distance: a leg's energy is front-loaded by its turn, and a leg that
// costs more than the world said has raised the scale already (the censored observation).
double leg_rest(double leg_j, const BeliefQuery& q) {
  return std::max(0.0, leg_j - q.leg_energy_j);
}

}  // namespace

bool BeliefOptions::IsValid(std::string* error) const {
  const std::pair<const char*, double> positive[] = {{"leg_noise", leg_noise},
                                                     {"overrun_sigma", overrun_sigma},
                                                     {"wind_sigma_mps", wind_sigma_mps},
                                                     {"min_ess", min_ess},
                                                     {"home_factor_sigma", home_factor_sigma}};
  for (const auto& [name, value] : positive) {
    if (!(std::isfinite(value) && value > 0.0)) {
      return invalid(error, std::string("belief ") + name + " must be finite and > 0");
    }
  }
  if (!(outside_prior >= 0.0 && outside_prior < 1.0)) {
    return invalid(error, "belief outside_prior must be in [0, 1)");
  }
  if (!(min_ess_fraction >= 0.0 && min_ess_fraction <= 1.0)) {
    return invalid(error, "belief min_ess_fraction must be in [0, 1]");
  }
  return true;
}

bool BeliefRoute::IsValid(std::string* error) const {
  const std::size_t n = worlds.size();
  if (n == 0) return invalid(error, "belief route: no worlds");
  if (!wind.empty() && wind.size() != n) {
    return invalid(error, "belief route: wind must have one vector per world");
  }
  if (legs.empty()) return invalid(error, "belief route: no legs");
  for (std::size_t k = 0; k < legs.size(); ++k) {
    const BeliefLeg& leg = legs[k];
    if (leg.energy_j.size() != n || leg.home_j.size() != n) {
      return invalid(error, "belief route: leg " + std::to_string(k) + " needs one energy and " +
                                "one home energy per world");
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!(std::isfinite(leg.energy_j[i]) && leg.energy_j[i] >= 0.0 &&
            std::isfinite(leg.home_j[i]) && leg.home_j[i] >= 0.0)) {
        return invalid(error, "belief route: leg " + std::to_string(k) + ", world " +
                                  std::to_string(i) + ": energies must be finite and >= 0");
      }
    }
    if (!(std::isfinite(leg.relative_std) && leg.relative_std >= 0.0)) {
      return invalid(error, "belief route: leg " + std::to_string(k) + " relative_std < 0");
    }
  }
  return true;
}

MissionBelief::MissionBelief(BeliefOptions options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument(why);
}

void MissionBelief::set_route(BeliefRoute route) {
  std::string why;
  if (!route.IsValid(&why)) throw std::invalid_argument(why);
  route_ = std::move(route);
  // A world flown in other weather is another world: what was learned of it goes.
  for (std::size_t i = 0; i < route_.worlds.size(); ++i) {
    const auto it = evidence_.find(route_.worlds[i]);
    if (it == evidence_.end() || !it->second.wind || route_.wind.empty()) continue;
    if ((*it->second.wind - route_.wind[i]).norm() > 1e-3) evidence_.erase(it);
  }
}

double MissionBelief::leg_noise2(int leg) const {
  const double own = route_.legs[static_cast<std::size_t>(leg)].relative_std;
  return options_.leg_noise * options_.leg_noise + own * own;
}

double MissionBelief::leg_j(const BeliefQuery& q, int leg, std::size_t world) const {
  const auto l = static_cast<std::size_t>(leg);
  return corrected(route_.legs[l].energy_j[world],
                   l < q.leg_extra_j.size() ? q.leg_extra_j[l] : 0.0);
}

double MissionBelief::own_noise2(int leg) const {
  const double own = route_.legs[static_cast<std::size_t>(leg)].relative_std;
  return own * own;
}

void MissionBelief::leg_completed(int leg, double energy_j, double weather_extra_j) {
  if (leg < 0 || leg >= static_cast<int>(route_.legs.size()) || !(energy_j > 0.0) ||
      !std::isfinite(weather_extra_j)) {
    return;
  }
  const BeliefLeg& l = route_.legs[static_cast<std::size_t>(leg)];
  const double s2 = leg_noise2(leg);
  for (std::size_t i = 0; i < route_.worlds.size(); ++i) {
    const double world_j = corrected(l.energy_j[i], weather_extra_j);
    if (!(world_j > 0.0)) continue;
    const double r = std::log(energy_j / world_j);
    Evidence& e = evidence_[route_.worlds[i]];
    if (!route_.wind.empty()) e.wind = route_.wind[i];
    e.a += r * r / s2;
    e.b += r / s2;
    e.precision += 1.0 / s2;
  }
}

void MissionBelief::observe_wind(const Eigen::Vector2d& mean_wind_mps) {
  if (mean_wind_mps.allFinite()) wind_ = mean_wind_mps;
}

MissionBelief::Mixture MissionBelief::mixture(const BeliefQuery& q) const {
  const std::size_t n = route_.worlds.size();
  const double tau2 = options_.overrun_sigma * options_.overrun_sigma;
  const bool on_leg = q.leg >= 0 && q.leg < static_cast<int>(route_.legs.size());
  std::vector<double> log_l0(n), log_l1(n), log_k(n), log_k_var(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto it = evidence_.find(route_.worlds[i]);
    const Evidence e = it == evidence_.end() ? Evidence{} : it->second;
    const double precision = 1.0 / tau2 + e.precision;
    log_k[i] = e.b / precision;
    log_k_var[i] = 1.0 / precision;
    log_l0[i] = -0.5 * e.a;
    log_l1[i] = -0.5 * (e.a - log_k[i] * log_k[i] * precision + std::log(tau2 * precision));
    // The current leg costs at least what it has cost so far (a censored observation).
    if (on_leg && q.leg_energy_j > 0.0) {
      const double world_j = leg_j(q, q.leg, i);
      if (world_j > 0.0) {
        const double r = std::log(q.leg_energy_j / world_j);
        const double s2 = leg_noise2(q.leg);
        log_l0[i] += log_normal_survival(r / std::sqrt(s2));
        const double spread = std::sqrt(s2 + log_k_var[i]);
        const double alpha = (r - log_k[i]) / spread;
        log_l1[i] += log_normal_survival(alpha);
        // And k given it, log k + noise >= r: the moments of the truncated Gaussian (a skew
        // normal), so that a leg well beyond the world's raises k and narrows it.
        const double lambda = std::exp(-0.5 * alpha * alpha - 0.5 * kLog2Pi -
                                       log_normal_survival(alpha));  // phi / (1 - Phi)
        const double gain = log_k_var[i] / spread;
        log_k[i] += gain * lambda;
        log_k_var[i] *= std::max(1e-6, 1.0 - gain / spread * lambda * (lambda - alpha));
      }
    }
    if (wind_ && !route_.wind.empty()) {
      const double d2 = (*wind_ - route_.wind[i]).squaredNorm();
      const double w = -0.5 * d2 / (options_.wind_sigma_mps * options_.wind_sigma_mps);
      log_l0[i] += w;
      log_l1[i] += w;
    }
  }
  // The hypotheses' posterior odds from their evidence (worlds equally likely a priori).
  const double prior1 = options_.outside_prior;
  const double z0 = std::log(1.0 - prior1) + log_sum_exp(log_l0);
  const double z1 = prior1 > 0.0 ? std::log(prior1) + log_sum_exp(log_l1)
                                 : -std::numeric_limits<double>::infinity();
  Mixture m;
  m.p_outside = 1.0 / (1.0 + std::exp(z0 - z1));
  const double target =
      std::min(static_cast<double>(n),
               std::max(options_.min_ess, options_.min_ess_fraction * static_cast<double>(n)));
  const std::vector<double> w0 = tempered_weights(log_l0, target);
  const std::vector<double> w1 = tempered_weights(log_l1, target);
  m.weight.resize(2 * n);
  m.log_k.assign(2 * n, 0.0);
  m.log_k_var.assign(2 * n, 0.0);
  double sum2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    m.weight[2 * i] = (1.0 - m.p_outside) * w0[i];
    m.weight[2 * i + 1] = m.p_outside * w1[i];
    m.log_k[2 * i + 1] = log_k[i];
    m.log_k_var[2 * i + 1] = log_k_var[i];
    const double world = m.weight[2 * i] + m.weight[2 * i + 1];
    sum2 += world * world;
  }
  m.ess = 1.0 / sum2;
  return m;
}

double MissionBelief::remaining(const BeliefQuery& q, std::size_t i, double k) const {
  const int legs = static_cast<int>(route_.legs.size());
  if (q.leg >= legs) return 0.0;
  double sum = leg_rest(k * leg_j(q, q.leg, i), q);
  for (int l = q.leg + 1; l < legs; ++l) sum += k * leg_j(q, l, i);
  return sum;
}

double MissionBelief::home(const BeliefQuery& q, std::size_t i, double k) const {
  const int legs = static_cast<int>(route_.legs.size());
  if (q.leg >= legs) return 0.0;
  if (q.leg == legs - 1) return remaining(q, i, k);  // on the leg home
  // Between the leg's ends, linear in the distance flown: the distance home along a straight
  // leg is convex, so this is at least the straight line's.
  const double f = std::clamp(q.leg_fraction, 0.0, 1.0);
  return k * ((1.0 - f) * route_.legs[static_cast<std::size_t>(q.leg)].home_j[i] +
              f * route_.legs[static_cast<std::size_t>(q.leg + 1)].home_j[i]);
}

double MissionBelief::future_noise2(const BeliefQuery& q) const {
  // A world's flight has its own gusts and navigation noise: the mixture of worlds carries the
  // legs' noise to come, and only a Gaussian plan's one world adds its legs' spread.
  // Independent legs: the relative variance of a sum is sum(s_l^2 x_l^2) / (sum x_l)^2, with the
  // worlds' mean leg energies as x.
  const int legs = static_cast<int>(route_.legs.size());
  const double n = static_cast<double>(route_.worlds.size());
  double num = 0.0, den = 0.0;
  for (int l = std::max(q.leg, 0); l < legs; ++l) {
    const std::vector<double>& e = route_.legs[static_cast<std::size_t>(l)].energy_j;
    double x = std::accumulate(e.begin(), e.end(), 0.0) / n;
    if (l == q.leg) x = leg_rest(x, q);
    num += own_noise2(l) * x * x;
    den += x;
  }
  return den > 0.0 ? num / (den * den) : 0.0;
}

BeliefSummary MissionBelief::evaluate(const BeliefQuery& q) const {
  BeliefSummary s;
  s.scale_mean = 0.0;
  const Mixture m = mixture(q);
  s.ess = m.ess;
  s.p_outside = m.p_outside;
  const double noise2 = future_noise2(q);
  const double home_noise2 =
      q.leg < static_cast<int>(route_.legs.size()) ? own_noise2(std::max(q.leg, 0)) : 0.0;
  std::vector<double> median(m.weight.size()), spread(m.weight.size());
  double k2 = 0.0;
  s.p_fit = s.p_home = 0.0;
  for (std::size_t c = 0; c < m.weight.size(); ++c) {
    const double w = m.weight[c];
    const double k = std::exp(m.log_k[c]);  // the component's median scale
    s.scale_mean += w * std::exp(m.log_k[c] + 0.5 * m.log_k_var[c]);
    k2 += w * std::exp(2.0 * m.log_k[c] + 2.0 * m.log_k_var[c]);
    median[c] = remaining(q, c / 2, k);
    spread[c] = std::sqrt(m.log_k_var[c] + noise2);
    const auto [r_mean, r_std] = log_normal_moments(median[c], m.log_k_var[c] + noise2);
    const auto [h_mean, h_std] =
        log_normal_moments(home(q, c / 2, k), m.log_k_var[c] + home_noise2);
    s.remaining_mean_j += w * r_mean;
    s.home_mean_j += w * h_mean;
    s.p_fit += w * p_within(r_mean, r_std, q.usable_j, q.usable_std_j);
    s.p_home += w * p_within(h_mean, h_std, q.usable_j, q.usable_std_j);
  }
  s.scale_std = std::sqrt(std::max(0.0, k2 - s.scale_mean * s.scale_mean));
  if (q.home_extra_j > 0.0) {
    // The way home in the wind measured: the worlds' energy home at k = 1, corrected.
    const double s2 = options_.home_factor_sigma * options_.home_factor_sigma;
    double p = 0.0, mean = 0.0;
    for (std::size_t c = 0; c < m.weight.size(); ++c) {
      const double world = m.weight[c];
      const auto [h_mean, h_std] =
          log_normal_moments(corrected(home(q, c / 2, 1.0), q.home_extra_j), s2);
      p += world * p_within(h_mean, h_std, q.usable_j, q.usable_std_j);
      mean += world * h_mean;
    }
    if (p < s.p_home) {
      s.p_home = p;
      s.home_mean_j = std::max(s.home_mean_j, mean);
    }
  }
  // Sums of weights that are 1 up to rounding.
  s.p_fit = std::clamp(s.p_fit, 0.0, 1.0);
  s.p_home = std::clamp(s.p_home, 0.0, 1.0);
  const std::vector<double> band = remaining_quantiles(m, median, spread, {0.05, 0.95});
  s.remaining_p05_j = band[0];
  s.remaining_p95_j = band[1];
  return s;
}

std::vector<double> MissionBelief::remaining_quantiles(const Mixture& m,
                                                       const std::vector<double>& median,
                                                       const std::vector<double>& spread,
                                                       const std::vector<double>& p) {
  // Quantiles of the log-normal mixture, by bisection in log energy, over the components that
  // carry weight (a tempered mixture leaves most of them at nothing).
  struct Component {
    double weight, log_median, spread;
  };
  std::vector<Component> parts;
  double at_zero = 0.0;  // the weight of components with nothing left to spend
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t c = 0; c < median.size(); ++c) {
    if (!(m.weight[c] > 1e-12)) continue;
    if (median[c] <= 0.0) {
      at_zero += m.weight[c];
      continue;
    }
    const double log_median = std::log(median[c]);
    parts.push_back({m.weight[c], log_median, spread[c]});
    lo = std::min(lo, log_median - 6.0 * spread[c]);
    hi = std::max(hi, log_median + 6.0 * spread[c]);
  }
  const auto cdf = [&](double log_x) {
    double f = at_zero;
    for (const Component& c : parts) {
      if (c.spread > 0.0) {
        f += c.weight * core::normal_cdf((log_x - c.log_median) / c.spread);
      } else if (log_x >= c.log_median) {
        f += c.weight;
      }
    }
    return f;
  };
  // To 1e-5 in log energy: 0.001 % of the energy, far inside what the belief knows.
  constexpr double kTolerance = 1e-5;
  std::vector<double> out;
  for (double q : p) {
    if (!(lo < hi)) {
      out.push_back(std::isfinite(lo) ? std::exp(lo) : 0.0);
      continue;
    }
    double a = lo, b = hi;
    while (b - a > kTolerance) {
      const double mid = 0.5 * (a + b);
      (cdf(mid) < q ? a : b) = mid;
    }
    out.push_back(std::exp(0.5 * (a + b)));
  }
  return out;
}

std::vector<double> MissionBelief::quantiles(const BeliefQuery& q,
                                             const std::vector<double>& p) const {
  const Mixture m = mixture(q);
  const double noise2 = future_noise2(q);
  std::vector<double> median(m.weight.size()), spread(m.weight.size());
  for (std::size_t c = 0; c < m.weight.size(); ++c) {
    median[c] = remaining(q, c / 2, std::exp(m.log_k[c]));
    spread[c] = std::sqrt(m.log_k_var[c] + noise2);
  }
  return remaining_quantiles(m, median, spread, p);
}

double MissionBelief::p_fit_home_after(const BeliefQuery& q, int home_after) const {
  const int legs = static_cast<int>(route_.legs.size());
  if (home_after <= q.leg || home_after >= legs) return evaluate(q).p_fit;
  const Mixture m = mixture(q);
  const double noise2 = future_noise2(q);
  double p = 0.0;
  for (std::size_t c = 0; c < m.weight.size(); ++c) {
    const std::size_t i = c / 2;
    const double k = std::exp(m.log_k[c]);
    double sum = leg_rest(k * leg_j(q, q.leg, i), q);
    for (int l = q.leg + 1; l < home_after; ++l) sum += k * leg_j(q, l, i);
    sum += k * route_.legs[static_cast<std::size_t>(home_after)].home_j[i];
    const auto [mean, std] = log_normal_moments(sum, m.log_k_var[c] + noise2);
    p += m.weight[c] * p_within(mean, std, q.usable_j, q.usable_std_j);
  }
  return std::clamp(p, 0.0, 1.0);
}

double MissionBelief::leg_survival(const BeliefQuery& q, double energy_j) const {
  if (q.leg < 0 || q.leg >= static_cast<int>(route_.legs.size())) return 0.0;
  BeliefQuery fresh = q;  // the leg's whole energy, not what is left of it
  fresh.leg_energy_j = 0.0;
  const Mixture m = mixture(fresh);
  const double s2 = leg_noise2(q.leg);
  double p = 0.0;
  for (std::size_t c = 0; c < m.weight.size(); ++c) {
    const double median = std::exp(m.log_k[c]) * leg_j(q, q.leg, c / 2);
    if (!(median > 0.0)) continue;
    p += m.weight[c] *
         core::normal_survival((std::log(std::max(energy_j, 1e-9)) - std::log(median)) /
                               std::sqrt(s2 + m.log_k_var[c]));
  }
  return std::clamp(p, 0.0, 1.0);
}

double MissionBelief::expected_leg_j(const BeliefQuery& q, int leg) const {
  if (leg < 0 || leg >= static_cast<int>(route_.legs.size())) return 0.0;
  const Mixture m = mixture(q);
  double mean = 0.0;
  for (std::size_t c = 0; c < m.weight.size(); ++c) {
    mean += m.weight[c] * std::exp(m.log_k[c] + 0.5 * m.log_k_var[c]) * leg_j(q, leg, c / 2);
  }
  return mean;
}

protocol::VehicleBelief MissionBelief::report(const BeliefQuery& q) const {
  const Mixture m = mixture(q);
  protocol::VehicleBelief b;
  double k = 0.0, k2 = 0.0;
  for (std::size_t i = 0; i < route_.worlds.size(); ++i) {
    // The world's scale: 1 under the first hypothesis, its posterior under the second.
    double w = 0.0, wk = 0.0, wk2 = 0.0;
    for (std::size_t c = 2 * i; c < 2 * i + 2; ++c) {
      w += m.weight[c];
      wk += m.weight[c] * std::exp(m.log_k[c] + 0.5 * m.log_k_var[c]);
      wk2 += m.weight[c] * std::exp(2.0 * m.log_k[c] + 2.0 * m.log_k_var[c]);
    }
    k += wk;
    k2 += wk2;
    if (route_.worlds[i] < 0 || !(w > 0.0)) continue;  // a Gaussian plan's one world names none
    const double scale = wk / w;
    b.worlds[route_.worlds[i]] = {w, scale, std::sqrt(std::max(0.0, wk2 / w - scale * scale))};
  }
  b.energy_scale = k;
  b.energy_scale_std = std::sqrt(std::max(0.0, k2 - k * k));
  b.usable_j = q.usable_j;
  b.usable_std_j = q.usable_std_j;
  return b;
}

std::vector<EnergyAhead> MissionBelief::energy_ahead(const BeliefQuery& q,
                                                     const std::vector<double>& horizons) const {
  std::vector<EnergyAhead> out;
  const int legs = static_cast<int>(route_.legs.size());
  if (q.leg < 0 || q.leg >= legs) return out;
  for (const BeliefLeg& l : route_.legs) {
    if (l.duration_s.size() != route_.worlds.size()) return out;
  }
  // World i's energy over the next h seconds at scale k.
  const auto ahead = [&](std::size_t i, double k, double h) {
    const BeliefLeg& current = route_.legs[static_cast<std::size_t>(q.leg)];
    const double rest_j = leg_rest(k * leg_j(q, q.leg, i), q);
    const double rest_s = std::max(current.duration_s[i] - q.leg_seconds, 1.0);
    double energy = rest_j * std::min(1.0, h / rest_s);
    double t = rest_s;
    for (int l = q.leg + 1; l < legs && t < h; ++l) {
      const BeliefLeg& leg = route_.legs[static_cast<std::size_t>(l)];
      const double d = std::max(leg.duration_s[i], 1e-3);
      energy += k * leg_j(q, l, i) * std::min(1.0, (h - t) / d);
      t += d;
    }
    return energy;
  };
  const Mixture m = mixture(q);
  const double n = static_cast<double>(route_.worlds.size());
  for (double h : horizons) {
    EnergyAhead e;
    e.horizon_s = h;
    for (std::size_t c = 0; c < m.weight.size(); ++c) {
      e.mean_j += m.weight[c] * ahead(c / 2, std::exp(m.log_k[c] + 0.5 * m.log_k_var[c]), h);
    }
    double sum = 0.0, sum2 = 0.0;
    for (std::size_t i = 0; i < route_.worlds.size(); ++i) {
      const double x = ahead(i, 1.0, h);
      sum += x;
      sum2 += x * x;
    }
    e.plan_std_j = std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n)));
    out.push_back(e);
  }
  return out;
}

std::vector<double> MissionBelief::home_from_here(const BeliefQuery& q) const {
  std::vector<double> out(route_.worlds.size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = home(q, i, 1.0);
  return out;
}

}  // namespace waverley::agent
