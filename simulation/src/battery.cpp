#include "waverley/simulation/battery.hpp"

#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace waverley::simulation {
namespace {

// The 12 V SLA curve documented in battery.hpp.
constexpr std::array<double, 12> kSoc = {0.00, 0.05, 0.10, 0.20, 0.30, 0.40,
                                         0.50, 0.60, 0.70, 0.80, 0.90, 1.00};
constexpr std::array<double, 12> kVoc = {10.50, 11.40, 11.80, 11.92, 12.02, 12.12,
                                         12.22, 12.32, 12.43, 12.54, 12.66, 12.80};

}  // namespace

bool BatteryOptions::IsValid(std::string* error) const {
  if (!(initial_state_of_charge > 0.0 && initial_state_of_charge <= 1.0)) {
    return invalid(error, "battery.initial_state_of_charge must be in (0, 1]");
  }
  if (!(std::isfinite(internal_resistance_ohm) && internal_resistance_ohm >= 0.0)) {
    return invalid(error, "battery.internal_resistance_ohm must be finite and >= 0");
  }
  if (!(std::isfinite(supply_floor_v) && supply_floor_v >= 0.0)) {
    return invalid(error, "battery.supply_floor_v must be finite and >= 0");
  }
  return true;
}

double sla_open_circuit_voltage_v(double soc) {
  soc = std::clamp(soc, 0.0, 1.0);
  std::size_t i = 1;
  while (i + 1 < kSoc.size() && soc > kSoc[i]) ++i;
  const double w = (soc - kSoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
  return kVoc[i - 1] + w * (kVoc[i] - kVoc[i - 1]);
}

Battery::Battery(double capacity_j, double nominal_voltage_v, const BatteryOptions& options)
    : capacity_j_(capacity_j),
      voltage_scale_(nominal_voltage_v / 12.0),
      supply_floor_v_(options.supply_floor_v * voltage_scale_),
      resistance_(options.internal_resistance_ohm),
      initial_soc_(options.initial_state_of_charge),
      soc_(options.initial_state_of_charge) {
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("Battery: " + why);
  if (!(capacity_j > 0.0 && std::isfinite(capacity_j))) {
    throw std::invalid_argument("Battery: capacity_j must be finite and > 0");
  }
  if (!(nominal_voltage_v > 0.0 && std::isfinite(nominal_voltage_v))) {
    throw std::invalid_argument("Battery: nominal_voltage_v must be finite and > 0");
  }
  voltage_v_ = open_circuit_voltage_v();
}

double Battery::open_circuit_voltage_v() const {
  return voltage_scale_ * sla_open_circuit_voltage_v(soc_);
}

double Battery::max_power_w() const {
  if (depleted_) return 0.0;
  const double voc = open_circuit_voltage_v();
  return resistance_ > 0.0 ? voc * voc / (4.0 * resistance_)
                           : std::numeric_limits<double>::infinity();
}

double Battery::power_at_voltage_w(double voltage_v) const {
  const double voc = open_circuit_voltage_v();
  if (depleted_ || voltage_v >= voc) return 0.0;
  if (resistance_ == 0.0) return std::numeric_limits<double>::infinity();
  return voltage_v * (voc - voltage_v) / resistance_;
}

Battery::OperatingPoint Battery::operating_point(double power_w) const {
  OperatingPoint op;
  if (depleted_) {
    op.feasible = power_w <= 0.0;
    return op;
  }
  const double voc = open_circuit_voltage_v();
  const double p = std::max(0.0, power_w);
  if (resistance_ == 0.0) {
    op.voltage_v = voc;
    op.current_a = p / voc;
    return op;
  }
  const double disc = voc * voc - 4.0 * resistance_ * p;
  if (disc < 0.0) {
    // Past the maximum-power point: the terminal voltage collapses.
    op.voltage_v = 0.5 * voc;
    op.current_a = voc / (2.0 * resistance_);
    op.feasible = false;
    return op;
  }
  // The small root, written without cancellation: I = 2P / (V_oc + sqrt(disc)).
  op.current_a = 2.0 * p / (voc + std::sqrt(disc));
  op.voltage_v = voc - op.current_a * resistance_;
  return op;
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
  soc_ = initial_soc_ - energy_used_j_ / capacity_j_;
  if (soc_ <= 0.0) {
    soc_ = 0.0;
    depleted_ = true;
    voltage_v_ = 0.0;
    current_a_ = 0.0;
  }
  return true;
}

}  // namespace waverley::simulation
