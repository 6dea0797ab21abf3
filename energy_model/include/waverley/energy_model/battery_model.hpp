// One battery model for the plant, the planner and the onboard supervisor: an open-circuit
// voltage V_oc(soc) behind an internal resistance R (a Thevenin model without the RC branch),
// with the state of charge falling by the terminal energy, soc = soc_0 - E / capacity (the
// budget and the supervisor count terminal energy, E_m = integral V I dt).
//
// Under a terminal power P the current solves P = V I, V = V_oc(soc) - I R:
//   I = 2 P / (V_oc + sqrt(V_oc^2 - 4 R P))   (the root with the higher terminal voltage)
// and there is no solution above P_max = V_oc^2 / (4 R).
//
// Usable energy: a battery cannot give all its charge. Under a load P the terminal voltage
// reaches the cut-off V_c with charge still in it, at the state of charge where
// V_oc(soc) = V_c + R P / V_c. V_c is the higher of the supervisor's limit V_lim and the ESCs'
// supply floor (below the floor the ESCs throttle the thrusters, so the vehicle slows, which the
// planner's route flights simulate). Below the cut-off at the hotel load the electronics brown
// out: nothing there can be spent. So a plan and a supervisor count the energy down to it, not
// the nameplate capacity x charge; a larger load (a cruise, a turn) meets the cut-off sooner,
// which is where the flights see the thrust throttled.

// Open-circuit voltage of a 12 V sealed lead-acid battery (an assumption: typical rest-voltage
// tables of SLA/AGM manufacturers, 12.8 V full to 11.8 V at 10 % and a knee below it), piecewise
// linear in the state of charge, scaled by nominal_voltage_v / 12 for other batteries:
//   soc   0.00  0.05  0.10  0.20  0.30  0.40  0.50  0.60  0.70  0.80  0.90  1.00
//   V_oc  10.50 11.40 11.80 11.92 12.02 12.12 12.22 12.32 12.43 12.54 12.66 12.80
#pragma once

#include "waverley/protocol/vessel.hpp"

namespace waverley::energy {

// V_oc of the 12 V SLA curve above at state of charge `soc` (clamped to [0, 1]).
double sla_open_circuit_voltage_v(double soc);
// Its inverse: the state of charge whose V_oc is `voltage_v` (clamped to [0, 1]).
double sla_state_of_charge(double voltage_v);
// dV_oc/dsoc of the curve at `soc` (V per unit of charge; the segment's slope).
double sla_slope_v(double soc);

struct BatteryModel {
  double capacity_j = 0.0;      // of a full battery, > 0
  double capacity_std_j = 0.0;  // its spread (discharge data)
  double nominal_voltage_v = 12.0;
  double internal_resistance_ohm = 0.05;
  double limit_voltage_v = 0.0;  // V_lim: the supervisor's emergency cut-off (0: none)
  double supply_floor_v = 0.0;   // the ESCs hold the bus at or above this (0: no limit)

  // A 12 V-scaled SLA battery with the vessel files' default resistance and a supply floor of
  // 10.5 V (scaled), no V_lim.
  static BatteryModel sla(double capacity_j, double nominal_voltage_v);

  double open_circuit_voltage_v(double soc) const;
  double state_of_charge_at(double open_circuit_v) const;  // inverse of the above
  double slope_v(double soc) const;                        // dV_oc/dsoc

  struct OperatingPoint {
    double voltage_v = 0.0;
    double current_a = 0.0;
    bool feasible = true;  // false: P exceeds P_max (voltage collapse)
  };
  OperatingPoint operating_point(double soc, double power_w) const;
  double max_power_w(double soc) const;
  // The terminal power at which the terminal voltage is `voltage_v` at `soc`:
  // v (V_oc - v) / R (0 when v >= V_oc; infinite for R = 0).
  double power_at_voltage_w(double soc, double voltage_v) const;

  // The cut-off voltage V_c: the higher of V_lim and the supply floor (0: none).
  double cutoff_voltage_v() const;
  // The lowest state of charge at which `load_w` keeps the terminal voltage at or above V_c
  // (0 without a cut-off).
  double cutoff_state_of_charge(double load_w) const;
  // The terminal energy from `soc` down to that state of charge (0 when already below).
  double usable_energy_j(double soc, double load_w) const;
  // Its spread from the capacity's: (soc - cutoff) x capacity_std_j.
  double usable_energy_std_j(double soc, double load_w) const;

  bool IsValid(std::string* error) const;
};

// The vessel's battery.
BatteryModel battery_model(const protocol::Battery& battery);

}  // namespace waverley::energy
