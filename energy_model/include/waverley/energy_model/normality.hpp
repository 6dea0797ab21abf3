// Anderson-Darling test of normality with mean and variance estimated from the data
// (D'Agostino & Stephens 1986, case 3): A*^2 = A^2 (1 + 0.75/n + 2.25/n^2); normality is rejected
// at 5 % when A*^2 > 0.752.
#pragma once

#include <vector>

namespace waverley::energy {

inline constexpr double kAndersonDarlingCritical5 = 0.752;

struct NormalityTest {
  double statistic = 0.0;  // A*^2
  bool rejected = false;   // at 5 %
  bool tested = false;     // false for fewer than 8 values or zero spread
};

// `values` is sorted in place.
NormalityTest anderson_darling(std::vector<double>& values);

}  // namespace waverley::energy
