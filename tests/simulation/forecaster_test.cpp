// The energy forecasters against the simulated vessel: the pilot flies the vessel physics, the
// forecasters watch at 10 Hz, and what they forecast is compared with the energy the vessel
// then draws.
#include "sim_test_support.hpp"
#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/agent/learned_forecaster.hpp"
#include "waverley/agent/physics_forecaster.hpp"
#include "waverley/agent/pilot.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/forecast/arx_model.hpp"
#include "waverley/forecast/training_data.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/simulation/vessel_physics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace waverley::simulation {
namespace {

constexpr double kTick = 0.05;  // the agent's 20 Hz

// The pilot flying the vessel physics (true state, no sensors), observed every other tick.
class Flight {
 public:
  Flight(const protocol::Vessel& vessel, const WeatherOptions& weather)
      : vessel_(vessel),
        pilot_(vessel),
        physics_(vessel, world(vessel, weather), test::kStep, {}) {}

  agent::Pilot& pilot() { return pilot_; }
  double energy_j() const { return energy_j_; }
  double time_s() const { return ticks_ * kTick; }
  bool arrived() const { return arrived_; }
  void reset_arrival() { arrived_ = false; }

  // One tick: the pilot's command from the true state, then the physics until the next tick.
  void tick() {
    const energy::VesselState& s = physics_.state();
    const agent::PilotStep step = pilot_.step(s.eta, s.nu, kTick);
    arrived_ = arrived_ || step.arrived;
    command_ = step.command;
    physics_.command(command_.mode,
                     std::span<const double>(command_.duty.data(), command_.duty.size()));
    for (int k = 0; k < 6; ++k) {  // 6 x 1/120 s
      physics_.step();
      energy_j_ += physics_.power_w() * test::kStep;
    }
    ++ticks_;
  }
  agent::ForecastObservation observation() const {
    agent::ForecastObservation o;
    o.eta = physics_.state().eta;
    o.nu = physics_.state().nu;
    o.tau = command_.tau_achieved;
    o.duty = Eigen::Map<const Eigen::VectorXd>(command_.duty.data(), command_.duty.size());
    o.power_w = physics_.power_w();
    o.curve_power_w = command_.power_w;
    o.wind = physics_.wind_velocity();  // a perfect anemometer
    return o;
  }

 private:
  static WorldSpec world(const protocol::Vessel& vessel, const WeatherOptions& weather) {
    WorldSpec w;
    w.vessel = energy::nominal_sample_model(vessel, {});
    w.weather = weather;
    w.battery_capacity_j = vessel.battery.capacity_j;
    w.battery.draw_capacity = false;
    return w;
  }

  protocol::Vessel vessel_;
  agent::Pilot pilot_;
  VesselPhysics physics_;
  agent::ThrustCommand command_;
  double energy_j_ = 0.0;
  long ticks_ = 0;
  bool arrived_ = false;
};

WeatherOptions steady_wind() {
  WeatherOptions w;
  w.wind_speed_mps = 4.0;
  w.wind_from_deg = 0.0;  // from the north: the air moves south
  return w;
}

// Flies `seconds`, each forecaster observing every other tick.
void fly(Flight& f, double seconds, std::vector<agent::EnergyForecaster*> watchers) {
  const long ticks = std::lround(seconds / kTick);
  for (long k = 0; k < ticks; ++k) {
    f.tick();
    if (k % 2 == 1) {
      for (agent::EnergyForecaster* w : watchers) w->observe(f.observation());
    }
  }
}

// Forecasts `seconds` ahead from where the flight is, then flies them: {forecast, actual} J.
std::pair<double, double> forecast_and_fly(Flight& f, agent::EnergyForecaster& forecaster,
                                           double seconds) {
  const int steps = static_cast<int>(std::lround(seconds / forecaster.step_s()));
  agent::EnergyForecast forecast;
  forecaster.forecast(f.pilot(), steps, forecast);
  EXPECT_EQ(forecast.steps(), steps);
  const double start = f.energy_j();
  fly(f, seconds, {});
  return {forecast.energy_at(seconds), f.energy_j() - start};
}

TEST(EnergyForecast, InterpolatesBetweenSteps) {
  agent::EnergyForecast f;
  f.step_s = 0.5;
  f.energy_j = {10.0, 30.0, 40.0};
  EXPECT_DOUBLE_EQ(f.energy_at(0.0), 0.0);
  EXPECT_DOUBLE_EQ(f.energy_at(0.25), 5.0);
  EXPECT_DOUBLE_EQ(f.energy_at(0.75), 20.0);
  EXPECT_DOUBLE_EQ(f.energy_at(1.5), 40.0);
  EXPECT_DOUBLE_EQ(f.energy_at(9.0), 40.0);
  EXPECT_DOUBLE_EQ(f.horizon_s(), 1.5);
}

TEST(PersistenceForecaster, KeepsTheMeanOfItsWindow) {
  agent::PersistenceForecaster p(0.1, 2);
  const protocol::Vessel vessel = test::preset("waverley-asv");
  agent::EnergyForecast out;
  p.forecast(agent::Pilot(vessel), 10, out);
  EXPECT_EQ(out.steps(), 0);  // nothing observed
  agent::ForecastObservation o;
  for (double w : {100.0, 50.0, 70.0}) {
    o.power_w = w;
    p.observe(o);
  }
  p.forecast(agent::Pilot(vessel), 10, out);
  ASSERT_EQ(out.steps(), 10);
  EXPECT_DOUBLE_EQ(out.energy_j.back(), 60.0 * 1.0);  // (50 + 70) / 2 for 1 s
}

TEST(PhysicsForecaster, ForecastsATransitInSteadyWind) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  Flight f(vessel, steady_wind());
  f.pilot().transit({0.0, 0.0}, {150.0, 0.0});  // east, across the wind
  agent::PhysicsForecaster physics(vessel);
  fly(f, 30.0, {&physics});
  // The wind pushes south: the disturbance it estimated points that way.
  EXPECT_LT(physics.disturbance().y(), -1.0) << physics.disturbance().transpose();

  const auto [forecast, actual] = forecast_and_fly(f, physics, 30.0);
  EXPECT_NEAR(forecast, actual, 0.03 * actual);
}

TEST(PhysicsForecaster, SaysWhenTheTransitArrives) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  Flight f(vessel, steady_wind());
  f.pilot().transit({0.0, 0.0}, {60.0, 0.0});
  agent::PhysicsForecaster physics(vessel);
  fly(f, 20.0, {&physics});
  agent::EnergyForecast forecast;
  physics.forecast(f.pilot(), 1200, forecast);
  ASSERT_GT(forecast.arrival_step, 0);
  const double forecast_arrival_s = f.time_s() + forecast.arrival_step * forecast.step_s;
  while (!f.arrived() && f.time_s() < 200.0) f.tick();
  ASSERT_TRUE(f.arrived());
  EXPECT_NEAR(forecast_arrival_s, f.time_s(), 3.0);
}

// `s` fitted as a one-lag ARX predictor of `role`.
void add_arx_predictor(forecast::ForecastModel& model, const std::string& role,
                       const forecast::Sequence& s, std::vector<std::string> inputs,
                       std::vector<std::string> outputs) {
  forecast::NamedPredictor& p = model.predictors[role];
  p.inputs = std::move(inputs);
  p.outputs = std::move(outputs);
  p.predictor.input_scaling = forecast::fit_input_scaling({s});
  p.predictor.output_scaling = forecast::fit_target_scaling({s});
  forecast::ArxOptions one_lag;
  one_lag.lags = 1;
  p.predictor.arx = forecast::fit_arx(
      forecast::normalised({s}, p.predictor.input_scaling, p.predictor.output_scaling), one_lag);
}

// The hybrid's two predictors as ARX models fitted on a square of transits (the turns excite the
// duties) flown in `weather`, observed as the log would have them; with `wind`, the motion
// predictor also sees the wind in the body frame (hybrid-wind).
forecast::ForecastModel arx_hybrid(const protocol::Vessel& vessel, const WeatherOptions& weather,
                                   bool wind) {
  Flight teacher(vessel, weather);
  std::vector<agent::ForecastObservation> seen;
  const Eigen::Vector2d corners[] = {{0, 0}, {60, 0}, {60, 60}, {0, 60}, {0, 0}};
  for (int leg = 0; leg < 4; ++leg) {
    teacher.pilot().transit(corners[leg], corners[leg + 1]);
    for (long k = 0; k < 4000 && !teacher.arrived(); ++k) {
      teacher.tick();
      if (k % 2 == 1) seen.push_back(teacher.observation());
    }
    teacher.reset_arrival();
  }
  const int thrusters = static_cast<int>(vessel.thrusters.size());
  const auto n = static_cast<Eigen::Index>(seen.size() - 1);
  forecast::Sequence motion{Eigen::MatrixXd(wind ? 10 : 8, n), Eigen::MatrixXd(3, n)};
  forecast::Sequence power{Eigen::MatrixXd(1 + thrusters, n), Eigen::MatrixXd(1, n)};
  for (Eigen::Index k = 0; k < n; ++k) {
    const agent::ForecastObservation& now = seen[k];
    const agent::ForecastObservation& next = seen[k + 1];
    const double c = std::cos(now.eta.z()), s = std::sin(now.eta.z());
    motion.inputs.col(k).head<8>() << now.nu, s, c, now.tau;
    if (wind) motion.inputs.block<2, 1>(8, k) = forecast::body_from_earth(*now.wind, now.eta.z());
    motion.targets.col(k) = next.nu;
    power.inputs(0, k) = now.power_w;
    power.inputs.col(k).tail(thrusters) = next.duty;
    power.targets(0, k) = next.power_w;
  }
  forecast::ForecastModel model;
  model.forecaster = wind ? "arx-wind" : "arx";
  model.step_s = 0.1;
  add_arx_predictor(model, "motion", motion, forecast::motion_inputs(wind),
                    forecast::motion_outputs());
  add_arx_predictor(model, "power", power, forecast::power_inputs(thrusters),
                    forecast::power_outputs());
  return model;
}

// ARX predictors fitted on one flight of the same vessel, flown by the hybrid's loop on
// another: the learned forecaster's machinery (feed-in, branching, the control copies) end to
// end, with the linear baseline as its predictors.
TEST(LearnedForecaster, FliesItsPredictorsAroundThePilotCopy) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const int thrusters = static_cast<int>(vessel.thrusters.size());
  const forecast::ForecastModel model = arx_hybrid(vessel, steady_wind(), false);
  agent::LearnedForecaster learned(model, thrusters);
  EXPECT_EQ(learned.name(), "arx");
  Flight f(vessel, steady_wind());
  f.pilot().transit({0.0, 0.0}, {150.0, -20.0});
  fly(f, 30.0, {&learned});
  const auto [forecast, actual] = forecast_and_fly(f, learned, 20.0);
  EXPECT_NEAR(forecast, actual, 0.1 * actual);

  // A model without the roles this forecaster flies is refused, naming the predictor.
  forecast::ForecastModel partial = model;
  partial.predictors.erase("power");
  EXPECT_THROW(agent::LearnedForecaster(partial, thrusters), waverley::Error);
  EXPECT_THROW(agent::LearnedForecaster(model, thrusters + 1), waverley::Error);
}

// hybrid-wind: the motion predictor sees the measured wind (here fitted in gusts, so that the
// wind varies and its coefficients are identified); ahead the wind is held as last measured.
TEST(LearnedForecaster, TheWindModelFliesTheMeasuredWind) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const int thrusters = static_cast<int>(vessel.thrusters.size());
  WeatherOptions gusty = steady_wind();
  gusty.gust_std_mps = 1.5;
  const forecast::ForecastModel model = arx_hybrid(vessel, gusty, true);
  agent::LearnedForecaster learned(model, thrusters);
  Flight f(vessel, gusty);
  f.pilot().transit({0.0, 0.0}, {150.0, -20.0});
  fly(f, 30.0, {&learned});
  // The same state seen with the wind turned round, and with none: another forecast.
  const auto seen_with = [&](const Eigen::Vector2d& wind) {
    agent::LearnedForecaster other(model, thrusters);
    agent::ForecastObservation o = f.observation();
    o.wind = wind;
    other.observe(o);
    other.observe(o);
    agent::EnergyForecast out;
    other.forecast(f.pilot(), 200, out);
    return out.energy_at(20.0);
  };
  const Eigen::Vector2d wind = *f.observation().wind;
  EXPECT_GT(std::abs(seen_with(-wind) - seen_with(Eigen::Vector2d::Zero())), 1.0);
  const auto [forecast, actual] = forecast_and_fly(f, learned, 20.0);
  EXPECT_NEAR(forecast, actual, 0.15 * actual);
}

// The residual forecaster: the physics with a predicted power residual added (here a constant
// 25 W, an ARX model of no inputs but its constant), so that its forecast draws 25 W more than
// the physics alone over the same manoeuvre.
TEST(PhysicsForecaster, TheResidualAddsItsPredictedPower) {
  const protocol::Vessel vessel = test::preset("waverley-asv");
  const int thrusters = static_cast<int>(vessel.thrusters.size());
  auto model = std::make_shared<forecast::ForecastModel>();
  model->forecaster = "residual";
  model->step_s = 0.1;
  forecast::NamedPredictor& p = model->predictors["power_residual"];
  p.inputs = forecast::power_residual_inputs(thrusters);
  p.outputs = forecast::power_residual_outputs();
  p.predictor.input_scaling = {Eigen::VectorXd::Zero(1 + thrusters),
                               Eigen::VectorXd::Ones(1 + thrusters)};
  p.predictor.output_scaling = {Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)};
  forecast::ArxModel constant;
  constant.inputs = 1 + thrusters;
  constant.lags = 1;
  constant.coefficients = Eigen::MatrixXd::Zero(1, 2 + thrusters);
  constant.coefficients(0, 1 + thrusters) = 25.0;
  p.predictor.arx = constant;

  agent::PhysicsForecaster residual(vessel, model);
  agent::PhysicsForecaster physics(vessel);
  EXPECT_EQ(residual.name(), "residual");
  Flight f(vessel, steady_wind());
  f.pilot().transit({0.0, 0.0}, {150.0, 0.0});
  fly(f, 30.0, {&residual, &physics});
  agent::EnergyForecast with, without;
  residual.forecast(f.pilot(), 200, with);
  physics.forecast(f.pilot(), 200, without);
  ASSERT_EQ(with.steps(), 200);
  // The first step still carries the residual last observed (about 0 here: no noise).
  EXPECT_NEAR(with.energy_at(20.0) - without.energy_at(20.0), 25.0 * 20.0, 10.0);

  auto without_residual = std::make_shared<forecast::ForecastModel>(*model);
  without_residual->predictors.clear();
  EXPECT_THROW(agent::PhysicsForecaster(vessel, without_residual), waverley::Error);
}

}  // namespace
}  // namespace waverley::simulation
