#include "waverley/energy_model/cruise_speed.hpp"

#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/error.hpp"

#include <nlopt.hpp>

#include <cmath>

namespace waverley::energy {

bool CruiseSpeedOptions::IsValid(std::string* error) const {
  if (min_speed_mps < 0.0) return *error = "min_speed_mps: expected a number >= 0", false;
  if (max_speed_mps < 0.0) return *error = "max_speed_mps: expected a number >= 0", false;
  if (max_speed_mps > 0.0 && min_speed_mps >= max_speed_mps) {
    return *error = "max_speed_mps: expected a number above min_speed_mps", false;
  }
  if (!(tolerance_mps > 0.0)) return *error = "tolerance_mps: expected a positive number", false;
  return true;
}

namespace {

struct Objective {
  const LegEnergyModel* model;
  SampleModel sample;
  int evaluations = 0;

  PowerBreakdown power(double speed) const {
    ReferenceState state;
    state.nu = Vector3(speed, 0.0, 0.0);
    return model->power(sample, state);
  }
};

double energy_per_m(unsigned /*n*/, const double* x, double* grad, void* data) {
  auto* objective = static_cast<Objective*>(data);
  ++objective->evaluations;
  if (grad != nullptr) grad[0] = 0.0;  // derivative-free algorithm
  return objective->power(x[0]).total_w() / x[0];
}

}  // namespace

double cruise_energy_per_m(const protocol::Vessel& vessel, double speed_mps) {
  const LegEnergyModel model(vessel);
  const Objective objective{&model, nominal_sample_model(vessel, protocol::Environment{})};
  return objective.power(speed_mps).total_w() / speed_mps;
}

CruiseSpeed optimal_cruise_speed(const protocol::Vessel& vessel,
                                 const CruiseSpeedOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(ErrorCode::kInvalidField, error);
  const double lo = options.min_speed_mps > 0.0 ? options.min_speed_mps
                                                : std::max(vessel.control.min_speed_mps, 0.05);
  const double hi =
      options.max_speed_mps > 0.0 ? options.max_speed_mps : vessel.control.max_speed_mps;
  if (!(hi > lo)) {
    throw Error(ErrorCode::kInvalidField,
                "expected max_speed_mps above min_speed_mps (and above 0.05 m/s)",
                "/control/max_speed_mps");
  }
  const LegEnergyModel model(vessel);
  Objective objective{&model, nominal_sample_model(vessel, protocol::Environment{})};

  // The objective is smooth and unimodal in U but has no cheap gradient through the allocation
  // QP: a bounded derivative-free local method from the middle of the range suffices; a coarse
  // scan first guards against a saturating thruster making it multimodal.
  double best_u = lo, best_f = HUGE_VAL;
  constexpr int kScan = 24;
  for (int k = 0; k <= kScan; ++k) {
    const double u = lo + (hi - lo) * k / kScan;
    const double f = energy_per_m(1, &u, nullptr, &objective);
    if (f < best_f) best_f = f, best_u = u;
  }
  nlopt::opt opt(nlopt::LN_BOBYQA, 1);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(energy_per_m, &objective);
  opt.set_xtol_abs(options.tolerance_mps);
  opt.set_initial_step((hi - lo) / kScan);
  std::vector<double> x{best_u};
  double f = best_f;
  opt.optimize(x, f);

  CruiseSpeed result;
  result.speed_mps = x[0];
  result.energy_per_m_j = f;
  const PowerBreakdown p = objective.power(x[0]);
  result.propulsion_w = p.propulsion_w;
  result.hotel_w = p.hotel_w;
  const double edge = 10.0 * options.tolerance_mps;
  result.at_bound = x[0] - lo < edge || hi - x[0] < edge;
  result.evaluations = objective.evaluations;
  return result;
}

}  // namespace waverley::energy
