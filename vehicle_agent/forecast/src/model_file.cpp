#include "waverley/forecast/model_file.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/json_text.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace waverley::forecast {
namespace {

using protocol::Bound;
using protocol::JsonReader;
using protocol::ObjectReader;

constexpr const char* kFormat = "waverley-forecast-model";
constexpr int kVersion = 1;

std::vector<double> to_vector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

Eigen::VectorXd vector_of(const JsonReader& r, Eigen::Index size, const Bound& bound) {
  const std::vector<double> values = r.numbers(bound);
  if (static_cast<Eigen::Index>(values.size()) != size) {
    r.fail("expected " + std::to_string(size) + " numbers, got " + std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), size);
}

std::vector<std::string> names_of(const JsonReader& r) {
  std::vector<std::string> names;
  for (const JsonReader& e : r.elements()) names.push_back(e.non_empty_string());
  if (names.empty()) r.fail("expected at least one name");
  return names;
}

int width(ObjectReader& o, std::string_view key) {
  return static_cast<int>(o.required(key).integer(1, 4096));
}

// A loss, or null when there is none (NaN: no validation set, or ARX predictors).
nlohmann::ordered_json loss_json(double loss) {
  return std::isfinite(loss) ? nlohmann::ordered_json(loss) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json provenance_json(const Provenance& p) {
  return {{"created_utc", p.created_utc},
          {"tool", p.tool},
          {"logs", p.logs},
          {"validation_logs", p.validation_logs},
          {"training_steps", p.training_steps},
          {"validation_steps", p.validation_steps},
          {"epochs", p.epochs},
          {"seed", p.seed},
          {"train_loss", loss_json(p.train_loss)},
          {"validation_loss", loss_json(p.validation_loss)},
          {"training_seconds", p.training_seconds}};
}

Provenance parse_provenance(ObjectReader o) {
  Provenance p;
  p.created_utc = o.string("created_utc");
  p.tool = o.string("tool");
  for (const JsonReader& e : o.required("logs").elements()) p.logs.push_back(e.string());
  for (const JsonReader& e : o.required("validation_logs").elements()) {
    p.validation_logs.push_back(e.string());
  }
  constexpr std::int64_t kMax = std::numeric_limits<std::int64_t>::max();
  p.training_steps = o.required("training_steps").integer(0, kMax);
  p.validation_steps = o.required("validation_steps").integer(0, kMax);
  p.epochs = static_cast<int>(o.required("epochs").integer(0, 1 << 30));
  p.seed = o.required("seed").unsigned_integer();
  // NaN (no validation set) is written as null.
  const auto loss = [&o](std::string_view key) {
    const JsonReader r = o.required(key);
    return r.json().is_null() ? std::numeric_limits<double>::quiet_NaN()
                              : r.number(Bound::non_negative());
  };
  p.train_loss = loss("train_loss");
  p.validation_loss = loss("validation_loss");
  p.training_seconds = o.number("training_seconds", Bound::non_negative());
  o.finish();
  return p;
}

nlohmann::ordered_json predictor_json(const NamedPredictor& named) {
  const Predictor& p = named.predictor;
  nlohmann::ordered_json j;
  j["kind"] = core::name_of(p.kind());
  j["inputs"] = named.inputs;
  j["outputs"] = named.outputs;
  j["scaling"] = {{"input_mean", to_vector(p.input_scaling.mean)},
                  {"input_scale", to_vector(p.input_scaling.scale)},
                  {"output_mean", to_vector(p.output_scaling.mean)},
                  {"output_scale", to_vector(p.output_scaling.scale)}};
  if (p.network) {
    const NetworkShape& s = p.network->shape();
    j["network"] = {{"latent", s.latent},
                    {"hidden", s.hidden},
                    {"dense", s.dense},
                    {"parameters", to_vector(p.network->parameters())}};
  } else {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (Eigen::Index i = 0; i < p.arx->coefficients.rows(); ++i) {
      rows.push_back(to_vector(p.arx->coefficients.row(i).transpose()));
    }
    j["arx"] = {{"lags", p.arx->lags}, {"coefficients", rows}};
  }
  return j;
}

NamedPredictor parse_predictor(ObjectReader o) {
  const auto kind = o.required("kind").named<PredictorKind>();
  NamedPredictor named;
  named.inputs = names_of(o.required("inputs"));
  named.outputs = names_of(o.required("outputs"));
  const auto n = static_cast<Eigen::Index>(named.inputs.size());
  const auto m = static_cast<Eigen::Index>(named.outputs.size());

  Predictor& p = named.predictor;
  ObjectReader scaling = o.required("scaling").object();
  p.input_scaling.mean = vector_of(scaling.required("input_mean"), n, Bound::any());
  p.input_scaling.scale = vector_of(scaling.required("input_scale"), n, Bound::positive());
  p.output_scaling.mean = vector_of(scaling.required("output_mean"), m, Bound::any());
  p.output_scaling.scale = vector_of(scaling.required("output_scale"), m, Bound::positive());
  scaling.finish();

  if (kind == PredictorKind::kLstm) {
    ObjectReader net = o.required("network").object();
    NetworkShape shape;
    shape.inputs = static_cast<int>(n);
    shape.outputs = static_cast<int>(m);
    shape.latent = width(net, "latent");
    shape.hidden = width(net, "hidden");
    shape.dense = width(net, "dense");
    const JsonReader parameters = net.required("parameters");
    p.network.emplace(shape, vector_of(parameters, ParameterLayout(shape).size, Bound::any()));
    net.finish();
  } else {
    ObjectReader arx = o.required("arx").object();
    ArxModel a;
    a.inputs = static_cast<int>(n);
    a.lags = static_cast<int>(arx.required("lags").integer(1, 1 << 16));
    const JsonReader rows = arx.required("coefficients");
    if (static_cast<Eigen::Index>(rows.array_size()) != m) {
      rows.fail("expected one row per output (" + std::to_string(m) + ")");
    }
    a.coefficients.resize(m, a.lags * n + 1);
    for (Eigen::Index i = 0; i < m; ++i) {
      a.coefficients.row(i) = vector_of(rows.element(i), a.coefficients.cols(), Bound::any());
    }
    p.arx = std::move(a);
    arx.finish();
  }
  o.finish();
  return named;
}

}  // namespace

nlohmann::ordered_json forecast_model_json(const ForecastModel& model) {
  nlohmann::ordered_json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["forecaster"] = model.forecaster;
  j["step_s"] = model.step_s;
  nlohmann::ordered_json predictors = nlohmann::ordered_json::object();
  for (const auto& [role, named] : model.predictors) predictors[role] = predictor_json(named);
  j["predictors"] = std::move(predictors);
  j["provenance"] = provenance_json(model.provenance);
  return j;
}

ForecastModel parse_forecast_model(const nlohmann::json& document) {
  ObjectReader o = JsonReader(document, "").object();
  if (o.string("format") != kFormat) {
    JsonReader(document.at("format"), "/format").fail(std::string("expected \"") + kFormat + "\"");
  }
  o.required("version").integer(kVersion, kVersion);
  ForecastModel model;
  model.forecaster = o.required("forecaster").non_empty_string();
  model.step_s = o.number("step_s", Bound::positive());
  const JsonReader predictors = o.required("predictors");
  ObjectReader roles = predictors.object();
  for (const auto& [role, value] : predictors.json().items()) {
    model.predictors.emplace(role, parse_predictor(roles.required(role).object()));
  }
  if (model.predictors.empty()) predictors.fail("expected at least one predictor");
  model.provenance = parse_provenance(o.required("provenance").object());
  o.finish();
  return model;
}

void write_forecast_model(const std::string& path, const ForecastModel& model) {
  // Written beside the target and renamed over it, so that a vehicle never reads half a model.
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    out << protocol::json_text(forecast_model_json(model), 1) << '\n';
    if (!out.flush()) {
      throw Error(ErrorCode::kInvalidField, "cannot write the model file " + partial);
    }
  }
  std::filesystem::rename(partial, path);
}

ForecastModel read_forecast_model(const std::string& path) {
  return parse_forecast_model(protocol::read_json_file(path));
}

const Predictor& predictor_of(const ForecastModel& model, const std::string& role,
                              const std::vector<std::string>& inputs,
                              const std::vector<std::string>& outputs) {
  const auto it = model.predictors.find(role);
  if (it == model.predictors.end()) {
    throw Error(ErrorCode::kInvalidField, "the model has no " + role + " predictor",
                "/predictors/" + role);
  }
  if (it->second.inputs != inputs || it->second.outputs != outputs) {
    throw Error(ErrorCode::kInvalidField,
                "the " + role +
                    " predictor's features are not this forecaster's (another "
                    "vessel's thrusters, or another model's roles)",
                "/predictors/" + role + "/inputs");
  }
  return it->second.predictor;
}

}  // namespace waverley::forecast
