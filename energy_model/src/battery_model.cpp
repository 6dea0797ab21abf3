#include "waverley/energy_model/battery_model.hpp"

#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace waverley::energy {
namespace {

// The 12 V SLA curve documented in battery_model.hpp.
constexpr std::array<double, 12> kSoc = {0.00, 0.05, 0.10, 0.20, 0.30, 0.40,
                                         0.50, 0.60, 0.70, 0.80, 0.90, 1.00};
constexpr std::array<double, 12> kVoc = {10.50, 11.40, 11.80, 11.92, 12.02, 12.12,
                                         12.22, 12.32, 12.43, 12.54, 12.66, 12.80};

// The curve's segment that holds soc: [i - 1, i].
std::size_t segment(double soc) {
  std::size_t i = 1;
  while (i + 1 < kSoc.size() && soc > kSoc[i]) ++i;
  return i;
}

}  // namespace

double sla_open_circuit_voltage_v(double soc) {
  soc = std::clamp(soc, 0.0, 1.0);
  const std::size_t i = segment(soc);
  const double w = (soc - kSoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
  return kVoc[i - 1] + w * (kVoc[i] - kVoc[i - 1]);
}

double sla_state_of_charge(double voltage_v) {
  if (voltage_v <= kVoc.front()) return 0.0;
  if (voltage_v >= kVoc.back()) return 1.0;
  std::size_t i = 1;
  while (i + 1 < kVoc.size() && voltage_v > kVoc[i]) ++i;
  const double w = (voltage_v - kVoc[i - 1]) / (kVoc[i] - kVoc[i - 1]);
  return kSoc[i - 1] + w * (kSoc[i] - kSoc[i - 1]);
}

double sla_slope_v(double soc) {
  const std::size_t i = segment(std::clamp(soc, 0.0, 1.0));
  return (kVoc[i] - kVoc[i - 1]) / (kSoc[i] - kSoc[i - 1]);
}

BatteryModel BatteryModel::sla(double capacity_j, double nominal_voltage_v) {
  BatteryModel m;
  m.capacity_j = capacity_j;
  m.nominal_voltage_v = nominal_voltage_v;
  m.supply_floor_v = 10.5 * nominal_voltage_v / 12.0;
  return m;
}

double BatteryModel::open_circuit_voltage_v(double soc) const {
  return nominal_voltage_v / 12.0 * sla_open_circuit_voltage_v(soc);
}

double BatteryModel::state_of_charge_at(double open_circuit_v) const {
  return sla_state_of_charge(open_circuit_v * 12.0 / nominal_voltage_v);
}

double BatteryModel::slope_v(double soc) const {
  return nominal_voltage_v / 12.0 * sla_slope_v(soc);
}

BatteryModel::OperatingPoint BatteryModel::operating_point(double soc, double power_w) const {
  OperatingPoint op;
  const double voc = open_circuit_voltage_v(soc);
  const double p = std::max(0.0, power_w);
  const double r = internal_resistance_ohm;
  if (r == 0.0) {
    op.voltage_v = voc;
    op.current_a = p / voc;
    return op;
  }
  const double disc = voc * voc - 4.0 * r * p;
  if (disc < 0.0) {
    // Past the maximum-power point: the terminal voltage collapses.
    op.voltage_v = 0.5 * voc;
    op.current_a = voc / (2.0 * r);
    op.feasible = false;
    return op;
  }
  // The small root, written without cancellation.
  op.current_a = 2.0 * p / (voc + std::sqrt(disc));
  op.voltage_v = voc - op.current_a * r;
  return op;
}

double BatteryModel::max_power_w(double soc) const {
  const double voc = open_circuit_voltage_v(soc);
  return internal_resistance_ohm > 0.0 ? voc * voc / (4.0 * internal_resistance_ohm)
                                       : std::numeric_limits<double>::infinity();
}

double BatteryModel::power_at_voltage_w(double soc, double voltage_v) const {
  const double voc = open_circuit_voltage_v(soc);
  if (voltage_v >= voc) return 0.0;
  if (internal_resistance_ohm == 0.0) return std::numeric_limits<double>::infinity();
  return voltage_v * (voc - voltage_v) / internal_resistance_ohm;
}

double BatteryModel::cutoff_voltage_v() const { return std::max(limit_voltage_v, supply_floor_v); }

double BatteryModel::cutoff_state_of_charge(double load_w) const {
  const double v_c = cutoff_voltage_v();
  if (!(v_c > 0.0)) return 0.0;
  // At the cut-off the terminal voltage is V_c and the current P / V_c.
  return state_of_charge_at(v_c + internal_resistance_ohm * std::max(0.0, load_w) / v_c);
}

double BatteryModel::usable_energy_j(double soc, double load_w) const {
  return std::max(0.0, soc - cutoff_state_of_charge(load_w)) * capacity_j;
}

double BatteryModel::usable_energy_std_j(double soc, double load_w) const {
  return std::max(0.0, soc - cutoff_state_of_charge(load_w)) * capacity_std_j;
}

bool BatteryModel::IsValid(std::string* error) const {
  if (!(std::isfinite(capacity_j) && capacity_j > 0.0)) {
    return invalid(error, "battery capacity_j must be finite and > 0");
  }
  if (!(std::isfinite(capacity_std_j) && capacity_std_j >= 0.0)) {
    return invalid(error, "battery capacity_std_j must be finite and >= 0");
  }
  if (!(std::isfinite(nominal_voltage_v) && nominal_voltage_v > 0.0)) {
    return invalid(error, "battery nominal_voltage_v must be finite and > 0");
  }
  if (!(std::isfinite(internal_resistance_ohm) && internal_resistance_ohm >= 0.0)) {
    return invalid(error, "battery internal_resistance_ohm must be finite and >= 0");
  }
  if (!(std::isfinite(limit_voltage_v) && limit_voltage_v >= 0.0)) {
    return invalid(error, "battery limit_voltage_v must be finite and >= 0");
  }
  if (!(std::isfinite(supply_floor_v) && supply_floor_v >= 0.0)) {
    return invalid(error, "battery supply_floor_v must be finite and >= 0");
  }
  return true;
}

BatteryModel battery_model(const protocol::Battery& b) {
  BatteryModel m;
  m.capacity_j = b.capacity_j;
  m.capacity_std_j = b.capacity_std_j;
  m.nominal_voltage_v = b.nominal_voltage_v;
  m.internal_resistance_ohm = b.internal_resistance_ohm;
  m.limit_voltage_v = b.limit_voltage_v;
  m.supply_floor_v = b.supply_floor_v;
  return m;
}

}  // namespace waverley::energy
