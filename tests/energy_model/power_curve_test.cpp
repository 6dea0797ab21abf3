// Thrust -> power curves: the Ceres fit against the T200 bollard table as printed in
// ../shared/VESSELS.md (parsed from the document, not from the copy compiled into the library).
#include "waverley/energy_model/power_curve.hpp"
#include "test_support.hpp"
#include "waverley/energy_model/power_curve_fit.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace waverley::energy {
namespace {

// Rows "| thrust 12 V | power 12 V | thrust 16 V | power 16 V |" of VESSELS.md §3.
std::vector<PowerSample> vessels_md_table(int column_pair) {
  std::ifstream in(std::string(WAVERLEY_SHARED_DIR) + "/VESSELS.md");
  EXPECT_TRUE(in.good()) << "VESSELS.md not found";
  std::vector<PowerSample> table;
  std::string line;
  bool in_section = false;
  while (std::getline(in, line)) {
    if (line.rfind("## 3.", 0) == 0) in_section = true;
    if (!in_section || line.empty() || line[0] != '|') continue;
    // The document writes reverse thrust with U+2212 MINUS SIGN.
    for (size_t at; (at = line.find("\xE2\x88\x92")) != std::string::npos;)
      line.replace(at, 3, "-");
    std::vector<double> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, '|')) {
      try {
        cells.push_back(std::stod(cell));
      } catch (const std::exception&) {
      }
    }
    if (cells.size() == 4) table.push_back({cells[2 * column_pair], cells[2 * column_pair + 1]});
  }
  return table;
}

double model_power(const protocol::PowerCurve& c, double thrust) {
  return thruster_power_w(c, thrust);
}

TEST(PowerCurveFit, TableInTheLibraryIsTheOneInVesselsMd) {
  const auto doc12 = vessels_md_table(0), doc16 = vessels_md_table(1);
  ASSERT_EQ(doc12.size(), 6u);
  ASSERT_EQ(doc16.size(), 6u);
  const auto lib12 = t200_12v_table(), lib16 = t200_16v_table();
  for (size_t i = 0; i < 6; ++i) {
    EXPECT_EQ(doc12[i].thrust_n, lib12[i].thrust_n);
    EXPECT_EQ(doc12[i].power_w, lib12[i].power_w);
    EXPECT_EQ(doc16[i].thrust_n, lib16[i].thrust_n);
    EXPECT_EQ(doc16[i].power_w, lib16[i].power_w);
  }
}

class T200Fit : public ::testing::TestWithParam<int> {};

TEST_P(T200Fit, ReproducesTheTableWithinFivePercent) {
  const auto table = vessels_md_table(GetParam());
  const PowerCurveFit fit = fit_power_curve(table);
  EXPECT_TRUE(fit.converged) << fit.report;
  for (const PowerSample& s : table) {
    const double p = model_power(fit.curve, s.thrust_n);
    EXPECT_NEAR(p, s.power_w, 0.05 * s.power_w) << "thrust " << s.thrust_n;
  }
  EXPECT_LT(fit.max_relative_error, 0.05);
  EXPECT_LE(fit.rms_relative_error, fit.max_relative_error);
  // Propeller theory (P ~ n^3, T ~ n^2) gives 1.5; the table is close to it.
  EXPECT_GT(fit.curve.exponent, 1.4);
  EXPECT_LT(fit.curve.exponent, 1.7);
}

// VESSELS.md: reverse thrust is about 75-80 % of forward at the same power.
TEST_P(T200Fit, ReverseIsLessEfficientThanForward) {
  const PowerCurveFit fit = fit_power_curve(vessels_md_table(GetParam()));
  EXPECT_GT(fit.curve.k_reverse, fit.curve.k_forward);
  const double ratio =
      std::pow(fit.curve.k_forward / fit.curve.k_reverse, 1.0 / fit.curve.exponent);
  EXPECT_GT(ratio, 0.70);
  EXPECT_LT(ratio, 0.85);
  EXPECT_GT(model_power(fit.curve, -20.0), model_power(fit.curve, 20.0));
}

INSTANTIATE_TEST_SUITE_P(Volts, T200Fit, ::testing::Values(0, 1),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return param.param == 0 ? "12V" : "16V";
                         });

TEST(PowerCurveFit, RecoversExactSyntheticCurve) {
  std::vector<PowerSample> table;
  for (double t : {2.0, 5.0, 11.0, 23.0, 40.0}) table.push_back({t, 0.83 * std::pow(t, 1.62)});
  for (double t : {-4.0, -15.0, -30.0}) table.push_back({t, 1.21 * std::pow(-t, 1.62)});
  const PowerCurveFit fit = fit_power_curve(table);
  EXPECT_NEAR(fit.curve.k_forward, 0.83, 1e-6);
  EXPECT_NEAR(fit.curve.k_reverse, 1.21, 1e-6);
  EXPECT_NEAR(fit.curve.exponent, 1.62, 1e-7);
  // The library evaluates the power law in single precision (Monte Carlo speed): ~1e-7.
  EXPECT_LT(fit.max_relative_error, 1e-6);
}

TEST(PowerCurveFit, FixedExponentStaysFixed) {
  PowerCurveFitOptions options;
  options.fit_exponent = false;
  options.initial_exponent = 1.5;
  options.dead_band_n = 1.0;
  const PowerCurveFit fit = fit_power_curve(t200_12v_table(), options);
  EXPECT_EQ(fit.curve.exponent, 1.5);
  EXPECT_EQ(fit.curve.dead_band_n, 1.0);
  // VESSELS.md: "P ~ k T^1.5 with k ~ 0.9 W/N^1.5 (12 V)".
  EXPECT_NEAR(fit.curve.k_forward, 0.9, 0.1);
}

TEST(PowerCurveFit, BadTablesNameTheRow) {
  try {
    fit_power_curve({{5.0, 10.0}, {0.0, 3.0}, {9.0, 30.0}});
    FAIL() << "zero thrust accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/1/thrust_n");
  }
  try {
    fit_power_curve({{5.0, 10.0}, {7.0, -3.0}, {9.0, 30.0}});
    FAIL() << "negative power accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/1/power_w");
  }
  EXPECT_THROW(fit_power_curve({{-5.0, 10.0}, {-7.0, 13.0}}), Error);  // no forward row
}

TEST(PowerCurve, ZeroInsideTheDeadBandAndContinuousOutside) {
  protocol::PowerCurve c{0.8, 1.1, 1.5, 2.0};
  EXPECT_EQ(thruster_power_w(c, 0.0), 0.0);
  EXPECT_EQ(thruster_power_w(c, 1.99), 0.0);
  EXPECT_EQ(thruster_power_w(c, -2.0), 0.0);
  EXPECT_NEAR(thruster_power_w(c, 9.0), 0.8 * 27.0, 1e-12);
  EXPECT_NEAR(thruster_power_w(c, -9.0), 1.1 * 27.0, 1e-12);
  // The sqrt fast path for 1.5 and the (single-precision) general path agree.
  protocol::PowerCurve d = c;
  d.exponent = std::nextafter(1.5, 2.0);
  EXPECT_NEAR(thruster_power_w(d, 9.0), thruster_power_w(c, 9.0), 1e-6 * thruster_power_w(c, 9.0));
  d.exponent = 1.7;
  EXPECT_NEAR(thruster_power_w(d, 30.0), 0.8 * std::pow(30.0, 1.7),
              1e-6 * 0.8 * std::pow(30.0, 1.7));
}

// The ASV preset ships the fit of the 12 V table (its battery is 12 V).
TEST(PowerCurve, AsvPresetCarriesTheT200TwelveVoltFit) {
  const protocol::Vessel asv = test::load_preset("waverley-asv");
  ASSERT_NEAR(asv.battery.nominal_voltage_v, 12.0, 1e-9);
  const PowerCurveFit fit = fit_power_curve(vessels_md_table(0));
  for (const protocol::Thruster& t : asv.thrusters) {
    EXPECT_NEAR(t.power.k_forward, fit.curve.k_forward, 1e-4) << t.name;
    EXPECT_NEAR(t.power.k_reverse, fit.curve.k_reverse, 1e-4) << t.name;
    EXPECT_NEAR(t.power.exponent, fit.curve.exponent, 1e-4) << t.name;
  }
}

}  // namespace
}  // namespace waverley::energy
