// The battery's capacity C and internal resistance R (shared by the logs) and each log's state
// of charge at its start, from the logged terminal voltage and current against the shared
// battery model (battery_model.hpp): for every voltage sample k of log i
//   V_k = V_oc(soc_0,i - E_k / C) - I_k R
// with E_k the terminal energy since the log's first sample (its E column, or V I integrated).
// Least squares with Ceres on hand-written derivatives of the piecewise-linear curve; C is a log
// factor on the prior's. A parameter counts as identified when the data give it a small sigma
// and the logs excite it: a charge span that moves the open-circuit voltage (on the flat middle
// of a lead-acid curve a few percent of charge moves it by millivolts), and a current that varies.
// Private to the identification target.
#pragma once

#include "waverley/energy_model/identification.hpp"
#include "waverley/energy_model/vehicle_log.hpp"
#include "waverley/protocol/vessel.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace waverley::energy::identification {

// One log's voltage samples: each a new power-sensor sample (rows holding the previous sample are
// dropped, as are rows without one), with the terminal energy since the first.
struct BatterySamples {
  std::vector<double> voltage_v, current_a, energy_j;
  std::size_t size() const { return voltage_v.size(); }
};

// The samples of `log` for `battery`; the current is P / V where the log has no I value, the
// energy V I integrated where it has no (complete) E column. Rows below half the nominal voltage
// are not the battery's (a battery that has cut out reads the sensor's noise about 0 V). Throws
// Error(kInvalidField, field `where`) naming the file when its E restarts (falls by more than
// 0.1 % of the capacity) or its current is negative in most samples.
BatterySamples battery_samples(const VehicleLog& log, const protocol::Battery& battery,
                               const std::string& where);

// The fit of `prior`'s capacity and resistance to the logs, with options' thresholds; the
// parameters not identified keep the prior's values, with the reason.
BatteryIdentification fit_battery(const std::vector<VehicleLog>& logs,
                                  const protocol::Battery& prior,
                                  const IdentificationOptions& options);

}  // namespace waverley::energy::identification
