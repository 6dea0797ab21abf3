// The battery's state of charge and internal resistance, estimated onboard from the power
// sensor's voltage and current, as PX4's battery estimator does: the voltage is compensated for
// the load (V + I R) and R is estimated online. Here both are the state of a small extended
// Kalman filter, x = [soc, R], on the shared battery model (energy_model/battery_model.hpp):
//   predict   soc <- soc - V I dt / capacity      (terminal energy, as the plant counts it)
//             R   <- R + random walk
//   update    V_m = V_oc(soc) - I R + noise        (H = [dV_oc/dsoc, -I])
// On the flat middle of a lead-acid curve the voltage says little about the charge and the
// filter counts energy; near the knee it corrects the count. The usable energy left is the
// model's from the estimated charge down to the cut-off at a load (the hotel load: what the
// plan counts), with the spread of the charge and the capacity.
#pragma once

#include "waverley/energy_model/battery_model.hpp"

#include <Eigen/Core>

#include <string>

namespace waverley::agent {

struct BatteryEstimatorOptions {
  double initial_soc_std = 0.005;  // the launch charge as the plan states it, +- this
  double initial_resistance_std_ohm = 0.02;
  double resistance_walk_ohm_per_sqrt_s = 1e-4;  // how fast R may drift (temperature, ageing)
  // The voltage's noise and the curve's error for this battery (rest-voltage tables are typical,
  // not this battery's; the seconds-scale polarisation is not modelled): 0.05 V.
  double voltage_std_v = 0.05;
  // Samples below this current carry no information on R (and little on the charge).
  double min_current_a = 0.5;
  // The voltage corrects the count at most this often: the curve's error is not white, and a
  // 10 Hz update would trust it a hundred times over in ten seconds.
  double update_period_s = 1.0;
  bool IsValid(std::string* error) const;
};

class BatteryEstimator {
 public:
  // `model`: the vessel's battery; `state_of_charge`: the charge at launch (the plan's).
  BatteryEstimator(const energy::BatteryModel& model, double state_of_charge,
                   BatteryEstimatorOptions options = {});

  // A power-sensor sample (times strictly increasing; others are ignored).
  void add_sample(double t_s, double voltage_v, double current_a);

  double state_of_charge() const { return x_(0); }
  double state_of_charge_std() const;
  double resistance_ohm() const { return x_(1); }
  double resistance_std_ohm() const;
  // The load-compensated open-circuit voltage of the last sample, V + I R.
  double open_circuit_voltage_v() const { return voc_; }
  // Usable energy left at `load_w` (battery_model.hpp), and its spread.
  double usable_energy_j(double load_w) const;
  double usable_energy_std_j(double load_w) const;
  const energy::BatteryModel& model() const { return model_; }

 private:
  energy::BatteryModel model_;
  BatteryEstimatorOptions options_;
  Eigen::Vector2d x_;
  Eigen::Matrix2d p_;
  double t_ = 0.0, last_power_w_ = 0.0, voc_ = 0.0, next_update_s_ = 0.0;
  bool started_ = false;
};

}  // namespace waverley::agent
