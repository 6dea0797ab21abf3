#include "identified_vessel.hpp"

#include "hull_fit.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace waverley::energy::identification {

double* hull_value(protocol::Hull& h, const std::string& name) {
  static const std::map<std::string, double protocol::Hull::*, std::less<>> members = {
      {"x_udot", &protocol::Hull::x_udot}, {"y_vdot", &protocol::Hull::y_vdot},
      {"n_rdot", &protocol::Hull::n_rdot}, {"x_u", &protocol::Hull::x_u},
      {"x_uu", &protocol::Hull::x_uu},     {"y_v", &protocol::Hull::y_v},
      {"y_vv", &protocol::Hull::y_vv},     {"n_r", &protocol::Hull::n_r},
      {"n_rr", &protocol::Hull::n_rr},     {"y_r", &protocol::Hull::y_r},
      {"n_v", &protocol::Hull::n_v}};
  const auto it = members.find(name);
  return it == members.end() ? nullptr : &(h.*(it->second));
}

protocol::IdentifiedUncertainty joint_block(const protocol::IdentifiedUncertainty& old,
                                            const std::vector<bool>& identified,
                                            const Eigen::MatrixXd& covariance) {
  const std::vector<std::string>& names = protocol::identifiable_parameters();
  std::vector<std::size_t> now;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (identified[i]) now.push_back(i);
  }
  std::vector<std::size_t> kept;  // indices into old.parameters
  for (std::size_t k = 0; k < old.parameters.size(); ++k) {
    const auto it = std::find(names.begin(), names.end(), old.parameters[k]);
    if (it == names.end() || !identified[static_cast<std::size_t>(it - names.begin())]) {
      kept.push_back(k);
    }
  }
  protocol::IdentifiedUncertainty joint;
  const std::size_t size = now.size() + kept.size();
  joint.covariance.assign(size, std::vector<double>(size, 0.0));
  for (std::size_t a = 0; a < now.size(); ++a) {
    joint.parameters.push_back(names[now[a]]);
    for (std::size_t b = 0; b < now.size(); ++b) {
      const double c =
          covariance(static_cast<Eigen::Index>(now[a]), static_cast<Eigen::Index>(now[b]));
      joint.covariance[a][b] = c;
    }
  }
  for (std::size_t a = 0; a < kept.size(); ++a) {
    joint.parameters.push_back(old.parameters[kept[a]]);
    for (std::size_t b = 0; b < kept.size(); ++b) {
      joint.covariance[now.size() + a][now.size() + b] = old.covariance[kept[a]][kept[b]];
    }
  }
  // Exactly symmetric, as the vessel format requires.
  for (std::size_t a = 0; a < size; ++a) {
    for (std::size_t b = 0; b < a; ++b) {
      const double mean = 0.5 * (joint.covariance[a][b] + joint.covariance[b][a]);
      joint.covariance[a][b] = joint.covariance[b][a] = mean;
    }
  }
  return joint;
}

protocol::Vessel identified_vessel(const protocol::Vessel& prior,
                                   const IdentificationResult& result,
                                   const std::vector<VehicleLog>& logs,
                                   const IdentificationOptions& options) {
  const std::vector<std::string>& names = protocol::identifiable_parameters();
  protocol::Vessel v = prior;
  v.name = options.name.empty() ? prior.name + "-identified" : options.name;
  for (std::size_t i = 0; i < static_cast<std::size_t>(kHullFactors); ++i) {
    if (result.parameters[i].identified) {
      *hull_value(v.hull, names[i]) = result.parameters[i].estimate;
    }
  }
  const std::size_t scale = kHullFactors, hotel = kHullFactors + 1;
  if (result.parameters[scale].identified) {
    const double factor = result.parameters[scale].estimate / result.parameters[scale].prior;
    for (protocol::Thruster& t : v.thrusters) {
      t.power.k_forward *= factor;
      t.power.k_reverse *= factor;
    }
  }
  if (result.parameters[hotel].identified) {
    v.hotel.mean_w = result.parameters[hotel].estimate;
    v.hotel.std_w = v.hotel.mean_w * result.parameters[hotel].sigma;
  }
  // The battery: only what the logs identified replaces the prior's.
  const BatteryIdentification& battery = result.battery;
  if (battery.capacity.identified) {
    v.battery.capacity_j = battery.capacity.estimate;
    v.battery.capacity_std_j = battery.capacity_std_j;
  }
  if (battery.resistance.identified) {
    v.battery.internal_resistance_ohm = battery.resistance.estimate;
  }
  v.uncertainty.identified = result.joint;
  nlohmann::json logs_used = nlohmann::json::array();
  for (const VehicleLog& log : logs) logs_used.push_back(log.path);
  nlohmann::json not_identified = nlohmann::json::object();
  nlohmann::json identified_names = nlohmann::json::array();
  for (const ParameterEstimate& e : result.parameters) {
    if (e.identified) {
      identified_names.push_back(e.name);
    } else {
      not_identified[e.name] = e.reason;
    }
  }
  nlohmann::json battery_identified = nlohmann::json::array();
  nlohmann::json battery_not_identified = nlohmann::json::object();
  for (const BatteryParameterEstimate* e : {&battery.capacity, &battery.resistance}) {
    if (e->identified) {
      battery_identified.push_back(e->name);
    } else {
      battery_not_identified[e->name] = e->reason;
    }
  }
  nlohmann::json provenance =
      prior.provenance.is_object() ? prior.provenance : nlohmann::json::object();
  if (!prior.provenance.is_null() && !prior.provenance.is_object()) {
    provenance["prior"] = prior.provenance;
  }
  provenance["identification"] = {
      {"tool", "waverley identify"},
      {"prior_vessel", prior.name},
      {"logs", logs_used},
      {"rows", result.rows},
      {"identified", identified_names},
      {"not_identified", not_identified},
      {"method",
       "Ceres: power as hotel + scale x the prior's curves at the logged duties' thrust; hull by "
       "output error over " +
           std::to_string(options.window_s) +
           " s windows; values are the prior's times exp(estimate); uncertainty.identified is "
           "their covariance in log space (ceres::Covariance, inflated for residual "
           "autocorrelation); calm water assumed"},
      {"battery",
       {{"identified", battery_identified},
        {"not_identified", battery_not_identified},
        {"prior_capacity_j", prior.battery.capacity_j},
        {"prior_capacity_std_j", prior.battery.capacity_std_j},
        {"prior_internal_resistance_ohm", prior.battery.internal_resistance_ohm},
        {"method",
         "Ceres: V = V_oc(soc_0 - E / C) - I R on the vessel's open-circuit curve, C and R "
         "shared by the logs, soc_0 per log; capacity_std_j is the prior's and the estimate's "
         "sigma in quadrature"}}}};
  v.provenance = provenance;
  if (!v.description.empty()) v.description += " ";
  v.description +=
      "Identified from " + std::to_string(logs.size()) + " log(s) by waverley identify.";
  // What is written must read back: the format's own validation, once more.
  try {
    return protocol::parse_vessel(protocol::to_json(v));
  } catch (const Error& e) {
    throw Error(ErrorCode::kInternal,
                std::string("the identified vessel does not validate: ") + e.what());
  }
}

}  // namespace waverley::energy::identification
