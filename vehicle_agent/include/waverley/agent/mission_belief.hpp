// The onboard belief of the energy the vehicle will still spend (the supervisor's belief checks,
// vehicle_agent/README.md). The plan ships its route's Monte Carlo worlds (protocol::RouteWorlds:
// each world one draw of the vessel and the weather, each leg's energy flown there, the energy
// straight home from each leg's start, the world's mean wind). Onboard every world is weighed by
// how likely it makes what the vehicle has measured:
//  - each completed leg: log(measured / world's) ~ N(log k, leg_noise^2), leg_noise the spread
//    of one leg between flights in the same world (gusts, navigation noise);
//  - the current leg so far, as a censored observation: the leg will cost at least what it has
//    cost already (its energy is front-loaded by the turn, so a fraction of it says little
//    more); under the second hypothesis below it also raises k (a truncated Gaussian's moments);
//  - the anemometer's mean wind against each world's: N(world's, wind_sigma^2) per axis.
// Weather outside every world must widen the belief, not collapse it onto the nearest world. So
// there are two hypotheses: the worlds hold (k = 1), or the vehicle meets something the worlds
// missed and every energy is scaled by an unknown k, log k ~ N(0, overrun_sigma^2) (its
// posterior per world is conjugate, the Gaussian's). Their posterior odds come from the
// evidence (prior outside_prior for the second), and within each the world weights are tempered,
// w ~ exp(beta log L) with the largest beta <= 1 that keeps the effective sample size at least
// min_ess (or min_ess_fraction of the worlds).
// The remaining route's energy is then a mixture over worlds and hypotheses: per component the
// world's remaining legs times k (the current leg less what it has cost so far), with a
// log-normal spread from k (each world's flight carries its own gusts and navigation noise, so
// the mixture carries the legs' noise to come). What was learned of a world is kept by its
// index across replans (world i is the same draw in every plan of the mission), unless a new plan
// flies world i in other weather (a replan in the wind the vehicle measured): what was learned
// of it is then forgotten.
// A plan without worlds (paper mode, an older document) is one world of the legs' means, each
// leg's own relative spread added to its noise: the same checks on a Gaussian belief, scaled by
// the measured overrun.
#pragma once

#include "waverley/protocol/replan.hpp"

#include <Eigen/Core>

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

struct BeliefOptions {
  // One leg's spread between flights in the same world (log): the calibration's 4-12 % run to
  // run (docs/performance.md, "Calibration").
  double leg_noise = 0.08;
  double overrun_sigma = 0.3;   // the spread of log k when the worlds missed the weather
  double outside_prior = 0.05;  // a priori P(the worlds missed it)
  // The measured mean wind against a world's, per axis: the worlds lie about this far apart,
  // and an anemometer on a small hull reads with gusts and motion.
  double wind_sigma_mps = 1.0;
  double min_ess = 8.0;           // tempering keeps the effective sample size >= this ...
  double min_ess_fraction = 0.1;  // ... and >= this fraction of the worlds
  // The spread (log) of the energy home corrected for the measured weather (BeliefQuery::
  // home_extra_j): the vessel's own uncertainty, about the worlds' spread of a leg.
  double home_factor_sigma = 0.15;
  bool IsValid(std::string* error) const;
};

// One leg of the route, per world.
struct BeliefLeg {
  std::vector<double> energy_j;    // the leg's energy
  std::vector<double> home_j;      // straight home from the leg's start
  double relative_std = 0.0;       // a Gaussian plan's own spread of the leg (its one world)
  std::vector<double> duration_s;  // the leg's duration (optional: energy_ahead needs it)
};

struct BeliefRoute {
  std::vector<int> worlds;            // world indices (-1: the one world of a Gaussian plan)
  std::vector<Eigen::Vector2d> wind;  // per world, where the air moves to; empty: none
  std::vector<BeliefLeg> legs;        // start -> tasks -> home
  bool IsValid(std::string* error) const;
};

// Where the vehicle is on the route and what it has, for one evaluation.
struct BeliefQuery {
  int leg = 0;                // the current leg
  double leg_fraction = 0.0;  // of its distance flown, [0, 1]
  double leg_energy_j = 0.0;  // spent on it so far
  double usable_j = 0.0;      // the battery's usable energy left, and its spread
  double usable_std_j = 0.0;
  double leg_seconds = 0.0;  // on the current leg so far (energy_ahead)
  // The measured weather's effect on the way home (weather_correction.hpp): the vehicle's
  // physics flown home in the wind it measured less the same flight in the worlds' wind, J; 0:
  // none. Above 0 the safe return also holds the worlds' energy home (at k = 1) plus it: P(home)
  // is the lower.
  double home_extra_j = 0.0;
  // Likewise per leg of the route: each world's leg energy plus it. Empty: none.
  std::vector<double> leg_extra_j;
};

// The energy the vehicle will spend over the next `horizon_s`, as a forecast: the belief's
// expectation, and the plan's own spread of it (its worlds unweighted, as flown).
struct EnergyAhead {
  double horizon_s = 0.0;
  double mean_j = 0.0;
  double plan_std_j = 0.0;
};

struct BeliefSummary {
  double remaining_mean_j = 0.0;                        // the route from here, home included
  double remaining_p05_j = 0.0, remaining_p95_j = 0.0;  // its 90 % band
  double home_mean_j = 0.0;                             // straight home from here
  double p_fit = 1.0;                                   // P(remaining <= usable left)
  double p_home = 1.0;                       // P(home from here <= usable left): the safe return
  double ess = 0.0;                          // effective sample size of the worlds
  double p_outside = 0.0;                    // P(the worlds missed the weather)
  double scale_mean = 1.0, scale_std = 0.0;  // k's
};

class MissionBelief {
 public:
  explicit MissionBelief(BeliefOptions options = {});

  // The route being flown (the first plan, a replan, a shortened route, the leg home); what was
  // learned of each world is kept. Throws std::invalid_argument for an invalid route.
  void set_route(BeliefRoute route);
  const BeliefRoute& route() const { return route_; }
  // Leg `leg` of the route done with `energy_j`, flown as planned from its start, in weather
  // that cost `weather_extra_j` more than its worlds' (BeliefQuery::leg_extra_j).
  void leg_completed(int leg, double energy_j, double weather_extra_j = 0.0);
  // The anemometer's mean wind over the mission so far (east, north, m/s, where the air moves to).
  void observe_wind(const Eigen::Vector2d& mean_wind_mps);

  BeliefSummary evaluate(const BeliefQuery& query) const;
  // Quantiles of the remaining route's energy at the probabilities `p` (each in (0, 1)).
  std::vector<double> quantiles(const BeliefQuery& query, const std::vector<double>& p) const;
  // P(the route fits the usable energy left if the vehicle goes home from the start of leg
  // `home_after` (a task) instead of flying on): what shortening the route would leave.
  double p_fit_home_after(const BeliefQuery& query, int home_after) const;
  // The belief's current leg as a distribution: P(leg energy > e) (the task check, S_t).
  double leg_survival(const BeliefQuery& query, double energy_j) const;
  // k's mean in the current leg's worlds, the current leg's expected energy (for Alg. 1).
  double expected_leg_j(const BeliefQuery& query, int leg) const;
  // The energy over each horizon ahead, each world's legs spent at their flown mean power, the
  // current leg's rest over what is left of its duration (empty when the route's legs have no
  // durations).
  std::vector<EnergyAhead> energy_ahead(const BeliefQuery& query,
                                        const std::vector<double>& horizons_s) const;
  // What a replan request carries (protocol VehicleBelief): k, the world weights, usable left.
  protocol::VehicleBelief report(const BeliefQuery& query) const;
  // The energy straight home from here in each world (for the leg home, set_route).
  std::vector<double> home_from_here(const BeliefQuery& query) const;

 private:
  struct Evidence {
    double a = 0.0, b = 0.0, precision = 0.0;  // sums of r^2 / s^2, r / s^2, 1 / s^2
    std::optional<Eigen::Vector2d> wind;       // the world's weather it was learned in
  };
  // The mixture: per world (route order) and hypothesis, weight and log k's mean and variance.
  struct Mixture {
    std::vector<double> weight;  // [2 * world + hypothesis], summing to 1
    std::vector<double> log_k, log_k_var;
    double ess = 0.0, p_outside = 0.0;
  };
  Mixture mixture(const BeliefQuery& query) const;
  // The mixture's quantiles at `p`, its components' medians and log spreads given.
  static std::vector<double> remaining_quantiles(const Mixture& m,
                                                 const std::vector<double>& median,
                                                 const std::vector<double>& spread,
                                                 const std::vector<double>& p);
  double leg_noise2(int leg) const;  // an observed leg's, against a world's flight
  double own_noise2(int leg) const;  // a Gaussian plan's leg's own spread (0 with worlds)
  // World `world`'s energy of leg `leg` in the query's weather (its leg's extra).
  double leg_j(const BeliefQuery& q, int leg, std::size_t world) const;
  // Per world: the remaining energy at k = 1 split into the current leg's and the rest.
  double remaining(const BeliefQuery& q, std::size_t world, double k) const;
  double home(const BeliefQuery& q, std::size_t world, double k) const;
  double future_noise2(const BeliefQuery& q) const;

  BeliefOptions options_;
  BeliefRoute route_;
  std::map<int, Evidence> evidence_;  // by world index
  std::optional<Eigen::Vector2d> wind_;
};

}  // namespace waverley::agent
