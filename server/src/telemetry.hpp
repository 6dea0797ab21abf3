// Vehicle telemetry on the wire: the batch a vehicle posts, validated field by field with JSON
// pointers (/samples/3/t), and the limits on batches and pages. Private to server/src.
//
// POST body: {"samples": [sample, ...]} (no other keys), each sample:
//   "t"            unix seconds, required, a number in [0, 1e11)
//   "lat", "lon"   WGS-84 degrees, both or neither; lat in [-90, 90], lon in [-180, 180]
//   "x", "y"       local metres east / north of the mission home, both or neither, |.| <= 1e6
//   "heading_deg"  compass heading of the bow: degrees clockwise from true north, [0, 360]
//   "speed_mps"    speed over ground, [0, 100]
//   "power_w"      electrical power drawn, [-1e6, 1e6] (negative while charging)
//   "energy_j"     energy consumed since the mission start, >= 0
//   "survival"     {"b", "p", "t"}: the supervisor's survival probabilities, each in [0, 1] or
//                  null; the object itself may be null
//   "mode"         string, 1-64 characters (e.g. "transit", "hold", "return", "manual")
//   "task"         the task being worked on: string of 1-128 characters, or null
//   "events"       [{"kind": string (1-64 characters), ...free fields}], at most 100 per sample
//                  and 1000 per batch, each at most 4096 bytes as compact JSON (413 beyond);
//                  the keys "vehicle" and "t" are reserved (the server adds them)
// Every field but "t" is optional; any other key is an error (with a "did you mean").
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace waverley::server {

class ServerContext;

// Samples per POST: an hour at 1 Hz, so a vehicle can flush a long dropout buffer in one go.
inline constexpr std::size_t kMaxTelemetryBatch = 3600;
// Samples per GET page: the default and the most a client may ask for with ?limit.
inline constexpr std::size_t kDefaultTelemetryPage = 1000;
inline constexpr std::size_t kMaxTelemetryPage = 10000;
inline constexpr std::size_t kMaxEventsPerSample = 100;
// Events are announced one by one on the in-memory event bus, which keeps the latest 1000 per
// mission: bounds on their number per batch and on each one's size keep that memory small.
inline constexpr std::size_t kMaxEventsPerBatch = 1000;
inline constexpr std::size_t kMaxEventBytes = 4096;  // compact JSON

struct TelemetrySample {
  double t = 0.0;
  nlohmann::json json;    // the sample as stored and served: known keys only
  nlohmann::json events;  // its events array (empty when none)
};

// Throws waverley::Error naming the field: kParseError / kInvalidField / kMissingField (400),
// kTooLarge (413) for more than kMaxTelemetryBatch samples (field /samples) or over the event
// limits (field: the events array or the event).
std::vector<TelemetrySample> parse_telemetry_batch(const nlohmann::json& body);

// GET /v1/missions/{id}/events (server-sent events); routes_events.cpp.
void add_event_routes(ServerContext& ctx);

}  // namespace waverley::server
