#include "waverley/energy_model/scenario.hpp"

#include "waverley/energy_model/random.hpp"
#include "waverley/protocol/error.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <string>
#include <vector>

namespace waverley::energy {
namespace {

// Where each identifiable parameter lives in a sample model and which standard normal of the
// draw it takes: the same normal as its independent group draw, so that a joint block changes
// how the normals are combined, not which ones are used.
struct DrawnParameter {
  double HullModel::*member;  // nullptr: power_scale or hotel_w
  double ScenarioDraw::*normal;
  int hydro_index;  // into ScenarioDraw::hydro when `normal` is nullptr
};

DrawnParameter drawn_parameter(const std::string& name) {
  static const std::map<std::string, DrawnParameter, std::less<>> table = {
      {"x_udot", {&HullModel::xudot, nullptr, 0}},
      {"y_vdot", {&HullModel::yvdot, nullptr, 1}},
      {"n_rdot", {&HullModel::nrdot, nullptr, 4}},
      {"x_u", {&HullModel::xu, nullptr, 5}},
      {"y_v", {&HullModel::yv, nullptr, 6}},
      {"y_r", {&HullModel::yr, nullptr, 7}},
      {"n_v", {&HullModel::nv, nullptr, 8}},
      {"n_r", {&HullModel::nr, nullptr, 9}},
      {"x_uu", {&HullModel::xuu, nullptr, 10}},
      {"y_vv", {&HullModel::yvv, nullptr, 11}},
      {"n_rr", {&HullModel::nrr, nullptr, 12}},
      {"power_scale", {nullptr, &ScenarioDraw::power, 0}},
      {"hotel_w", {nullptr, &ScenarioDraw::hotel, 0}}};
  const auto it = table.find(name);
  // protocol::parse_vessel admits only identifiable_parameters(); a vessel built in code that
  // names anything else is a bug.
  if (it == table.end()) {
    throw Error(ErrorCode::kInternal, "identified parameter \"" + name + "\" has no draw");
  }
  return it->second;
}

// The joint draw: delta = L z with L L' = covariance and z the named parameters' own normals;
// each parameter is then its nominal value times exp(delta), replacing its group-sigma factor.
void apply_identified(const protocol::Vessel& vessel, const ScenarioDraw& d, SampleModel& s) {
  const protocol::IdentifiedUncertainty& joint = vessel.uncertainty.identified;
  const auto n = static_cast<Eigen::Index>(joint.parameters.size());
  Eigen::MatrixXd covariance(n, n);
  Eigen::VectorXd z(n);
  std::vector<DrawnParameter> parameters;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto row = static_cast<std::size_t>(i);
    for (Eigen::Index j = 0; j < n; ++j) {
      covariance(i, j) = joint.covariance.at(row).at(static_cast<std::size_t>(j));
    }
    parameters.push_back(drawn_parameter(joint.parameters[row]));
    const DrawnParameter& p = parameters.back();
    z(i) = p.normal ? d.*p.normal : d.hydro[static_cast<std::size_t>(p.hydro_index)];
  }
  const Eigen::LLT<Eigen::MatrixXd> llt(covariance);
  if (llt.info() != Eigen::Success) {
    throw Error(ErrorCode::kInvalidField, "expected a positive definite matrix",
                "/uncertainty/identified/covariance");
  }
  const Eigen::VectorXd delta = llt.matrixL() * z;
  const HullModel nominal = HullModel::from(vessel.hull);
  for (Eigen::Index i = 0; i < n; ++i) {
    const DrawnParameter& p = parameters[static_cast<std::size_t>(i)];
    const double factor = std::exp(delta(i));
    if (p.member) {
      s.hull.*p.member = nominal.*p.member * factor;
    } else if (p.normal == &ScenarioDraw::power) {
      s.power_scale = factor;
    } else {
      s.hotel_w = vessel.hotel.mean_w * factor;
    }
  }
}

}  // namespace

ScenarioDraw draw_scenario(std::uint64_t seed, std::uint64_t index) {
  Rng rng(seed, index);
  ScenarioDraw d;
  for (double& z : d.hydro) z = rng.normal();
  d.power = rng.normal();
  d.hotel = rng.normal();
  d.wind_speed = rng.normal();
  d.wind_direction = rng.normal();
  d.current_speed = rng.normal();
  d.current_direction = rng.normal();
  return d;
}

SampleModel nominal_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env) {
  SampleModel s;
  s.hull = HullModel::from(vessel.hull);
  s.hotel_w = vessel.hotel.mean_w;
  s.environment = EnvironmentState::nominal(env);
  return s;
}

namespace {

// Which hydrodynamic draw scales which hull coefficient, by exp(sigma * draw) with the added-mass
// or the damping sigma. Y_rdot and N_vdot are one coupling term of the added-mass matrix, which
// is symmetric for a body in an ideal fluid at rest: scaling them by independent factors would
// make M asymmetric (and the sampled M_A unphysical). They share draw 2; draw 3 is kept unused
// so that the draw layout, and every other coefficient's factor, stays the same.
struct HydroDraw {
  double HullModel::*coefficient;
  int draw;
  bool added_mass;  // else damping
};
constexpr HydroDraw kHydroDraws[] = {
    {&HullModel::xudot, 0, true}, {&HullModel::yvdot, 1, true}, {&HullModel::yrdot, 2, true},
    {&HullModel::nvdot, 2, true}, {&HullModel::nrdot, 4, true}, {&HullModel::xu, 5, false},
    {&HullModel::yv, 6, false},   {&HullModel::yr, 7, false},   {&HullModel::nv, 8, false},
    {&HullModel::nr, 9, false},   {&HullModel::xuu, 10, false}, {&HullModel::yvv, 11, false},
    {&HullModel::nrr, 12, false},
};

}  // namespace

SampleModel make_sample_model(const protocol::Vessel& vessel, const protocol::Environment& env,
                              const ScenarioDraw& d) {
  SampleModel s = nominal_sample_model(vessel, env);
  const auto& u = vessel.uncertainty;
  for (const HydroDraw& c : kHydroDraws) {
    const double sigma = c.added_mass ? u.added_mass_sigma : u.damping_sigma;
    s.hull.*c.coefficient *= std::exp(sigma * d.hydro[c.draw]);
  }
  s.power_scale = std::exp(u.power_curve_sigma * d.power);
  s.hotel_w = std::max(0.0, vessel.hotel.mean_w + vessel.hotel.std_w * d.hotel);
  if (!u.identified.empty()) apply_identified(vessel, d, s);

  s.environment = EnvironmentState::nominal(drawn_environment(env, d));
  return s;
}

protocol::Environment drawn_environment(const protocol::Environment& env, const ScenarioDraw& d) {
  protocol::Environment e = env;
  e.wind_speed_mps *= std::exp(env.wind_speed_sigma * d.wind_speed);
  e.wind_from_deg += env.wind_direction_sigma_deg * d.wind_direction;
  e.current_speed_mps *= std::exp(env.current_speed_sigma * d.current_speed);
  e.current_to_deg += env.current_direction_sigma_deg * d.current_direction;
  return e;
}

}  // namespace waverley::energy
