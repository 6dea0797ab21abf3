// Vehicle telemetry on the wire: the sample a vehicle writes, the batch it posts
// (POST /v1/missions/{id}/vehicles/{vehicle}/telemetry: {"samples": [sample, ...]}, no other
// keys), the server's validation of it field by field with JSON pointers (/samples/3/t), and
// the limits both sides keep. Each sample:
//   "t"            unix seconds, required, a number in [0, 1e11)
//   "lat", "lon"   WGS-84 degrees, both or neither; lat in [-90, 90], lon in [-180, 180]
//   "x", "y"       local metres east / north of the mission home, both or neither, |.| <= 1e6
//   "heading_deg"  compass heading of the bow: degrees clockwise from true north, [0, 360]
//   "speed_mps"    speed over ground, [0, 100]
//   "power_w"      electrical power drawn, [-1e6, 1e6] (negative while charging)
//   "energy_j"     energy consumed since the mission start, >= 0
//   "voltage_v"    battery terminal voltage, [0, 1000]
//   "forecast"     {"horizon_s" (0, 3600], "energy_j": the energy expected to be drawn over the
//                  next horizon_s, "low_j", "high_j": its band (both or neither, low <= high)}:
//                  the onboard forecaster's (issue 13); may be null
//   "survival"     {"b", "p", "t"}: the supervisor's survival probabilities, each in [0, 1] or
//                  null; the object itself may be null (belief checks: b = P(safe return),
//                  p = P(the route fits the usable energy), t = the leg's survival)
//   "belief"       the supervisor's belief (belief checks): {"remaining_j": the remaining
//                  route's expected energy, "low_j", "high_j": its 90 % band (low <= high),
//                  "home_j": straight home from here, "p_home", "p_fit" in [0, 1], "ess": the
//                  worlds' effective sample size, "scale": the learned overrun (> 0),
//                  "usable_j", "usable_std_j": the battery's usable energy left, "soc": its
//                  estimated state of charge in [0, 1]}, all required; may be null
//   "mode"         string, 1-64 characters (what the vehicle is doing: "transit", ...)
//   "task"         the task being worked on: string of 1-128 characters, or null
//   "events"       [{"kind": string (1-64 characters), ...free fields}] (events.hpp), at most
//                  kMaxEventsPerSample per sample and kMaxEventsPerBatch per batch, each at most
//                  kMaxEventBytes as compact JSON (413 beyond); the keys "vehicle" and "t" are
//                  reserved (the server adds them)
// Every field but "t" is optional; any other key is an error (with a "did you mean").
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace waverley::protocol {

// Samples per POST: an hour at 1 Hz, so a vehicle can flush a long dropout buffer in one go.
inline constexpr std::size_t kMaxTelemetryBatch = 3600;
// Samples per GET page: the default and the most a client may ask for with ?limit.
inline constexpr std::size_t kDefaultTelemetryPage = 1000;
inline constexpr std::size_t kMaxTelemetryPage = 10000;
inline constexpr std::size_t kMaxEventsPerSample = 100;
// The server announces events one by one on its in-memory event bus, which keeps the latest 1000
// per mission: bounds on their number per batch and on each one's size keep that memory small.
inline constexpr std::size_t kMaxEventsPerBatch = 1000;
inline constexpr std::size_t kMaxEventBytes = 4096;  // compact JSON

// What a vehicle reports, as it writes it. Absent optionals are left out; a survival that was
// not evaluated (NaN) is written as null.
struct TelemetrySample {
  double t = 0.0;
  struct Pose {
    double x = 0.0, y = 0.0;      // local metres
    double lat = 0.0, lon = 0.0;  // WGS-84 degrees
    double heading_deg = 0.0;     // compass
    double speed_mps = 0.0;
  };
  std::optional<Pose> pose;  // once navigation is initialised
  double energy_j = 0.0;
  double power_w = 0.0;
  double voltage_v = std::numeric_limits<double>::quiet_NaN();  // NaN: left out
  struct Forecast {
    double horizon_s = 0.0;
    double energy_j = 0.0;
    std::optional<double> low_j, high_j;  // the band, once the vehicle has calibrated one
  };
  std::optional<Forecast> forecast;
  double survival_b = 0.0, survival_p = 0.0, survival_t = 0.0;
  struct Belief {
    double remaining_j = 0.0, low_j = 0.0, high_j = 0.0, home_j = 0.0;
    double p_home = 1.0, p_fit = 1.0, ess = 0.0, scale = 1.0;
    double usable_j = 0.0, usable_std_j = 0.0, soc = 0.0;
  };
  std::optional<Belief> belief;
  std::string mode;                    // empty: left out
  std::string task;                    // empty: null (no current task)
  std::vector<nlohmann::json> events;  // events.hpp, at most kMaxEventsPerSample
};
nlohmann::json to_json(const TelemetrySample& sample);

// A sample as the server validated it: its t, the sample with known keys only (as stored and
// served), and its events array (empty when none).
struct TelemetryRecord {
  double t = 0.0;
  nlohmann::json json;
  nlohmann::json events;
};

// Throws waverley::Error naming the field: kParseError / kInvalidField / kMissingField (400),
// kTooLarge (413) for more than kMaxTelemetryBatch samples (field /samples) or over the event
// limits (field: the events array or the event).
std::vector<TelemetryRecord> parse_telemetry_batch(const nlohmann::json& body);

}  // namespace waverley::protocol
