// The onboard supervisor (SPEC §3): a state machine of measured values and the plan, with no
// I/O, so that the simulator and the real agent drive the same code. Every tick checks the
// recourse actions in subsumption order (highest first). Two sets of checks (options.checks):
//
// Belief checks (the default; vehicle_agent/README.md): a belief of the remaining route's energy
// that learns from the flight (mission_belief.hpp) against the battery's usable energy left
// (the onboard battery estimator's, SupervisorInput::usable_j):
//   1.  V_m < V_lim            -> emergency power save (latched: motors off for good)
//   1b. V_m < V_low for T_low  -> return home (ArduPilot's BATT_LOW_VOLT / BATT_LOW_TIMER)
//   2.  P(home from here <= usable left) < delta_r -> return home: the point of safe return
//   3.  at a task boundary, P(remaining route <= usable left) < delta_p or the expected energy
//       of the plan beyond its budget (by budget_tolerance); on the way, P(fit) below the more
//       urgent delta_p_en_route -> replan request (the caller: hold and ask the shore; out of
//       its range, shorten_route() and fly on with what still fits, or go home)
//   3b. at a task boundary in the shore's range, the route sure to fit (P >= delta_spare) with
//       more than spare_legs of its mean leg left unspent of the budget and the usable energy
//       -> replan request too (reason spare: a plan made in worse weather than the flight met
//       asks for more tasks)
//   4.  S_t(E_t) < delta_t on the belief's leg -> task-skip heuristic (Alg. 1)
//   5.  otherwise continue.
// The belief is evaluated every belief_period_s (and at once after an event); the checks run on
// its latest evaluation. Its summary is in every decision (telemetry, events).
//
// Paper checks (the trials'):
//   1.  V_m < V_lim           -> emergency power save (latched: motors off for good)
//   1b. V_m < V_low for T_low -> return home (ArduPilot's BATT_LOW_VOLT / BATT_LOW_TIMER: the
//                                low-voltage failsafe; the timer filters out load sag)
//   2.  S_Hb(E_b) < delta_b   -> return home
//   3.  S_Hp(E_p) < delta_p   -> replan request (hold position until a plan or a failure)
//   4.  S_Ht(E_t) < delta_t   -> task-skip heuristic (Alg. 1): skip the current task or keep it
//   5.  otherwise continue.
// With a forecast (SupervisorInput::forecast_energy_j: what the forecaster expects the vehicle to
// draw over its horizon H, or to the end of the current leg when sooner), checks 2-4 also run on
// the energies H ahead (paper: S(E + forecast); belief: the belief with the forecast energy
// spent on the leg and gone from the usable energy), each right after its measured twin and
// with its own threshold (see SupervisorOptions): the recourse is taken before the measured
// check fires. The decision says which fired (forecast_triggered).
// In both, a threshold < 0 disables its check (V_lim <= 0 and V_low <= 0 likewise). Checks 2-4
// pause while holding for a replan; the voltage checks (1, 1b) never pause. On the final leg home
// there is nothing to replan or skip, so checks 3 and 4 do not apply there.
// The caller acts on a decision: kTaskSkip -> mark o_t and steer for the next task; kReplan ->
// hold position (DP) and send the request with record(); kReturnHome -> steer home.
//
// Distributions: H_b = N(mu_eb, sigma_eb^2); H_p = N(sum mu, sum sigma^2) over the plan's legs
// (start -> tasks -> home); H_t = N(mu_F, sigma_F^2) of the current leg. When every leg carries
// scenario samples of one length (and use_scenarios), H_p and H_t are empirical instead: the
// per-scenario sums of the plan's legs (common random numbers keep their correlation) and the
// current leg's samples.
#pragma once

#include "waverley/agent/mission_belief.hpp"
#include "waverley/agent/survival.hpp"
#include "waverley/agent/task_skip.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/plan.hpp"

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace waverley::agent {

struct LegBelief {
  double mean_j = 0.0;
  double std_j = 0.0;
  std::vector<float> scenarios_j;  // optional: the leg's scenario samples (the matrix's row)
};

struct SupervisedTask {
  std::string id;
  double reward = 0.0;
  LegBelief leg;  // the leg into this task (with its hold cost for hold tasks)
};

struct SupervisorPlan {
  std::vector<SupervisedTask> tasks;  // visiting order, home excluded
  LegBelief home_leg;                 // last task (or the start) -> home
  Gaussian battery;                   // H_b: usable capacity mu_eb, sigma_eb (J)
  // The belief checks': the route's worlds (empty: a Gaussian belief of the legs), the energy
  // the route was planned against from the plan's start (NaN: none).
  protocol::RouteWorlds worlds;
  double budget_j = std::numeric_limits<double>::quiet_NaN();
  bool IsValid(std::string* error) const;
};

struct SupervisorOptions {
  protocol::SupervisorChecks checks = protocol::SupervisorChecks::kBelief;
  double limit_voltage_v = 10.2;  // V_lim (trial ASV); <= 0 disables
  // V_low: V_m below it continuously for low_voltage_timer_s -> return home. <= 0 disables (the
  // default: the plan document carries no low level). When both are enabled it must be above
  // V_lim, or V_lim always fires first.
  double low_voltage_v = 0.0;
  double low_voltage_timer_s = 10.0;  // T_low (ArduPilot's BATT_LOW_TIMER default); >= 0
  double delta_b = 0.5;               // < 0 disables
  double delta_p = 0.85;              // < 0 disables
  double delta_t = -1.0;              // < 0 disables
  double delta_r = 0.99;              // belief checks: the point of safe return; < 0 disables
  // Belief checks: the plan's expected energy may exceed its budget by this fraction before a
  // replan is asked (the plan fills its budget in expectation; the route's energy is
  // calibrated to 1-2 % in the weather it was told, so less would replan on noise).
  double budget_tolerance = 0.02;
  // Belief checks: the plan check's threshold between task boundaries (a leg's news is then half
  // in; the safe return guards the vehicle meanwhile).
  double delta_p_en_route = 0.5;
  // Check 3b: how sure the route must be to fit, and how much must be left, in the plan's mean
  // legs, before a replan asks for more (< 0 disables).
  double delta_spare = 0.999;
  double spare_legs = 1.5;
  BeliefOptions belief;
  double belief_period_s = 1.0;  // > 0
  // The thresholds of the forecast checks (< 0 disables). Empty: the measured delta_b and
  // delta_p, and the task check off. The task check is off by default because Alg. 1 then runs
  // at the leg's start on a forecast of the whole leg, a harsher question than the measured
  // check asks near its end (it gives tasks up that the measured check keeps).
  std::optional<double> forecast_delta_b, forecast_delta_p, forecast_delta_t;
  bool use_scenarios = true;
  bool IsValid(std::string* error) const;
};

// What the supervisor sees each tick (energy monitor, guidance).
struct SupervisorInput {
  double time_s = 0.0;                // the tick's time (non-decreasing): the low-voltage timer
  double voltage_v = 0.0;             // V_m
  double battery_energy_j = 0.0;      // E_b
  double plan_energy_j = 0.0;         // E_p
  double task_energy_j = 0.0;         // E_t
  double distance_remaining_m = 0.0;  // S_bc of the current leg
  double trajectory_length_m = 0.0;   // S_ac of the current leg
  // Belief checks: the battery's usable energy left and its spread (the onboard estimator's;
  // NaN: the plan's H_b less E_b), the anemometer's mean wind since launch (none: no wind).
  double usable_j = std::numeric_limits<double>::quiet_NaN();
  double usable_std_j = std::numeric_limits<double>::quiet_NaN();
  std::optional<Eigen::Vector2d> mean_wind_mps;
  bool shore_in_range = true;  // a replan can be asked (check 3b asks only then)
  // The weather has been measured long enough to price legs in (a replan asked before prices
  // them on the forecast): the plan check waits for it between task boundaries.
  bool weather_known = true;
  // Belief checks: the measured weather's extra energy (weather_correction.hpp): on the way home
  // from here (BeliefQuery::home_extra_j), per leg of the belief's route (leg_extra_j), and per
  // whole leg, what a completed leg is measured against. Empty and 0: none.
  double home_weather_extra_j = 0.0;
  std::vector<double> leg_weather_extra_j, whole_leg_weather_extra_j;
  // The forecaster's energy over its horizon (J); NaN: no forecast, the forecast checks skipped.
  double forecast_energy_j = std::numeric_limits<double>::quiet_NaN();
};

enum class SupervisorMode { kFollowingPlan, kHoldingForReplan, kReturningHome, kEmergency, kDone };
enum class Recourse { kContinue, kTaskSkip, kReplan, kReturnHome, kEmergency };

// Why kReturnHome fired (the return_home event's "reason"): battery (S_b), safe_return (the
// belief's point of safe return) or low_voltage.
enum class ReturnReason { kNone, kBattery, kSafeReturn, kLowVoltage };
// Why kReplan fired on belief checks (protocol/replan.hpp): usable, budget or spare.
using protocol::ReplanReason;

const char* to_string(SupervisorMode mode);
const char* to_string(Recourse recourse);
const char* to_string(ReturnReason reason);
const char* to_string(ReplanReason reason);

struct SupervisorDecision {
  Recourse recourse = Recourse::kContinue;               // what this tick triggered
  SupervisorMode mode = SupervisorMode::kFollowingPlan;  // the state after the tick
  // Survivals as evaluated this tick; NaN where not evaluated (paused, latched, no current leg).
  double s_b = std::numeric_limits<double>::quiet_NaN();
  double s_p = std::numeric_limits<double>::quiet_NaN();
  double s_t = std::numeric_limits<double>::quiet_NaN();
  std::optional<TaskSkipResult> skip;                // when Alg. 1 ran
  std::string skipped_task;                          // the task given up (kTaskSkip)
  ReturnReason return_reason = ReturnReason::kNone;  // set with kReturnHome
  ReplanReason replan_reason = ReplanReason::kNone;  // set with kReplan (belief checks)
  // Belief checks: the latest evaluation of the belief (while it is evaluated: following the
  // plan, holding for a replan, returning home).
  std::optional<BeliefSummary> belief;
  // How long V_m has been below V_low up to this tick; NaN when not below (or disabled).
  double low_voltage_s = std::numeric_limits<double>::quiet_NaN();
  // The survivals at the forecast energies (E + forecast); NaN where not evaluated.
  double s_b_forecast = std::numeric_limits<double>::quiet_NaN();
  double s_p_forecast = std::numeric_limits<double>::quiet_NaN();
  double s_t_forecast = std::numeric_limits<double>::quiet_NaN();
  // A forecast check fired: the recourse came from it (or, for a kept task, Alg. 1 ran on the
  // forecast task energy).
  bool forecast_triggered = false;
};

// What a replan request carries besides location and E(k) (SPEC §3: C, D, E).
struct RecourseRecord {
  std::vector<std::string> completed;
  std::vector<double> completed_energy_j;  // E_t measured on each completed task
  std::vector<std::string> skipped;
};

class Supervisor {
 public:
  // Throws std::invalid_argument when the plan or options are invalid.
  Supervisor(SupervisorPlan plan, SupervisorOptions options = {});

  SupervisorDecision tick(const SupervisorInput& input);

  // The current leg's target reached, with the task energy E_t it took. Advances to the next
  // task, then the leg home; reaching home ends the mission (kDone). The caller marks o_t.
  void leg_completed(double task_energy_j);
  // A new plan after a replan (the caller marks o_p and o_t); resumes following it.
  void replan_received(SupervisorPlan plan);
  // Belief checks, after a kReplan the shore cannot answer (out of range): keeps the tasks up to
  // the last one after which going home still fits with P >= delta_p, drops the rest and
  // follows the plan again. Returns the ids dropped and the P(fit) of the route kept; no ids
  // when none can be kept (the caller goes home).
  struct ShortenedRoute {
    std::vector<std::string> dropped;
    double p_fit = 0.0;
  };
  ShortenedRoute shorten_route();
  // The belief at the last tick, as a replan request carries it (belief checks; empty else).
  std::optional<protocol::VehicleBelief> belief_report() const;
  // The remaining route's energy at the last tick, at the probabilities `p` (belief checks;
  // empty else).
  std::vector<double> belief_quantiles(const std::vector<double>& p) const;
  // The belief's forecast of the energy over each horizon from the last tick (belief checks and
  // a plan with worlds; empty else): the belief as a mission-scale forecaster.
  std::vector<EnergyAhead> belief_energy_ahead(const std::vector<double>& horizons_s) const;
  // The shore could not be reached (out of range, timeouts): return home instead.
  void replan_failed();
  // A replan asked for more (reason spare) came to nothing: follow the plan as it was.
  void replan_declined();
  // Operator's abort-home command.
  void return_home();
  // While the operator holds the vehicle (pause, go to a waypoint), the plan and task checks
  // (3, 4) pause: the plan is not being flown. The voltage and battery checks still run.
  void set_operator_hold(bool hold) {
    operator_hold_ = hold;
    if (hold) leg_as_planned_ = false;  // the leg resumes from wherever the operator left it
  }
  bool operator_hold() const { return operator_hold_; }

  SupervisorMode mode() const { return mode_; }
  // Belief checks: the latest evaluation (none before the first tick, or on paper checks).
  const std::optional<BeliefSummary>& belief() const { return belief_summary_; }
  // Index of the current task in the plan; == tasks.size() on the leg home.
  int current_index() const { return current_; }
  bool on_home_leg() const { return current_ >= static_cast<int>(plan_.tasks.size()); }
  const SupervisedTask* current_task() const;
  const SupervisorPlan& plan() const { return plan_; }
  const RecourseRecord& record() const { return record_; }
  const SupervisorOptions& options() const { return options_; }

  // The survivals at the given energies (for telemetry), whatever the mode.
  double battery_survival(double e_b) const;
  double plan_survival(double e_p) const;
  double task_survival(double e_t) const;  // NaN off the plan (returning home early)

 private:
  void load(SupervisorPlan plan);
  const LegBelief& current_leg() const;
  bool belief_checks() const { return options_.checks == protocol::SupervisorChecks::kBelief; }
  // The tick's checks after the voltage's (2-5), on paper or belief checks.
  void paper_checks(const SupervisorInput& in, SupervisorDecision& d);
  void belief_checks(const SupervisorInput& in, SupervisorDecision& d);
  // Sets the mode and the recourse of the decision.
  void decide(SupervisorDecision& d, SupervisorMode mode, Recourse recourse);
  // Alg. 1 at the task energy `e_t`, with the remaining tasks' expected costs `cost(i)`.
  template <typename Cost>
  void run_task_skip(const SupervisorInput& in, double e_t, Cost cost, SupervisorDecision& d);
  BeliefQuery belief_query(const SupervisorInput& in, double ahead_j) const;
  void update_belief(const SupervisorInput& in);
  // The belief's route from plan_ (its worlds, or the Gaussian legs).
  BeliefRoute belief_route() const;
  // Belief checks, going home from here: the belief's route becomes the leg home.
  void belief_goes_home();
  // Check 3b: energy to spare for more tasks.
  bool spare(const SupervisorInput& in, const BeliefSummary& b) const;

  SupervisorOptions options_;
  SupervisorPlan plan_;
  int current_ = 0;
  SupervisorMode mode_ = SupervisorMode::kFollowingPlan;
  RecourseRecord record_;
  bool operator_hold_ = false;
  // When V_m went below V_low (kept across plans: the battery does not care about the plan).
  std::optional<double> low_voltage_since_s_;
  bool scenarios_ = false;
  EmpiricalSurvival plan_scenarios_;
  std::vector<EmpiricalSurvival> leg_scenarios_;  // tasks..., home
  // Belief checks.
  MissionBelief belief_;
  std::optional<BeliefSummary> belief_summary_;
  double belief_s_t_ = std::numeric_limits<double>::quiet_NaN();  // at the belief's last update
  std::optional<SupervisorInput> last_input_;
  double next_belief_s_ = -std::numeric_limits<double>::infinity();
  bool leg_as_planned_ = true;           // the current leg is flown from its planned start
  bool at_boundary_ = false;             // a task was just done: check 3b is due
  std::optional<double> leg_started_s_;  // when the current leg started (ticks' time)
};

}  // namespace waverley::agent
