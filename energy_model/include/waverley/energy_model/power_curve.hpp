// Thrust -> electrical power of one thruster (see protocol::PowerCurve for the model).
#pragma once

#include "waverley/protocol/vessel.hpp"

namespace waverley::energy {

double thruster_power_w(const protocol::PowerCurve& curve, double thrust_n);

}  // namespace waverley::energy
