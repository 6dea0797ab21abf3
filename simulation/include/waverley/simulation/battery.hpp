// The battery as an open-circuit voltage behind an internal resistance (Thevenin model without
// the RC branch: the seconds-scale polarisation of a lead-acid cell is well below the power
// sensor's use here, the supervisor's V_lim check). Under a terminal power P the current solves
//   P = V I,  V = V_oc(soc) - I R   =>   R I^2 - V_oc I + P = 0,
//   I = (V_oc - sqrt(V_oc^2 - 4 R P)) / (2 R)
// (the root with the higher terminal voltage: the other one is the far side of the maximum-power
// point, where the battery dissipates more than it delivers). Above P_max = V_oc^2 / (4 R) there
// is no solution: the voltage collapses, the electronics brown out and the battery is reported
// depleted. The state of charge falls by the terminal energy, soc = soc_0 - E / capacity (the
// planner's and the supervisor's budget is terminal energy, E_m = integral V I dt), and the
// battery is depleted when it reaches 0. Depletion latches: from then on the battery delivers
// nothing (0 V, 0 A). With a supply floor (BatteryOptions::supply_floor_v, on by default) the
// plant's ESCs limit the thrusters' power so that the terminal voltage stays at or above it, so
// a collapse takes a hotel load alone beyond P_max.
//
// Open-circuit voltage of a 12 V sealed lead-acid battery (an assumption: typical rest-voltage
// tables of SLA/AGM manufacturers, 12.8 V full to 11.8 V at 10 % and a knee below it), piecewise
// linear in the state of charge, scaled by nominal_voltage_v / 12 for other batteries:
//   soc   0.00  0.05  0.10  0.20  0.30  0.40  0.50  0.60  0.70  0.80  0.90  1.00
//   V_oc  10.50 11.40 11.80 11.92 12.02 12.12 12.22 12.32 12.43 12.54 12.66 12.80
#pragma once

#include <string>

namespace waverley::simulation {

struct BatteryOptions {
  double initial_state_of_charge = 1.0;  // (0, 1]
  // 0.05 ohm: a 7 Ah 12 V SLA's datasheet internal resistance (~0.02-0.025 ohm, 1 kHz, full)
  // roughly doubles at DC and part charge, plus the harness, connectors and fuse (assumed).
  double internal_resistance_ohm = 0.05;  // >= 0
  // true: the usable capacity is drawn once from N(capacity_j, capacity_std_j) of the vessel
  // (the discharge data's spread); false: the vessel's capacity_j exactly.
  bool draw_capacity = true;
  // The ESCs' current limit holds the bus at or above this voltage (12 V system; scaled by
  // nominal_voltage_v / 12): a thruster demand the battery could only meet below it gets less
  // thrust instead. 10.5 V is the trial code's warn voltage. Without such a limit a turn at full
  // thrust (over 1 kW on the trial ASV's curves) would pull a 7 Ah SLA past its maximum-power
  // point at any state of charge. 0: no limit.
  double supply_floor_v = 10.5;  // >= 0

  bool IsValid(std::string* error) const;
};

// V_oc of the 12 V SLA curve above at state of charge `soc` (clamped to [0, 1]).
double sla_open_circuit_voltage_v(double soc);

class Battery {
 public:
  // Throws std::invalid_argument for a non-positive capacity or voltage or invalid options.
  Battery(double capacity_j, double nominal_voltage_v, const BatteryOptions& options = {});

  struct OperatingPoint {
    double voltage_v = 0.0;
    double current_a = 0.0;
    bool feasible = true;  // false: P exceeds P_max (voltage collapse)
  };
  // The terminal voltage and current under `power_w` (>= 0) at the present state of charge.
  OperatingPoint operating_point(double power_w) const;

  // Delivers `power_w` at the terminals for `dt_s` seconds (the operating point at the start of
  // the interval). Returns false (and latches depleted) when it cannot.
  bool draw(double power_w, double dt_s);

  double capacity_j() const { return capacity_j_; }
  double state_of_charge() const { return soc_; }
  double energy_used_j() const { return energy_used_j_; }
  double open_circuit_voltage_v() const;
  // At the last draw (open circuit before the first); 0 once depleted.
  double terminal_voltage_v() const { return voltage_v_; }
  double current_a() const { return current_a_; }
  double max_power_w() const;
  // The terminal power at which the terminal voltage is `voltage_v`: v (V_oc - v) / R (0 when
  // v >= V_oc or depleted; infinite for R = 0).
  double power_at_voltage_w(double voltage_v) const;
  double supply_floor_v() const { return supply_floor_v_; }  // scaled; 0: no limit
  bool depleted() const { return depleted_; }

 private:
  double capacity_j_;
  double voltage_scale_;
  double supply_floor_v_;
  double resistance_;
  double initial_soc_;
  double soc_;
  double energy_used_j_ = 0.0;
  double voltage_v_ = 0.0;
  double current_a_ = 0.0;
  bool depleted_ = false;
};

}  // namespace waverley::simulation
