// The Monte Carlo draws of a vessel with an identified block: the named parameters are drawn
// jointly (Cholesky factor of the covariance times the same standard normals their group draws
// use), with the stated covariance; everything else, and every vessel without the block, is
// drawn exactly as before.
#include "test_support.hpp"
#include "waverley/energy_model/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace waverley::test {
namespace {

using energy::draw_scenario;
using energy::HullModel;
using energy::make_sample_model;
using energy::SampleModel;

const protocol::Environment kCalm;

// log(value / nominal) of the parameters the block below names.
std::array<double, 4> log_factors(const protocol::Vessel& v, const SampleModel& s) {
  const HullModel nominal = HullModel::from(v.hull);
  return {std::log(s.hull.xu / nominal.xu), std::log(s.hull.nr / nominal.nr),
          std::log(s.power_scale), std::log(s.hotel_w / v.hotel.mean_w)};
}

protocol::Vessel with_joint_block() {
  protocol::Vessel v = load_preset("waverley-asv");
  // sigma 0.02, 0.03, 0.01, 0.015 with correlations -0.8 (x_u, n_r) and 0.5 (power, hotel).
  v.uncertainty.identified.parameters = {"x_u", "n_r", "power_scale", "hotel_w"};
  v.uncertainty.identified.covariance = {{4e-4, -4.8e-4, 0.0, 0.0},
                                         {-4.8e-4, 9e-4, 0.0, 0.0},
                                         {0.0, 0.0, 1e-4, 7.5e-5},
                                         {0.0, 0.0, 7.5e-5, 2.25e-4}};
  return v;
}

TEST(IdentifiedDraws, FactorsHaveTheStatedCovariance) {
  const protocol::Vessel v = with_joint_block();
  constexpr int kDraws = 20000;
  std::array<double, 4> mean{};
  std::array<std::array<double, 4>, 4> second{};
  for (int k = 0; k < kDraws; ++k) {
    const auto f = log_factors(v, make_sample_model(v, kCalm, draw_scenario(7, k)));
    for (int i = 0; i < 4; ++i) {
      mean[i] += f[i] / kDraws;
      for (int j = 0; j < 4; ++j) second[i][j] += f[i] * f[j] / kDraws;
    }
  }
  const auto& c = v.uncertainty.identified.covariance;
  for (int i = 0; i < 4; ++i) {
    // Median-1 factors: zero-mean logs, to 5 standard errors.
    EXPECT_NEAR(mean[i], 0.0, 5.0 * std::sqrt(c[i][i] / kDraws)) << i;
    for (int j = 0; j < 4; ++j) {
      const double sample = second[i][j] - mean[i] * mean[j];
      // The standard error of a sample covariance is sqrt((c_ii c_jj + c_ij^2) / n).
      const double se = std::sqrt((c[i][i] * c[j][j] + c[i][j] * c[i][j]) / kDraws);
      EXPECT_NEAR(sample, c[i][j], 5.0 * se) << i << "," << j;
    }
  }
}

TEST(IdentifiedDraws, UnnamedParametersKeepTheirGroupDraws) {
  const protocol::Vessel plain = load_preset("waverley-asv");
  const protocol::Vessel joint = with_joint_block();
  for (std::uint64_t k = 0; k < 50; ++k) {
    const auto d = draw_scenario(3, k);
    const SampleModel a = make_sample_model(plain, kCalm, d);
    const SampleModel b = make_sample_model(joint, kCalm, d);
    EXPECT_EQ(a.hull.xudot, b.hull.xudot);
    EXPECT_EQ(a.hull.nrdot, b.hull.nrdot);
    EXPECT_EQ(a.hull.xuu, b.hull.xuu);
    EXPECT_EQ(a.hull.yv, b.hull.yv);
    EXPECT_EQ(a.hull.nrr, b.hull.nrr);
    EXPECT_EQ(a.environment.wind_east, b.environment.wind_east);
    EXPECT_NE(a.hull.xu, b.hull.xu);
    EXPECT_NE(a.power_scale, b.power_scale);
  }
}

TEST(IdentifiedDraws, WithoutTheBlockTheDrawsAreTheGroupSigmasBitForBit) {
  // The formula the matrices, the documented figures and the determinism tests rest on.
  const protocol::Vessel v = load_preset("waverley-asv");
  ASSERT_TRUE(v.uncertainty.identified.empty());
  const HullModel nominal = HullModel::from(v.hull);
  for (std::uint64_t k = 0; k < 50; ++k) {
    const auto d = draw_scenario(11, k);
    const SampleModel s = make_sample_model(v, kCalm, d);
    const auto damp = [&](int i) { return std::exp(v.uncertainty.damping_sigma * d.hydro[i]); };
    const auto added = [&](int i) { return std::exp(v.uncertainty.added_mass_sigma * d.hydro[i]); };
    EXPECT_EQ(s.hull.xudot, nominal.xudot * added(0));
    EXPECT_EQ(s.hull.yrdot, nominal.yrdot * added(2));
    EXPECT_EQ(s.hull.nvdot, nominal.nvdot * added(2));
    EXPECT_EQ(s.hull.xu, nominal.xu * damp(5));
    EXPECT_EQ(s.hull.nr, nominal.nr * damp(9));
    EXPECT_EQ(s.hull.nrr, nominal.nrr * damp(12));
    EXPECT_EQ(s.power_scale, std::exp(v.uncertainty.power_curve_sigma * d.power));
    EXPECT_EQ(s.hotel_w, std::max(0.0, v.hotel.mean_w + v.hotel.std_w * d.hotel));
  }
}

TEST(IdentifiedDraws, DiagonalBlockOfTheGroupSigmasDrawsTheSameFactors) {
  // A block that says what the group sigmas say uses the same normals, so the same factors.
  const protocol::Vessel plain = load_preset("waverley-asv");
  protocol::Vessel diagonal = plain;
  const double s2 = plain.uncertainty.damping_sigma * plain.uncertainty.damping_sigma;
  diagonal.uncertainty.identified.parameters = {"x_u", "x_uu", "n_r", "n_rr", "power_scale"};
  diagonal.uncertainty.identified.covariance = {
      {s2, 0, 0, 0, 0}, {0, s2, 0, 0, 0}, {0, 0, s2, 0, 0}, {0, 0, 0, s2, 0}, {0, 0, 0, 0, 0.0025}};
  for (std::uint64_t k = 0; k < 50; ++k) {
    const auto d = draw_scenario(5, k);
    const SampleModel a = make_sample_model(plain, kCalm, d);
    const SampleModel b = make_sample_model(diagonal, kCalm, d);
    for (const auto& [x, y] : {std::pair{a.hull.xu, b.hull.xu}, std::pair{a.hull.xuu, b.hull.xuu},
                               std::pair{a.hull.nr, b.hull.nr}, std::pair{a.hull.nrr, b.hull.nrr},
                               std::pair{a.power_scale, b.power_scale}}) {
      EXPECT_NEAR(y, x, 1e-12 * std::abs(x));
    }
  }
}

}  // namespace
}  // namespace waverley::test
