#include "waverley/energy_model/power_curve.hpp"

#include <cmath>

namespace waverley::energy {

double thruster_power_w(const protocol::PowerCurve& curve, double thrust_n) {
  double k;
  if (thrust_n > curve.dead_band_n) {
    k = curve.k_forward;
  } else if (thrust_n < -curve.dead_band_n) {
    k = curve.k_reverse;
  } else {
    return 0.0;
  }
  const double magnitude = std::abs(thrust_n);
  // Exponent 1.5 (propeller power ~ n^3 ~ T^1.5) is the usual case and sits in the Monte Carlo
  // inner loop: sqrt is several times cheaper than pow.
  if (curve.exponent == 1.5) return k * magnitude * std::sqrt(magnitude);
  return k * std::pow(magnitude, curve.exponent);
}

}  // namespace waverley::energy
