#include "waverley/agent/forecaster_choice.hpp"

#include "waverley/agent/learned_forecaster.hpp"
#include "waverley/agent/physics_forecaster.hpp"
#include "waverley/protocol/error.hpp"

namespace waverley::agent {

std::unique_ptr<EnergyForecaster> forecaster_for(
    std::shared_ptr<const forecast::ForecastModel> model, const protocol::Vessel& vessel) {
  if (model->forecaster == "residual") return std::make_unique<PhysicsForecaster>(vessel, model);
  return std::make_unique<LearnedForecaster>(model, static_cast<int>(vessel.thrusters.size()));
}

ForecasterChoice::ForecasterChoice(const std::string& spec, const std::string& option)
    : spec_(spec), option_(option) {
  if (spec_ == "physics" || spec_ == "persistence") return;
  try {
    model_ = std::make_shared<const forecast::ForecastModel>(forecast::read_forecast_model(spec_));
  } catch (const Error& e) {
    throw Error(e.code(),
                "\"" + spec_ + "\" is neither physics, persistence nor a model file: " + e.what(),
                option_);
  }
}

std::unique_ptr<EnergyForecaster> ForecasterChoice::make(const protocol::Vessel& vessel) const {
  if (spec_ == "physics") return std::make_unique<PhysicsForecaster>(vessel);
  if (spec_ == "persistence") return std::make_unique<PersistenceForecaster>(0.1);
  try {
    return forecaster_for(model_, vessel);
  } catch (const Error& e) {
    throw Error(e.code(), spec_ + ": " + e.what() + " (vessel " + vessel.name + ")", option_);
  }
}

}  // namespace waverley::agent
