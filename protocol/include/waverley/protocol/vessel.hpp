// Vessel description: hull (3-DOF rigid-body, added-mass and damping coefficients), thrusters
// with their power curves and command maps, the two fixed allocation configurations, hotel load,
// battery and controller settings. SI units throughout; body frame x forward, y port, z up
// (Forward-Port-Up, ENU), yaw counter-clockwise positive. Hydrodynamic derivatives follow the
// SNAME sign convention (added-mass and damping derivatives are negative numbers).
#pragma once

#include "waverley/core/enum_names.hpp"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace waverley::protocol {

inline constexpr int kVesselVersion = 1;

struct Hull {
  double mass_kg = 0.0;
  double x_g_m = 0.0;           // centre of gravity ahead of the body origin
  double inertia_z_kgm2 = 0.0;  // yaw moment of inertia about the body origin
  // Added-mass derivatives (SNAME, negative).
  double x_udot = 0.0, y_vdot = 0.0, y_rdot = 0.0, n_vdot = 0.0, n_rdot = 0.0;
  // Linear damping derivatives (negative).
  double x_u = 0.0, y_v = 0.0, y_r = 0.0, n_v = 0.0, n_r = 0.0;
  // Quadratic damping derivatives X_|u|u, Y_|v|v, N_|r|r (negative).
  double x_uu = 0.0, y_vv = 0.0, n_rr = 0.0;
  // Windage: projected frontal and lateral areas above water, and length overall for the yaw
  // moment arm of the wind.
  double frontal_area_m2 = 0.0;
  double lateral_area_m2 = 0.0;
  double length_m = 0.0;
};

// Electrical power drawn by one thruster as a function of its thrust T (N):
// P = k_forward * T^exponent for T > dead_band, k_reverse * |T|^exponent for T < -dead_band,
// and 0 inside the dead band.
struct PowerCurve {
  double k_forward = 0.0;  // W / N^exponent
  double k_reverse = 0.0;  // W / N^exponent
  double exponent = 1.5;
  double dead_band_n = 0.0;
};

// Thrust -> ESC duty cycle. The command c is
//   linear:      c = k1 |f| + k0                      (the trial ASV's PWM map)
//   square_root: c = sqrt(|f| / k), k = k1 forward, k1_reverse reverse  (propeller T = k n|n|)
// duty = sign(f) c / full_scale, clamped to [-1, 1]; 0 when f = 0 or c < dead_band.
enum class CommandLaw { kLinear, kSquareRoot };
inline constexpr core::EnumName<CommandLaw> kCommandLawNames[] = {
    {CommandLaw::kLinear, "linear"}, {CommandLaw::kSquareRoot, "square_root"}};
constexpr const auto& enum_names(CommandLaw) { return kCommandLawNames; }
struct CommandMap {
  CommandLaw law = CommandLaw::kLinear;
  double k1 = 0.0;
  double k0 = 0.0;
  double k1_reverse = 0.0;  // square_root only
  double dead_band = 0.0;   // in command units
  double full_scale = 1.0;  // command units at duty 1
};

struct Thruster {
  std::string name;
  double x_m = 0.0;  // position in the body frame
  double y_m = 0.0;
  double f_min_n = 0.0;
  double f_max_n = 0.0;
  double time_constant_s = 0.0;  // first-order thrust lag (simulator)
  PowerCurve power;
  CommandMap command;
};

// One fixed-azimuth allocation configuration: the azimuth of every thruster (rad, from the body
// x axis towards port) and the QP weights min f'Wf + s'Qs subject to T(alpha) f = tau + s.
struct AllocationConfig {
  std::vector<double> azimuth_rad;           // one per thruster
  std::vector<double> thrust_weight;         // diagonal of W, one per thruster
  double slack_weight[3] = {1e5, 1e5, 1e5};  // diagonal of Q for X, Y, N
};

struct Pid {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double output_limit = 0.0;  // |output| bound, N or N·m
};

struct Control {
  double rate_hz = 20.0;
  double cruise_speed_mps = 0.0;  // the speed set-point U
  double max_speed_mps = 0.0;     // allowed range for the cruise-speed optimiser
  double min_speed_mps = 0.0;
  double max_accel_mps2 = 0.0;    // realistic trajectories: surge acceleration limit
  double max_yaw_rate_rps = 0.0;  // realistic trajectories: yaw-rate limit
  double max_yaw_accel_rps2 = 0.0;
  double arrival_radius_m = 0.0;
  double hold_yaw_tolerance_rad = 0.0;
  double los_heading_gate_rad = 0.6283185307179586;  // pi/5: surge set-point 0 beyond this
  Pid surge, yaw;                                    // autopilot
  Pid dp_surge, dp_sway, dp_yaw;                     // dynamic positioning
};

struct Battery {
  double capacity_j = 0.0;
  double capacity_std_j = 0.0;  // sigma of usable capacity (discharge data)
  double nominal_voltage_v = 0.0;
  double warn_voltage_v = 0.0;
  double limit_voltage_v = 0.0;  // V_lim: emergency power save below this
  // The battery model's (energy_model/battery_model.hpp): the internal resistance (0.05 ohm when
  // the file gives none: a 7 Ah SLA's DC resistance with its harness), and the voltage the ESCs'
  // current limit holds the bus at (the warn voltage when the file gives none; 0: no limit).
  double internal_resistance_ohm = 0.05;
  double supply_floor_v = 0.0;
};

struct HotelLoad {
  double mean_w = 0.0;
  double std_w = 0.0;
};

// The joint uncertainty of identified coefficients (written by `waverley identify`): each named
// parameter is its nominal value times exp(delta), delta ~ N(0, covariance), in log space so
// that a factor keeps the coefficient's sign and has median 1. The names are those of
// identifiable_parameters(); "power_scale" is one factor on every thruster's power curve and
// "hotel_w" one on hotel.mean_w. The Monte Carlo draws the named parameters jointly and the
// others independently from the group sigmas below.
struct IdentifiedUncertainty {
  std::vector<std::string> parameters;
  std::vector<std::vector<double>> covariance;  // n x n, symmetric positive definite, log space
  bool empty() const { return parameters.empty(); }
};

// Relative spreads of the Monte Carlo draws for this vessel (log-normal factors with median 1
// and the given sigma of the log); see docs/energy-model.md. `identified`, when not empty,
// replaces the group sigmas for the parameters it names.
struct Uncertainty {
  double added_mass_sigma = 0.10;
  double damping_sigma = 0.10;
  double power_curve_sigma = 0.05;
  IdentifiedUncertainty identified;
};

// The parameters an IdentifiedUncertainty may name, in the order identification reports them:
// the hull's added-mass and damping derivatives under their "hull" keys (without y_rdot and
// n_vdot, which share one factor so that the mass matrix stays symmetric), then "power_scale"
// and "hotel_w".
const std::vector<std::string>& identifiable_parameters();

struct Vessel {
  std::string name;
  std::string description;
  Hull hull;
  std::vector<Thruster> thrusters;
  AllocationConfig autopilot;
  AllocationConfig dynamic_positioning;
  HotelLoad hotel;
  Battery battery;
  Control control;
  Uncertainty uncertainty;
  nlohmann::json provenance;  // free-form: which numbers are measured, derived, assumed
};

}  // namespace waverley::protocol
