// Identification of a thruster's power curve from a bollard table (thrust, power) with Ceres:
// P = k_dir |T|^a with separate forward/reverse k and a shared exponent, fitted on relative
// residuals so that small and large thrusts weigh alike. Built as its own target
// (waverley_identification) so that the onboard agent does not link Ceres.
#pragma once

#include "waverley/protocol/vessel.hpp"

#include <string>
#include <vector>

namespace waverley::energy {

struct PowerSample {
  double thrust_n;  // negative = reverse
  double power_w;
};

struct PowerCurveFitOptions {
  double initial_exponent = 1.5;
  bool fit_exponent = true;  // false: keep initial_exponent fixed
  double dead_band_n = 0.0;  // copied into the result
  int max_iterations = 100;
  bool IsValid(std::string* error) const;
};

struct PowerCurveFit {
  protocol::PowerCurve curve;
  double max_relative_error = 0.0;  // over the table
  double rms_relative_error = 0.0;
  bool converged = false;
  std::string report;  // Ceres BriefReport
};

// Throws waverley::Error(kInvalidField) when the table has no forward point, a non-positive
// power, or a zero thrust.
PowerCurveFit fit_power_curve(const std::vector<PowerSample>& table,
                              const PowerCurveFitOptions& options = {});

// The Blue Robotics T200 bollard table of ../shared/VESSELS.md (12 V), the default fit input.
std::vector<PowerSample> t200_12v_table();
std::vector<PowerSample> t200_16v_table();

}  // namespace waverley::energy
