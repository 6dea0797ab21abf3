// Identification recovers the true vessel's coefficients from simulated logs: two missions in
// calm water flown by the agent against a plant whose hull damps 25 % more, whose thrusters draw
// 15 % more power and whose electronics draw 3 W more than the prior vessel says, with the
// simulator's sensor noise (1.5 m GPS, IMU) behind the logged EKF estimate.
#include "identification_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

namespace waverley::identification_test {
namespace {

using energy::IdentificationResult;
using energy::ParameterEstimate;

class Recovery : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    result_ = new IdentificationResult(identify_flights());
    // The fit in the XML/JSON report (--gtest_output), for docs/identification.md: each
    // parameter's identified value (the prior's where not identified) and log-space sigma.
    for (const ParameterEstimate& p : result_->parameters) {
      RecordProperty(p.name, std::to_string(p.estimate) + " sigma " + std::to_string(p.sigma) +
                                 (p.identified ? "" : " not identified: " + p.reason));
    }
  }
  static void TearDownTestSuite() {
    delete result_;
    result_ = nullptr;
  }

  static IdentificationResult identify_flights() {
    // Two set-points, so that the speed range shows more than one point of the surge curve.
    std::vector<energy::VehicleLog> logs;
    const double speeds[] = {0.45, 0.7};
    for (std::size_t i = 0; i < 2; ++i) {
      const std::string d = dir_.string() + "/flight" + std::to_string(i);
      const auto r = fly(calm_mission("waverley-medium", true_asv(), speeds[i]), 1 + i, d);
      EXPECT_GE(r.summary.tasks_completed.size(), 10u);
      logs.push_back(energy::read_vehicle_log(d, 3));
    }
    return energy::identify_vessel(logs, preset("waverley-asv"));
  }

  static const ParameterEstimate& parameter(const std::string& name) {
    for (const ParameterEstimate& p : result_->parameters) {
      if (p.name == name) return p;
    }
    throw std::runtime_error("no parameter " + name);
  }

  // The identified value relative to the true one (1 = exact).
  static double relative(const std::string& name, double truth) {
    return parameter(name).estimate / truth;
  }

  static testing::TempDir dir_;
  static IdentificationResult* result_;
};

testing::TempDir Recovery::dir_;
IdentificationResult* Recovery::result_ = nullptr;

TEST_F(Recovery, PowerCurveScaleAndHotelLoad) {
  // Thousands of 10 Hz power samples against the curves at the duties' thrust: tight.
  EXPECT_TRUE(parameter("power_scale").identified);
  EXPECT_NEAR(relative("power_scale", 1.15), 1.0, 0.01);
  EXPECT_TRUE(parameter("hotel_w").identified);
  EXPECT_NEAR(parameter("hotel_w").estimate, true_asv().hotel.mean_w, 0.3);
}

TEST_F(Recovery, YawDampingAndAddedMass) {
  const protocol::Hull truth = true_asv().hull;
  ASSERT_TRUE(parameter("n_r").identified) << parameter("n_r").reason;
  EXPECT_NEAR(relative("n_r", truth.n_r), 1.0, 0.03);
  ASSERT_TRUE(parameter("n_rdot").identified) << parameter("n_rdot").reason;
  EXPECT_NEAR(relative("n_rdot", truth.n_rdot), 1.0, 0.05);
}

TEST_F(Recovery, SurgeResistanceOverTheFlownSpeeds) {
  // X_u and X_|u|u are nearly collinear over 0.45-0.7 m/s; what the energy depends on, the
  // resistance at the speeds flown, must be right whichever of them the data pinned down.
  const protocol::Hull truth = true_asv().hull;
  const protocol::Hull& fitted = result_->vessel.hull;
  ASSERT_TRUE(parameter("x_u").identified) << parameter("x_u").reason;
  for (double u : {0.45, 0.7}) {
    const double expected = -(truth.x_u * u + truth.x_uu * u * u);
    const double got = -(fitted.x_u * u + fitted.x_uu * u * u);
    EXPECT_NEAR(got / expected, 1.0, 0.05) << u << " m/s";
  }
  ASSERT_TRUE(parameter("x_udot").identified) << parameter("x_udot").reason;
  EXPECT_NEAR(relative("x_udot", truth.x_udot), 1.0, 0.25);
}

TEST_F(Recovery, WhatTheFlightsDoNotExciteKeepsThePriorAndSaysWhy) {
  // The autopilot never asks for sway: the cross-coupling derivatives stay unidentified.
  const protocol::Vessel prior = preset("waverley-asv");
  for (const char* name : {"y_r", "n_v"}) {
    const ParameterEstimate& p = parameter(name);
    EXPECT_FALSE(p.identified) << name;
    EXPECT_NE(p.reason.find("excited"), std::string::npos) << name << ": " << p.reason;
    EXPECT_EQ(p.estimate, p.prior) << name;
  }
  EXPECT_EQ(result_->vessel.hull.y_r, prior.hull.y_r);
  EXPECT_EQ(result_->vessel.hull.n_v, prior.hull.n_v);
  // Every parameter is either identified or has a reason.
  for (const ParameterEstimate& p : result_->parameters) {
    EXPECT_EQ(p.identified, p.reason.empty()) << p.name << ": " << p.reason;
  }
}

TEST_F(Recovery, TheVesselCarriesTheCovarianceOfWhatWasIdentified) {
  const protocol::Vessel& v = result_->vessel;
  // The file validates as any vessel does, and reads back to itself.
  EXPECT_EQ(protocol::to_json(protocol::parse_vessel(protocol::to_json(v))), protocol::to_json(v));
  const protocol::IdentifiedUncertainty& joint = v.uncertainty.identified;
  std::vector<std::string> identified;
  for (const ParameterEstimate& p : result_->parameters) {
    if (p.identified) identified.push_back(p.name);
  }
  EXPECT_EQ(joint.parameters, identified);
  for (std::size_t i = 0; i < joint.parameters.size(); ++i) {
    EXPECT_DOUBLE_EQ(std::sqrt(joint.covariance[i][i]), parameter(joint.parameters[i]).sigma);
    // The data must have narrowed the prior's spread: that is what "identified" means here.
    EXPECT_LE(parameter(joint.parameters[i]).sigma,
              0.5 * parameter(joint.parameters[i]).prior_sigma);
  }
  // The identified values are the vessel's nominal ones: power curves scaled, hotel replaced.
  const protocol::Vessel prior = preset("waverley-asv");
  EXPECT_DOUBLE_EQ(v.thrusters[1].power.k_forward,
                   prior.thrusters[1].power.k_forward * parameter("power_scale").estimate);
  EXPECT_DOUBLE_EQ(v.hotel.mean_w, parameter("hotel_w").estimate);
  ASSERT_TRUE(v.provenance.contains("identification"));
  EXPECT_EQ(v.provenance["identification"]["logs"].size(), 2u);
  EXPECT_EQ(v.name, "waverley-asv-identified");
}

TEST_F(Recovery, TheIdentifiedModelExplainsTheLogsBetter) {
  std::map<std::string, energy::FitResidual> by_channel;
  for (const energy::FitResidual& r : result_->residuals) by_channel[r.channel] = r;
  for (const char* channel : {"power_w", "u_mps", "r_rps"}) {
    ASSERT_TRUE(by_channel.count(channel)) << channel;
    EXPECT_LT(by_channel[channel].identified_rms, by_channel[channel].prior_rms) << channel;
  }
  // Power is explained to the sensor's noise (sigma_V = 0.01 V, sigma_I = 0.008 A at 12 V).
  EXPECT_LT(by_channel["power_w"].identified_rms, 1.0);
  EXPECT_TRUE(result_->converged);
}

}  // namespace
}  // namespace waverley::identification_test
