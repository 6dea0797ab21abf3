// The forecaster an operator chooses on the command line (`--forecaster physics|persistence|
// MODEL.json`), read once and built per run (a campaign flies many runs on many threads).
#pragma once

#include "waverley/agent/energy_forecaster.hpp"
#include "waverley/forecast/model_file.hpp"
#include "waverley/protocol/vessel.hpp"

#include <memory>
#include <string>

namespace waverley::agent {

// The forecaster a model file serves, for `vessel`: the residual forecaster (the physics with
// the model's power residual) for a "residual" model, the learned hybrid otherwise. Throws
// waverley::Error naming the predictor when the model's do not fit the vessel's thrusters.
std::unique_ptr<EnergyForecaster> forecaster_for(
    std::shared_ptr<const forecast::ForecastModel> model, const protocol::Vessel& vessel);

class ForecasterChoice {
 public:
  // "physics", "persistence", or a model file (waverley forecast train). Throws waverley::Error
  // naming `option` for a file that is not a model.
  ForecasterChoice(const std::string& spec, const std::string& option = "--forecaster");

  // A new forecaster for `vessel`. Throws waverley::Error naming the option when the model's
  // predictors do not fit the vessel's thrusters.
  std::unique_ptr<EnergyForecaster> make(const protocol::Vessel& vessel) const;
  const std::string& spec() const { return spec_; }

 private:
  std::string spec_, option_;
  std::shared_ptr<const forecast::ForecastModel> model_;  // for a model file
};

}  // namespace waverley::agent
