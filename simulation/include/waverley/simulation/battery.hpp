// The plant's battery: the shared battery model (energy_model/battery_model.hpp: open-circuit
// voltage behind an internal resistance, terminal-energy accounting) with a state. The
// operating point at the start of each draw sets the terminal voltage and current; above
// P_max = V_oc^2 / (4 R) the voltage collapses, the electronics brown out and the battery is
// reported depleted, as it is when the state of charge reaches 0. Depletion latches: from then
// on the battery delivers nothing (0 V, 0 A). With a supply floor (the vessel's supply_floor_v,
// on by default) the plant's ESCs limit the thrusters' power so that the terminal voltage stays
// at or above it, so a collapse takes a hotel load alone beyond P_max.
#pragma once

#include "waverley/energy_model/battery_model.hpp"

#include <optional>
#include <string>

namespace waverley::simulation {

using energy::sla_open_circuit_voltage_v;

struct BatteryOptions {
  double initial_state_of_charge = 1.0;  // (0, 1]
  // Overrides of the battery model's internal resistance (>= 0) and supply floor (>= 0; 0: no
  // limit). Without the floor a turn at full thrust (over 1 kW on the trial ASV's curves) would
  // pull a 7 Ah SLA past its maximum-power point at any state of charge.
  std::optional<double> internal_resistance_ohm;
  std::optional<double> supply_floor_v;
  // true: the usable capacity is drawn once from N(capacity_j, capacity_std_j) of the vessel
  // (the discharge data's spread); false: the vessel's capacity_j exactly.
  bool draw_capacity = true;

  bool IsValid(std::string* error) const;
};

class Battery {
 public:
  // Throws std::invalid_argument for an invalid model or options.
  explicit Battery(energy::BatteryModel model, const BatteryOptions& options = {});
  // A 12 V-scaled SLA (energy::BatteryModel::sla).
  Battery(double capacity_j, double nominal_voltage_v, const BatteryOptions& options = {});

  using OperatingPoint = energy::BatteryModel::OperatingPoint;
  // The terminal voltage and current under `power_w` (>= 0) at the present state of charge.
  OperatingPoint operating_point(double power_w) const;

  // Delivers `power_w` at the terminals for `dt_s` seconds (the operating point at the start of
  // the interval). Returns false (and latches depleted) when it cannot.
  bool draw(double power_w, double dt_s);

  const energy::BatteryModel& model() const { return model_; }
  double capacity_j() const { return model_.capacity_j; }
  double state_of_charge() const { return soc_; }
  double energy_used_j() const { return energy_used_j_; }
  double open_circuit_voltage_v() const { return model_.open_circuit_voltage_v(soc_); }
  // At the last draw (open circuit before the first); 0 once depleted.
  double terminal_voltage_v() const { return voltage_v_; }
  double current_a() const { return current_a_; }
  double max_power_w() const { return depleted_ ? 0.0 : model_.max_power_w(soc_); }
  // The terminal power at which the terminal voltage is `voltage_v` (0 when depleted).
  double power_at_voltage_w(double voltage_v) const {
    return depleted_ ? 0.0 : model_.power_at_voltage_w(soc_, voltage_v);
  }
  double supply_floor_v() const { return model_.supply_floor_v; }  // 0: no limit
  bool depleted() const { return depleted_; }

 private:
  energy::BatteryModel model_;
  double initial_soc_;
  double soc_;
  double energy_used_j_ = 0.0;
  double voltage_v_ = 0.0;
  double current_a_ = 0.0;
  bool depleted_ = false;
};

}  // namespace waverley::simulation
