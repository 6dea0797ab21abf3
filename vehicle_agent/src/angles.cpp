#include "waverley/agent/angles.hpp"

#include <cmath>

namespace waverley::agent {

double wrap_angle(double a) {
  if (!std::isfinite(a)) return a;
  if (a > -kPi && a <= kPi) return a;
  double w = std::fmod(a + kPi, 2.0 * kPi);  // (-2pi, 2pi)
  if (w <= 0.0) w += 2.0 * kPi;              // (0, 2pi]
  return w - kPi;                            // (-pi, pi]
}

}  // namespace waverley::agent
