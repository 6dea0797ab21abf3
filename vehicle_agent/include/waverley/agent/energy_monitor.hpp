// Measured energy (SPEC §3): the trapezoidal rule on the measured power P_m = V·I at the battery
// terminals, E_m(k) = (P_m(k) + P_m(k-1))/2 · dt + E_m(k-1), and the datums o_b (switched to
// battery), o_p (plan start) and o_t (task start): E_b = E_m - o_b, E_p = E_m - o_p,
// E_t = E_m - o_t. A datum not yet marked is 0 (the first sample).
#pragma once

#include <string>

namespace waverley::agent {

struct EnergyMonitorOptions {
  // Samples further apart than this are still integrated (the trapezoid is the best estimate
  // there is) but counted in gaps(): the 10 Hz sensor should not leave holes.
  double max_gap_s = 1.0;
  // Time constant of the low-passed voltage the V_lim check uses (0: the raw sample, as the
  // paper). A turn at full thrust sags a small lead-acid battery's terminal voltage below V_lim
  // for a few seconds at any state of charge; an empty battery stays low.
  double voltage_time_constant_s = 5.0;
  bool IsValid(std::string* error) const;
};

class EnergyMonitor {
 public:
  explicit EnergyMonitor(EnergyMonitorOptions options = {});

  // A sample at time t (s) of terminal voltage (V) and current (A, positive discharging).
  // Returns false (and ignores it) when t is not after the previous sample's or not finite.
  bool add_sample(double t_s, double voltage_v, double current_a);

  void mark_battery() { o_b_ = e_m_; }
  void mark_plan_start() { o_p_ = e_m_; }
  void mark_task_start() { o_t_ = e_m_; }

  double energy_j() const { return e_m_; }                         // E_m
  double battery_energy_j() const { return e_m_ - o_b_; }          // E_b
  double plan_energy_j() const { return e_m_ - o_p_; }             // E_p
  double task_energy_j() const { return e_m_ - o_t_; }             // E_t
  double voltage_v() const { return voltage_; }                    // V_m, the latest sample
  double voltage_filtered_v() const { return filtered_voltage_; }  // V_m low-passed
  double power_w() const { return power_; }                        // P_m, the latest sample
  double time_s() const { return t_; }
  bool has_samples() const { return samples_ > 0; }
  long samples() const { return samples_; }
  int gaps() const { return gaps_; }

 private:
  EnergyMonitorOptions options_;
  double e_m_ = 0.0, o_b_ = 0.0, o_p_ = 0.0, o_t_ = 0.0;
  double t_ = 0.0, voltage_ = 0.0, power_ = 0.0, filtered_voltage_ = 0.0;
  long samples_ = 0;
  int gaps_ = 0;
};

}  // namespace waverley::agent
