// Identification of a vessel's uncertain coefficients from logged missions (Ceres), for
// `waverley identify`. From the agent's timeseries.csv (or a real vehicle's log in the same
// columns) it fits, as log factors on the prior vessel's values:
//  - power: the hotel load and one scale on every thruster's power curve, from the measured
//    power against the curves at the thrusts the logged duties give (through the inverse command
//    map and the thrusters' first-order lag);
//  - hull: the added-mass and damping derivatives of the 3-DOF model (dynamics.hpp), by output
//    error over short windows: the body force the duties give drives the model from each
//    window's initial velocity (estimated with the coefficients), and the simulated u, v, r are
//    compared with the logged estimate. See docs/identification.md.
//  - battery: the capacity C and internal resistance R shared by all logs, and each log's state
//    of charge at its start, from the logged terminal voltage against the shared battery model
//    (battery_model.hpp): V = V_oc(soc_0 - E / C) - I R, E the terminal energy since the log's
//    start. Written into the vessel's battery block when the logs pin them down.
// The covariance of the identified factors (ceres::Covariance) becomes the vessel's
// uncertainty.identified block, so that the next plan's spread reflects the data. A parameter the
// data do not excite (no information, or not enough to halve the prior's spread) keeps its prior
// value and spread, and the result says why. Calm water is assumed: wind and current are not in
// the fitted model, so logs flown in them bias the hull's damping (the residuals show it).
// Shoreside only (waverley_identification links Ceres).
#pragma once

#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/energy_model/vehicle_log.hpp"
#include "waverley/protocol/vessel.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace waverley::energy {

struct IdentificationOptions {
  // Output-error window length (s): several times the slowest hull response (the trial ASV's
  // surge time constant is about 5 s) and the logged velocity's error correlation, so that
  // each window's unknown initial velocity costs little of its information. Windows also break
  // at gaps in the log and where the battery limited the thrust.
  double window_s = 30.0;
  double max_gap_s = 0.5;  // a longer time step splits the log
  // A parameter counts as identified when the data alone give it a sigma (log space, with the
  // residuals' autocorrelation accounted for) at most this fraction of the prior's sigma.
  double identified_sigma_ratio = 0.5;
  // Estimates more than this factor away from the prior value (either way) are rejected as
  // implausible (unmodelled wind, current or a wrong vessel file), keeping the prior.
  double max_factor = 5.0;
  // Battery (battery_fit.cpp). The capacity counts as identified when the data give it a
  // relative sigma at most max_capacity_sigma (3 %: a 10 % fade, the kind an ageing lead-acid
  // battery shows, then stands out at more than 3 sigma) and some log's charge span moves the
  // open-circuit voltage by at least min_ocv_span_v (per 12 V of nominal voltage; 0.1 V is twice
  // the 0.05 V the onboard estimator allows for the curve's own error, below which C would be
  // fitted to that error: on the flat middle of a lead-acid curve that is 10 % of charge).
  double max_capacity_sigma = 0.03;
  double min_ocv_span_v = 0.1;
  // The resistance counts as identified when its sigma is at most max_resistance_sigma of the
  // larger of the prior's and the estimate's, and some log's current varies (5-95 %) enough to
  // move the voltage by min_sag_span_v (per 12 V) at that resistance: five times the trial power
  // sensor's voltage noise, and more than the unmodelled seconds-scale polarisation adds to a
  // load step's sag.
  double max_resistance_sigma = 0.1;
  double min_sag_span_v = 0.05;
  int max_iterations = 100;  // per Ceres solve
  int threads = 1;           // Ceres evaluation threads
  std::string name;          // the identified vessel's name; empty: "<prior name>-identified"
  bool IsValid(std::string* error) const;
};

// One identifiable parameter (protocol::identifiable_parameters()) as fitted.
struct ParameterEstimate {
  std::string name;
  std::string group;         // "added_mass", "damping" or "power"
  double prior = 0.0;        // the prior vessel's value (power_scale: 1, on its curves)
  double estimate = 0.0;     // the identified value; the prior when not identified
  double prior_sigma = 0.0;  // log-space sigma of the prior
  double sigma = 0.0;        // log-space sigma from the data; infinite when not excited
  bool identified = false;
  std::string reason;  // why not, when not identified
};

// How well one model explains the logs: RMS residual per channel before (prior vessel) and after.
struct FitResidual {
  std::string channel;  // "power_w", "u_mps", "v_mps", "r_rps"
  double prior_rms = 0.0;
  double identified_rms = 0.0;
  std::size_t samples = 0;
};

// One battery parameter as fitted, in its own units (J, ohm).
struct BatteryParameterEstimate {
  std::string name;       // "capacity_j" or "internal_resistance_ohm"
  double prior = 0.0;     // the prior vessel's
  double estimate = 0.0;  // the fitted value when identified; the prior's otherwise
  double fitted = 0.0;    // the last fit's value, also when not identified (the prior's if never)
  double sigma = 0.0;     // from the data (Ceres covariance, inflated); infinite when never fitted
  bool identified = false;
  std::string reason;  // why not, when not identified
};

// What the logs say about the battery (battery_fit.cpp).
struct BatteryIdentification {
  BatteryParameterEstimate capacity, resistance;
  // Written into the vessel's capacity_std_j: the prior's spread of one discharge's capacity
  // and the estimate's sigma in quadrature when the capacity is identified, else the prior's.
  double capacity_std_j = 0.0;
  // Each log's state of charge at its first voltage sample and its sigma (NaN for a log without
  // voltage samples).
  std::vector<double> initial_soc, initial_soc_sigma;
  std::size_t samples = 0;      // voltage samples fitted (one per power-sensor sample)
  double ocv_span_v = 0.0;      // the largest open-circuit voltage change within one log
  double current_span_a = 0.0;  // the largest 5-95 % current range within one log
  // RMS voltage residual with the prior's C and R (each log's soc_0 fitted) and as identified.
  double prior_rms_v = 0.0, identified_rms_v = 0.0;
  double inflation = 1.0;  // residual autocorrelation inflation of the covariance
  bool converged = true;
  std::string report;  // Ceres BriefReport of the final solve
};

struct IdentificationResult {
  std::vector<ParameterEstimate> parameters;  // in identifiable_parameters() order
  std::vector<FitResidual> residuals;
  // The identified factors' covariance (log space), merged with the prior's own identified
  // block for parameters not identified this time.
  protocol::IdentifiedUncertainty joint;
  // The prior with the identified values, the joint block and provenance naming the logs.
  protocol::Vessel vessel;
  std::size_t rows = 0, power_samples = 0, windows = 0;
  // Residual autocorrelation inflation of the covariance ((1 + rho) / (1 - rho) per model).
  double power_inflation = 1.0, hull_inflation = 1.0;
  bool converged = false;                 // every Ceres solve converged
  std::string power_report, hull_report;  // Ceres BriefReport of the final solves
  BatteryIdentification battery;
};

// Throws waverley::Error(kInvalidField) for invalid options (field "/options/<name>"), a log of
// another thruster count, logs with no rows, and a log whose battery columns cannot be what the
// battery model counts (field "/logs/<i>": an energy count E that restarts, a current I that is
// negative in most rows).
IdentificationResult identify_vessel(const std::vector<VehicleLog>& logs,
                                     const protocol::Vessel& prior,
                                     const IdentificationOptions& options = {},
                                     const ProgressCallback& progress = {});

// The report `waverley identify` prints: every parameter's prior, estimate and sigma, the ones
// not identified with why, the residuals and the solver reports.
nlohmann::json to_json(const IdentificationResult& result);

}  // namespace waverley::energy
