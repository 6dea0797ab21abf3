// The paper's hybrid forecaster (SPEC §6): a learned motion predictor (nu_{k+1} from nu_k,
// psi_k, tau_k) and a learned power predictor (P_{k+1} from P_k, d_{k+1}) around copies of the
// vehicle's guidance, autopilot and allocation. Each step ahead: the motion predictor gives nu,
// integrating it gives eta, the pilot copy gives the achieved tau (fed back) and the duties, the
// power predictor gives P, and the trapezoid gives energy. The predictors are a model file's
// (waverley forecast train): LSTMs for the paper's hybrid, ARX models for the linear baseline.
//
// The predictors' states follow the vehicle: each observation steps them with the previous
// step's inputs (whose next values it now knows), so that a forecast branches off a state that
// has seen the whole run, as the paper's feed-in of ground truth before forecasting.
//
// A motion predictor trained with wind (hybrid-wind) also sees the anemometer's true wind in the
// body frame; ahead, the wind is held as last measured (over ground: the vessel turns under it).
// Without a measurement it reads as calm.
#pragma once

#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/forecast/model_file.hpp"
#include "waverley/forecast/predictor.hpp"

#include <Eigen/Core>

#include <memory>
#include <optional>
#include <string>

namespace waverley::agent {

class LearnedForecaster final : public EnergyForecaster {
 public:
  // Throws waverley::Error naming the predictor when the model lacks the "motion" or "power"
  // role or their features are not the ones these predictors take for `thrusters` thrusters.
  // The model must outlive the forecaster.
  LearnedForecaster(const forecast::ForecastModel& model, int thrusters);
  // The same, keeping the model alive with the forecaster.
  LearnedForecaster(std::shared_ptr<const forecast::ForecastModel> model, int thrusters);

  std::string_view name() const override { return name_; }
  double step_s() const override { return step_s_; }
  void reset() override;
  void observe(const ForecastObservation& now) override;
  void forecast(Pilot pilot, int steps, EnergyForecast& out) override;

 private:
  // [nu, sin psi, cos psi, tau(, wind in the body frame)] and [P, d_next] into the buffers.
  void motion_input(const Eigen::Vector3d& nu, double psi, const Eigen::Vector3d& tau,
                    const Eigen::Vector2d& wind);
  void power_input(double power_w, const Eigen::VectorXd& next_duty);

  LearnedForecaster(const forecast::ForecastModel& model, int thrusters,
                    std::shared_ptr<const forecast::ForecastModel> owned);

  std::shared_ptr<const forecast::ForecastModel> owned_;  // may be null: the caller keeps it
  std::string name_;
  double step_s_;
  bool wind_;  // the motion predictor takes the wind
  forecast::PredictorStepper motion_, power_;
  forecast::PredictorStepper motion_branch_, power_branch_;  // a forecast's copies
  Eigen::VectorXd motion_x_, power_x_;
  std::optional<ForecastObservation> last_;
};

}  // namespace waverley::agent
