// Angle helpers. Headings are radians from east, counter-clockwise (ENU), as everywhere inside.
#pragma once

namespace waverley::agent {

inline constexpr double kPi = 3.14159265358979323846;

// `a` wrapped to (-pi, pi]; +pi stays +pi and -pi maps to +pi. Non-finite input is returned as is.
double wrap_angle(double a);

}  // namespace waverley::agent
