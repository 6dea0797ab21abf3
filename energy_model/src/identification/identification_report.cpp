// The report `waverley identify` prints (identification.hpp's to_json).
#include "waverley/energy_model/identification.hpp"

#include <cmath>

namespace waverley::energy {

nlohmann::json to_json(const IdentificationResult& r) {
  const auto number = [](double x) {
    return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
  };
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
      {"covariance",
       {{"parameters", r.joint.parameters}, {"covariance", r.joint.covariance}, {"space", "log"}}},
      {"autocorrelation_inflation", {{"power", r.power_inflation}, {"hull", r.hull_inflation}}},
      {"converged", r.converged},
      {"solver", {{"power", r.power_report}, {"hull", r.hull_report}}}};
}

}  // namespace waverley::energy
