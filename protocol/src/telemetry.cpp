#include "waverley/protocol/telemetry.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"

#include <cmath>
#include <optional>

namespace waverley::protocol {
namespace {

std::string bounded_string(const JsonReader& r, std::size_t max_length) {
  std::string s = r.non_empty_string();
  if (s.size() > max_length) {
    r.fail("expected a string of at most " + std::to_string(max_length) + " characters");
  }
  return s;
}

// Both keys of a pair, or neither: a latitude without its longitude is no position.
void pair(ObjectReader& o, nlohmann::json& out, const char* a, const char* b, const Bound& bound_a,
          const Bound& bound_b) {
  const bool has_a = o.has(a);
  const bool has_b = o.has(b);
  if (has_a != has_b) {
    throw_missing(o.field_path(has_a ? b : a));
  }
  if (has_a) {
    out[a] = o.number(a, bound_a);
    out[b] = o.number(b, bound_b);
  }
}

void optional_number(ObjectReader& o, nlohmann::json& out, const char* key, const Bound& bound) {
  if (auto r = o.optional(key)) out[key] = r->number(bound);
}

nlohmann::json parse_survival(const JsonReader& r) {
  if (r.json().is_null()) return nullptr;
  ObjectReader o = r.object();
  nlohmann::json out = nlohmann::json::object();
  for (const char* key : {"b", "p", "t"}) {
    if (auto v = o.optional(key)) {
      out[key] =
          v->json().is_null() ? nlohmann::json() : nlohmann::json(v->number(Bound::closed(0, 1)));
    }
  }
  o.finish();
  return out;
}

nlohmann::json parse_forecast(const JsonReader& r) {
  if (r.json().is_null()) return nullptr;
  ObjectReader o = r.object();
  nlohmann::json out = nlohmann::json::object();
  out["horizon_s"] = o.number("horizon_s", Bound::open_closed(0, 3600));
  const Bound energy = Bound::closed(-1e9, 1e9);
  out["energy_j"] = o.number("energy_j", energy);
  pair(o, out, "low_j", "high_j", energy, energy);
  if (out.contains("low_j") && out["low_j"].get<double>() > out["high_j"].get<double>()) {
    throw_invalid(o.field_path("low_j"), "the band's low_j must be <= high_j");
  }
  o.finish();
  return out;
}

nlohmann::json parse_belief(const JsonReader& r) {
  if (r.json().is_null()) return nullptr;
  ObjectReader o = r.object();
  nlohmann::json out = nlohmann::json::object();
  const Bound energy = Bound::closed(0, 1e12);
  for (const char* key : {"remaining_j", "low_j", "high_j", "home_j", "usable_j", "usable_std_j"}) {
    out[key] = o.number(key, energy);
  }
  if (out["low_j"].get<double>() > out["high_j"].get<double>()) {
    throw_invalid(o.field_path("low_j"), "the band's low_j must be <= high_j");
  }
  for (const char* key : {"p_home", "p_fit", "soc"}) out[key] = o.number(key, Bound::closed(0, 1));
  out["ess"] = o.number("ess", Bound::closed(0, 1e6));
  out["scale"] = o.number("scale", Bound::open_closed(0, 100));
  o.finish();
  return out;
}

nlohmann::json parse_events(const JsonReader& r) {
  const std::size_t n = r.array_size();
  if (n > kMaxEventsPerSample) {
    throw Error(ErrorCode::kTooLarge,
                "at most " + std::to_string(kMaxEventsPerSample) + " events per sample", r.path());
  }
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const JsonReader e = r.element(i);
    ObjectReader o = e.object();
    bounded_string(o.required("kind"), 64);
    for (const char* reserved : {"vehicle", "t"}) {
      if (o.has(reserved)) {
        throw_invalid(o.field_path(reserved),
                      "reserved: the server adds the vehicle and the sample's t");
      }
    }
    if (e.json().dump(-1, ' ', false, nlohmann::json::error_handler_t::replace).size() >
        kMaxEventBytes) {
      throw Error(ErrorCode::kTooLarge,
                  "an event is at most " + std::to_string(kMaxEventBytes) + " bytes of JSON",
                  e.path());
    }
    out.push_back(e.json());  // free fields kept as sent
  }
  return out;
}

TelemetryRecord parse_sample(const JsonReader& r) {
  ObjectReader o = r.object();
  TelemetryRecord s;
  nlohmann::json& j = s.json;
  s.t = o.number("t", Bound::closed_open(0, 1e11));
  j["t"] = s.t;
  pair(o, j, "lat", "lon", Bound::closed(-90, 90), Bound::closed(-180, 180));
  pair(o, j, "x", "y", Bound::closed(-1e6, 1e6), Bound::closed(-1e6, 1e6));
  if (o.has("psi_rad")) {
    throw_invalid(o.field_path("psi_rad"),
                  "not accepted: send heading_deg (compass degrees, clockwise from north)");
  }
  optional_number(o, j, "heading_deg", Bound::closed(0, 360));
  optional_number(o, j, "speed_mps", Bound::closed(0, 100));
  optional_number(o, j, "power_w", Bound::closed(-1e6, 1e6));
  optional_number(o, j, "energy_j", Bound::non_negative());
  optional_number(o, j, "voltage_v", Bound::closed(0, 1000));
  if (auto v = o.optional("forecast")) j["forecast"] = parse_forecast(*v);
  if (auto v = o.optional("survival")) j["survival"] = parse_survival(*v);
  if (auto v = o.optional("belief")) j["belief"] = parse_belief(*v);
  if (auto v = o.optional("mode")) j["mode"] = bounded_string(*v, 64);
  if (auto v = o.optional("task")) {
    j["task"] = v->json().is_null() ? nlohmann::json() : nlohmann::json(bounded_string(*v, 128));
  }
  s.events = nlohmann::json::array();
  if (auto v = o.optional("events")) {
    s.events = parse_events(*v);
    if (!s.events.empty()) j["events"] = s.events;
  }
  o.finish();
  return s;
}

}  // namespace

std::vector<TelemetryRecord> parse_telemetry_batch(const nlohmann::json& body) {
  const JsonReader root(body, "");
  ObjectReader top = root.object();
  const JsonReader samples = top.required("samples");
  const std::size_t n = samples.array_size();
  // Size first: an oversized batch costs no validation work.
  if (n > kMaxTelemetryBatch) {
    throw Error(ErrorCode::kTooLarge,
                std::to_string(n) + " samples: at most " + std::to_string(kMaxTelemetryBatch) +
                    " per batch; split the batch",
                "/samples");
  }
  top.finish();
  std::vector<TelemetryRecord> out;
  out.reserve(n);
  std::size_t events = 0;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(parse_sample(samples.element(i)));
    events += out.back().events.size();
    if (events > kMaxEventsPerBatch) {
      throw Error(ErrorCode::kTooLarge,
                  "at most " + std::to_string(kMaxEventsPerBatch) + " events per batch",
                  "/samples/" + std::to_string(i) + "/events");
    }
  }
  return out;
}

nlohmann::json to_json(const TelemetrySample& s) {
  const auto survival = [](double p) {
    return std::isfinite(p) ? nlohmann::json(p) : nlohmann::json(nullptr);
  };
  nlohmann::json j = {{"t", s.t}, {"energy_j", s.energy_j}, {"power_w", s.power_w}};
  if (!s.mode.empty()) j["mode"] = s.mode;
  if (s.pose) {
    j["x"] = s.pose->x;
    j["y"] = s.pose->y;
    j["lat"] = s.pose->lat;
    j["lon"] = s.pose->lon;
    j["heading_deg"] = s.pose->heading_deg;
    j["speed_mps"] = s.pose->speed_mps;
  }
  j["task"] = s.task.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.task);
  j["survival"] = {
      {"b", survival(s.survival_b)}, {"p", survival(s.survival_p)}, {"t", survival(s.survival_t)}};
  if (std::isfinite(s.voltage_v)) j["voltage_v"] = s.voltage_v;
  if (s.forecast) {
    nlohmann::json& f = j["forecast"];
    f = {{"horizon_s", s.forecast->horizon_s}, {"energy_j", s.forecast->energy_j}};
    if (s.forecast->low_j && s.forecast->high_j) {
      f["low_j"] = *s.forecast->low_j;
      f["high_j"] = *s.forecast->high_j;
    }
  }
  if (s.belief) {
    const TelemetrySample::Belief& b = *s.belief;
    j["belief"] = {{"remaining_j", b.remaining_j},
                   {"low_j", b.low_j},
                   {"high_j", b.high_j},
                   {"home_j", b.home_j},
                   {"p_home", b.p_home},
                   {"p_fit", b.p_fit},
                   {"ess", b.ess},
                   {"scale", b.scale},
                   {"usable_j", b.usable_j},
                   {"usable_std_j", b.usable_std_j},
                   {"soc", b.soc}};
  }
  if (!s.events.empty()) j["events"] = s.events;
  return j;
}

}  // namespace waverley::protocol
