#include "waverley/simulation/plant_arguments.hpp"

#include "waverley/protocol/error.hpp"

#include <cmath>
#include <sstream>
#include <vector>

namespace waverley::simulation {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

// Comma-separated finite numbers, between `least` and `most` of them.
std::vector<double> numbers(const std::string& text, std::size_t least, std::size_t most,
                            const std::string& option, const std::string& form) {
  // getline drops a trailing empty item: "4,270," must not read as "4,270".
  if (!text.empty() && text.back() == ',') {
    throw Error(ErrorCode::kInvalidField, "expected " + form + ", got \"" + text + "\"", option);
  }
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(value)) {
      throw Error(ErrorCode::kInvalidField, "\"" + item + "\" is not a number; expected " + form,
                  option);
    }
    out.push_back(value);
  }
  if (out.size() < least || out.size() > most) {
    throw Error(ErrorCode::kInvalidField, "expected " + form + ", got \"" + text + "\"", option);
  }
  return out;
}

void non_negative(double value, const std::string& what, const std::string& option) {
  if (value < 0.0) throw Error(ErrorCode::kInvalidField, what + " must be >= 0", option);
}

}  // namespace

void parse_wind_argument(const std::string& text, WeatherOptions& weather) {
  const auto v = numbers(text, 2, 3, "--wind", "SPEED_MS,FROM_DEG[,GUST_MS]");
  non_negative(v[0], "the wind speed", "--wind");
  weather.wind_speed_mps = v[0];
  weather.wind_from_deg = v[1];
  if (v.size() > 2) {
    non_negative(v[2], "the gust level", "--wind");
    weather.gust_std_mps = v[2];
  }
}

void parse_current_argument(const std::string& text, WeatherOptions& weather) {
  const auto v = numbers(text, 2, 2, "--current", "SPEED_MS,TO_DEG");
  non_negative(v[0], "the current speed", "--current");
  weather.current_speed_mps = v[0];
  weather.current_to_deg = v[1];
}

void parse_heading_bias_argument(const std::string& text, SensorOptions& sensors) {
  const auto v = numbers(text, 1, 2, "--heading-bias", "DEG[,START_S]");
  sensors.heading_bias_rad = v[0] * kDegToRad;
  if (v.size() > 1) {
    non_negative(v[1], "the fault's start time", "--heading-bias");
    sensors.heading_bias_start_s = v[1];
  }
}

}  // namespace waverley::simulation
