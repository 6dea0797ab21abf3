// The report `waverley identify` prints (identification.hpp's to_json).
#include "waverley/energy_model/identification.hpp"

#include <cmath>
#include <cstddef>
#include <utility>

namespace waverley::energy {

namespace {

nlohmann::json number(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json to_json(const BatteryParameterEstimate& e) {
  return {{"prior", e.prior},         {"estimate", e.estimate},     {"fitted", e.fitted},
          {"sigma", number(e.sigma)}, {"identified", e.identified}, {"reason", e.reason}};
}

// The battery's part: C and R with their sigmas (null when never fitted), each log's soc_0,
// what the logs excited, and the voltage residuals.
nlohmann::json battery_json(const BatteryIdentification& b) {
  nlohmann::json not_identified = nlohmann::json::array();
  for (const auto& [name, e] : {std::pair{"capacity_j", &b.capacity},
                                std::pair{"internal_resistance_ohm", &b.resistance}}) {
    if (!e->identified) not_identified.push_back({{"name", name}, {"reason", e->reason}});
  }
  nlohmann::json initial = nlohmann::json::array();
  for (std::size_t i = 0; i < b.initial_soc.size(); ++i) {
    initial.push_back(
        {{"estimate", number(b.initial_soc[i])}, {"sigma", number(b.initial_soc_sigma[i])}});
  }
  return {{"capacity_j", to_json(b.capacity)},
          {"capacity_std_j", b.capacity_std_j},
          {"internal_resistance_ohm", to_json(b.resistance)},
          {"initial_state_of_charge", initial},
          {"not_identified", not_identified},
          {"samples", b.samples},
          {"ocv_span_v", b.ocv_span_v},
          {"current_span_a", b.current_span_a},
          {"residual_v", {{"prior_rms", b.prior_rms_v}, {"identified_rms", b.identified_rms_v}}},
          {"autocorrelation_inflation", b.inflation},
          {"converged", b.converged},
          {"solver", b.report}};
}

}  // namespace

nlohmann::json to_json(const IdentificationResult& r) {
  nlohmann::json parameters = nlohmann::json::array();
  nlohmann::json not_identified = nlohmann::json::array();
  for (const ParameterEstimate& e : r.parameters) {
    parameters.push_back({{"name", e.name},
                          {"group", e.group},
                          {"prior", e.prior},
                          {"estimate", e.estimate},
                          {"factor", e.prior != 0.0 ? e.estimate / e.prior : 1.0},
                          {"prior_sigma", e.prior_sigma},
                          {"sigma", number(e.sigma)},
                          {"identified", e.identified}});
    if (!e.identified) not_identified.push_back({{"name", e.name}, {"reason", e.reason}});
  }
  nlohmann::json residuals = nlohmann::json::array();
  for (const FitResidual& f : r.residuals) {
    residuals.push_back({{"channel", f.channel},
                         {"prior_rms", f.prior_rms},
                         {"identified_rms", f.identified_rms},
                         {"samples", f.samples}});
  }
  nlohmann::json logs = nlohmann::json::array();
  if (r.vessel.provenance.contains("identification")) {
    logs = r.vessel.provenance["identification"]["logs"];
  }
  return {
      {"vessel", r.vessel.name},
      {"logs", logs},
      {"rows", r.rows},
      {"power_samples", r.power_samples},
      {"windows", r.windows},
      {"parameters", parameters},
      {"not_identified", not_identified},
      {"residuals", residuals},
      {"battery", battery_json(r.battery)},
      {"covariance",
       {{"parameters", r.joint.parameters}, {"covariance", r.joint.covariance}, {"space", "log"}}},
      {"autocorrelation_inflation", {{"power", r.power_inflation}, {"hull", r.hull_inflation}}},
      {"converged", r.converged},
      {"solver", {{"power", r.power_report}, {"hull", r.hull_report}}}};
}

}  // namespace waverley::energy
