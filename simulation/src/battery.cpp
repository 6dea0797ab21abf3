#include "waverley/simulation/battery.hpp"

#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace waverley::simulation {
namespace {

energy::BatteryModel with_overrides(energy::BatteryModel model, const BatteryOptions& o) {
  if (o.internal_resistance_ohm) model.internal_resistance_ohm = *o.internal_resistance_ohm;
  if (o.supply_floor_v) model.supply_floor_v = *o.supply_floor_v;
  return model;
}

}  // namespace

bool BatteryOptions::IsValid(std::string* error) const {
  if (!(initial_state_of_charge > 0.0 && initial_state_of_charge <= 1.0)) {
    return invalid(error, "battery.initial_state_of_charge must be in (0, 1]");
  }
  if (internal_resistance_ohm &&
      !(std::isfinite(*internal_resistance_ohm) && *internal_resistance_ohm >= 0.0)) {
    return invalid(error, "battery.internal_resistance_ohm must be finite and >= 0");
  }
  if (supply_floor_v && !(std::isfinite(*supply_floor_v) && *supply_floor_v >= 0.0)) {
    return invalid(error, "battery.supply_floor_v must be finite and >= 0");
  }
  return true;
}

Battery::Battery(energy::BatteryModel model, const BatteryOptions& options)
    : model_(with_overrides(std::move(model), options)),
      initial_soc_(options.initial_state_of_charge),
      soc_(options.initial_state_of_charge) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("Battery: " + why);
  if (!model_.IsValid(&why)) throw std::invalid_argument("Battery: " + why);
  voltage_v_ = open_circuit_voltage_v();
}

Battery::Battery(double capacity_j, double nominal_voltage_v, const BatteryOptions& options)
    : Battery(energy::BatteryModel::sla(capacity_j, nominal_voltage_v), options) {}

Battery::OperatingPoint Battery::operating_point(double power_w) const {
  if (depleted_) {
    OperatingPoint op;
    op.feasible = power_w <= 0.0;
    return op;
  }
  return model_.operating_point(soc_, power_w);
}

bool Battery::draw(double power_w, double dt_s) {
  if (depleted_) return power_w <= 0.0;
  const OperatingPoint op = operating_point(power_w);
  if (!op.feasible) {
    depleted_ = true;
    voltage_v_ = 0.0;
    current_a_ = 0.0;
    return false;
  }
  voltage_v_ = op.voltage_v;
  current_a_ = op.current_a;
  energy_used_j_ += std::max(0.0, power_w) * dt_s;
  soc_ = initial_soc_ - energy_used_j_ / model_.capacity_j;
  if (soc_ <= 0.0) {
    soc_ = 0.0;
    depleted_ = true;
    voltage_v_ = 0.0;
    current_a_ = 0.0;
  }
  return true;
}

}  // namespace waverley::simulation
