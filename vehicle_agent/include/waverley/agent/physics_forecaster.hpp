// The physics forecaster: the planner's own model flown ahead from the EKF's state. The hull's
// 3-DOF dynamics (energy_model, RK4) under the pilot copy's achieved thrust and an online
// estimate of the disturbance (wind and current as one load), and the power of the vessel's
// thruster curves at the copy's thrust (an identified vessel file brings its fitted curves), up
// to the most the vehicle has been seen to draw, plus the hotel load.
//
// Disturbance: at each observation the load the hull model cannot explain,
// M nu_dot + C(nu) nu + D(nu) nu - tau (nu_dot by finite difference of the EKF's nu), is
// low-passed in the earth frame (the wind keeps its direction while the vessel turns) with
// `disturbance_time_constant_s`, over steady commands the thrusters delivered (measured power
// near the curves'): in a transient the commanded tau is not the force. Power limit: in a hard turn
// the ESCs' current limit holds the battery at its supply floor and the thrusters get less than the
// curves ask; the most thruster power observed so far stands in for that limit.
//
// The residual forecaster (issue 13) is this one with a learned correction of its power: a model
// file's "power_residual" predictor (waverley forecast train --model residual) predicts the
// measured power less the physics' (the hotel load plus the curves at the duties, held to the
// most seen), from the last such residual and the next duties; its state follows the vehicle as
// the hybrid's predictors do. Ahead, power is the physics' plus the predicted residual.
#pragma once

#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/forecast/model_file.hpp"
#include "waverley/forecast/predictor.hpp"
#include "waverley/protocol/vessel.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

namespace waverley::agent {

struct PhysicsForecasterOptions {
  double step_s = 0.1;  // > 0
  // Low-pass of the disturbance estimate: long against the EKF's noise, short against gusts'
  // drift (8 s integral time scale): 5 s.
  double disturbance_time_constant_s = 5.0;  // > 0
  bool IsValid(std::string* error) const;
};

class PhysicsForecaster final : public EnergyForecaster {
 public:
  // Throws std::invalid_argument for invalid options.
  PhysicsForecaster(const protocol::Vessel& vessel, PhysicsForecasterOptions options = {});
  // The residual forecaster: `residual`'s "power_residual" predictor corrects the power, at the
  // model's step (which replaces options.step_s). Throws waverley::Error naming the predictor
  // when the model has none for this vessel's thrusters.
  PhysicsForecaster(const protocol::Vessel& vessel,
                    std::shared_ptr<const forecast::ForecastModel> residual,
                    PhysicsForecasterOptions options = {});

  std::string_view name() const override { return name_; }
  double step_s() const override { return options_.step_s; }
  void reset() override;
  void observe(const ForecastObservation& now) override;
  void forecast(Pilot pilot, int steps, EnergyForecast& out) override;

  // The estimate (for telemetry and tests): earth-frame disturbance force [east, north] and
  // body yaw moment.
  Eigen::Vector3d disturbance() const { return disturbance_earth_; }

 private:
  PhysicsForecasterOptions options_;
  std::string name_ = "physics";
  energy::HullModel hull_;
  Eigen::Matrix3d mass_inverse_;
  double hotel_w_;
  int control_substeps_;  // pilot steps per forecaster step (the vehicle's control rate)
  std::optional<ForecastObservation> last_;
  Eigen::Vector3d disturbance_earth_ = Eigen::Vector3d::Zero();
  double peak_thrust_power_w_ = 0.0;  // the most the thrusters were seen to draw

  // The residual forecaster's (none for the physics alone).
  struct Residual {
    std::shared_ptr<const forecast::ForecastModel> model;
    forecast::PredictorStepper stepper, branch;
    Eigen::VectorXd x;    // [residual, next duties]
    double last_w = 0.0;  // at the last observation
  };
  std::optional<Residual> residual_;

  double thrust_power_w(double curve_power_w) const;
  bool delivered(const ForecastObservation& o) const;
};

}  // namespace waverley::agent
