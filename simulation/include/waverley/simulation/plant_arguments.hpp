// Command-line forms of the plant's weather and fault, shared by `waverley-agent --sim` and
// `waverley sim`:
//   --wind SPEED_MS,FROM_DEG[,GUST_MS]   mean wind (from, compass degrees) and gust std
//   --current SPEED_MS,TO_DEG            current (to, compass degrees)
//   --heading-bias DEG[,START_S]         IMU heading fault from START_S (default 0) on
// Each throws waverley::Error (kInvalidField) naming the option.
#pragma once

#include "waverley/simulation/plant.hpp"

#include <string>

namespace waverley::simulation {

void parse_wind_argument(const std::string& text, WeatherOptions& weather);
void parse_current_argument(const std::string& text, WeatherOptions& weather);
void parse_heading_bias_argument(const std::string& text, SensorOptions& sensors);

}  // namespace waverley::simulation
