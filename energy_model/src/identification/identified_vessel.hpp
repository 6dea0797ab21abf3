// What identification makes of its estimates: the joint uncertainty block and the identified
// vessel file (the prior with the identified values, the block and provenance naming the
// logs). Private to the identification target.
#pragma once

#include "waverley/energy_model/identification.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace waverley::energy::identification {

// The hull coefficient of a factor name (protocol::Hull keys); nullptr for another name.
double* hull_value(protocol::Hull& h, const std::string& name);

// The parameters identified now (`identified` and `covariance` over
// protocol::identifiable_parameters(), log space), then those the prior's block `old` named and
// these logs did not identify, with the prior's covariance among themselves. Exactly symmetric.
protocol::IdentifiedUncertainty joint_block(const protocol::IdentifiedUncertainty& old,
                                            const std::vector<bool>& identified,
                                            const Eigen::MatrixXd& covariance);

// The prior with `result`'s identified values (parameters) and joint block, named
// options.name (default "<prior>-identified"), its provenance naming the logs and what was and
// was not identified. Read back through protocol::parse_vessel; Error(kInternal) when it does not
// validate.
protocol::Vessel identified_vessel(const protocol::Vessel& prior,
                                   const IdentificationResult& result,
                                   const std::vector<VehicleLog>& logs,
                                   const IdentificationOptions& options);

}  // namespace waverley::energy::identification
