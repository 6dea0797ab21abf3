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
  // In single precision (relative error ~1e-7, far below the curve's own uncertainty and the
  // float scenario storage): glibc's expf/logf cost a fraction of a double pow, and this is the
  // Monte Carlo inner loop.
  const float power =
      std::exp(static_cast<float>(curve.exponent) * std::log(static_cast<float>(magnitude)));
  return k * static_cast<double>(power);
}

}  // namespace waverley::energy
