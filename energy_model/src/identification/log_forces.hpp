// What the logged duties did, row by row: the thrust each thruster delivered (the inverse
// command map, then the first-order lag the simulator and the ESCs impose), the body force that
// thrust made in the row's configuration, and the propulsion power the nominal curves give for
// it. Private to the identification target.
#pragma once

#include "waverley/energy_model/vehicle_log.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <vector>

namespace waverley::energy::identification {

struct LogForces {
  // Mean body force over [t_k, t_k+1) (the duties of row k are held until row k + 1); the last
  // row's is zero. [X (N), Y (N), N (N m)].
  std::vector<Eigen::Vector3d> tau;
  // Sum of the nominal power curves at the thrust delivered at t_k, which is what a power sample
  // taken at t_k measures (the duties of row k take effect after it). W, scale 1.
  std::vector<double> propulsion_w;
  // True where a new stretch of the log starts (the first row, or after a gap > max_gap_s).
  std::vector<bool> segment_start;
  // False near rows where the battery sat at its supply floor (terminal voltage at or below the
  // vessel's warn voltage + 0.05 V): the ESCs' current limit then held the thrust below what the
  // duties ask for (simulation::Battery's supply floor is that warn voltage), so neither the
  // force nor the power of those rows is known. Also false for a settling time after them (five
  // thrust time constants) and just before (the limit may start within the row's interval).
  std::vector<bool> usable;
};

LogForces reconstruct_forces(const VehicleLog& log, const protocol::Vessel& vessel,
                             double max_gap_s);

}  // namespace waverley::energy::identification
