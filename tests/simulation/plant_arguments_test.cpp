// The command-line forms of the plant's weather and fault (--wind, --current, --heading-bias):
// the values they set, and errors naming the option.
#include "waverley/simulation/plant_arguments.hpp"
#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <string>

namespace waverley::simulation {
namespace {

template <typename Parse>
void expect_rejected(Parse parse, const std::string& text, const std::string& option) {
  try {
    parse(text);
    ADD_FAILURE() << option << " \"" << text << "\" accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField) << text;
    EXPECT_EQ(e.field(), option) << text << ": " << e.what();
  }
}

TEST(PlantArguments, WindWithGust) {
  WeatherOptions w;
  parse_wind_argument("4,270,1.5", w);
  EXPECT_DOUBLE_EQ(w.wind_speed_mps, 4.0);
  EXPECT_DOUBLE_EQ(w.wind_from_deg, 270.0);  // compass degrees, as the weather takes them
  EXPECT_DOUBLE_EQ(w.gust_std_mps, 1.5);
}

TEST(PlantArguments, WindWithoutGustKeepsTheGustLevel) {
  WeatherOptions w;
  w.gust_std_mps = 0.75;
  w.current_speed_mps = 0.3;
  parse_wind_argument("4,270", w);
  EXPECT_DOUBLE_EQ(w.wind_speed_mps, 4.0);
  EXPECT_DOUBLE_EQ(w.wind_from_deg, 270.0);
  EXPECT_DOUBLE_EQ(w.gust_std_mps, 0.75);
  EXPECT_DOUBLE_EQ(w.current_speed_mps, 0.3);  // the current is not the wind's
}

TEST(PlantArguments, BadWindNamesTheOption) {
  const auto parse = [](const std::string& text) {
    WeatherOptions w;
    parse_wind_argument(text, w);
  };
  for (const char* text : {"4", "a,270", "-1,0", "4,270,1,2", "4,270,-1", "", "4,,1", "4,270x",
                           "inf,0", "4,nan", "4,270,", "4,270,1,"}) {
    expect_rejected(parse, text, "--wind");
  }
}

TEST(PlantArguments, Current) {
  WeatherOptions w;
  w.wind_speed_mps = 3.0;
  parse_current_argument("0.4,90", w);
  EXPECT_DOUBLE_EQ(w.current_speed_mps, 0.4);
  EXPECT_DOUBLE_EQ(w.current_to_deg, 90.0);
  EXPECT_DOUBLE_EQ(w.wind_speed_mps, 3.0);
}

TEST(PlantArguments, BadCurrentNamesTheOption) {
  const auto parse = [](const std::string& text) {
    WeatherOptions w;
    parse_current_argument(text, w);
  };
  for (const char* text : {"0.4", "a,90", "-0.1,90", "0.4,90,1", ""}) {
    expect_rejected(parse, text, "--current");
  }
}

TEST(PlantArguments, HeadingBiasInRadiansFromTheStartTime) {
  SensorOptions s;
  parse_heading_bias_argument("15", s);
  EXPECT_NEAR(s.heading_bias_rad, 15.0 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_DOUBLE_EQ(s.heading_bias_start_s, 0.0);
  parse_heading_bias_argument("-30,120", s);
  EXPECT_NEAR(s.heading_bias_rad, -std::numbers::pi / 6.0, 1e-15);  // a bias may be negative
  EXPECT_DOUBLE_EQ(s.heading_bias_start_s, 120.0);
}

TEST(PlantArguments, BadHeadingBiasNamesTheOption) {
  const auto parse = [](const std::string& text) {
    SensorOptions s;
    parse_heading_bias_argument(text, s);
  };
  for (const char* text : {"", "deg", "15,-1", "15,10,3", "15,soon"}) {
    expect_rejected(parse, text, "--heading-bias");
  }
}

}  // namespace
}  // namespace waverley::simulation
