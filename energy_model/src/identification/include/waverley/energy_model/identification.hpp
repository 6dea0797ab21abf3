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
};

// Throws waverley::Error(kInvalidField) for invalid options (field "/options/<name>"), a log of
// another thruster count, or logs with no rows.
IdentificationResult identify_vessel(const std::vector<VehicleLog>& logs,
                                     const protocol::Vessel& prior,
                                     const IdentificationOptions& options = {},
                                     const ProgressCallback& progress = {});

// The report `waverley identify` prints: every parameter's prior, estimate and sigma, the ones
// not identified with why, the residuals and the solver reports.
nlohmann::json to_json(const IdentificationResult& result);

}  // namespace waverley::energy
