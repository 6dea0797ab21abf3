// The onboard energy forecaster's interface (SPEC §6, issue 13): forecasters watch the vehicle
// step by step (observe) and, on demand, fly a copy of the vehicle's pilot ahead to forecast the
// energy it will draw (forecast). The paper's hybrid (learned motion and power around the control
// copies, learned_forecaster.hpp), the planner's physics (physics_forecaster.hpp) and persistence
// (here) implement it, so that the supervisor and the evaluation treat them alike.
#pragma once

#include "waverley/agent/pilot.hpp"

#include <Eigen/Core>

#include <optional>
#include <string_view>
#include <vector>

namespace waverley::agent {

// The vehicle at one forecaster step.
struct ForecastObservation {
  Eigen::Vector3d eta = Eigen::Vector3d::Zero();  // the EKF's [x, y, psi]
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();   // and [u, v, r]
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();  // achieved body force of the command in force
  Eigen::VectorXd duty;                           // per thruster, of the command in force
  double power_w = 0.0;                           // measured at the battery
  double curve_power_w = 0.0;  // the command's thruster power by the vessel's curves
  // The anemometer's true wind over ground (east, north, m/s); none without an anemometer.
  std::optional<Eigen::Vector2d> wind;
};

struct EnergyForecast {
  double step_s = 0.1;
  // From the origin (the last observation) to the end of each step: energy_j[k] after k + 1
  // steps, power_w[k] at that time.
  std::vector<double> energy_j, power_w;
  // The step at which the pilot copy reached its transit's waypoint (the forecast stops there:
  // what comes next is the plan's, not the manoeuvre's), or -1 when it did not within the
  // horizon. Holds never arrive.
  int arrival_step = -1;

  int steps() const { return static_cast<int>(energy_j.size()); }
  double horizon_s() const { return step_s * steps(); }
  // The energy `t` seconds ahead, linear between steps; the last value past the end.
  double energy_at(double t) const;
};

class EnergyForecaster {
 public:
  virtual ~EnergyForecaster() = default;

  virtual std::string_view name() const = 0;
  virtual double step_s() const = 0;
  // Forget what was observed (a new run).
  virtual void reset() = 0;
  // The vehicle now; called once per step_s.
  virtual void observe(const ForecastObservation& now) = 0;
  // Up to `steps` ahead of the last observation, flying `pilot` (a copy of the vehicle's, set to
  // its manoeuvre). Nothing observed yet: an empty forecast. Allocates only what `out` needs.
  virtual void forecast(Pilot pilot, int steps, EnergyForecast& out) = 0;
};

// Power stays as it was: the mean of the last `window` observed powers, times the time ahead.
// The baseline every other forecaster must beat; it knows nothing of the manoeuvre.
class PersistenceForecaster final : public EnergyForecaster {
 public:
  explicit PersistenceForecaster(double step_s, int window = 1);

  std::string_view name() const override { return "persistence"; }
  double step_s() const override { return step_s_; }
  void reset() override;
  void observe(const ForecastObservation& now) override;
  void forecast(Pilot pilot, int steps, EnergyForecast& out) override;

 private:
  double step_s_;
  std::vector<double> recent_w_;  // ring of the last `window` powers
  std::size_t next_ = 0, count_ = 0;
};

}  // namespace waverley::agent
