#include "waverley/server/metrics.hpp"

#include <charconv>
#include <limits>
#include <system_error>

namespace waverley::server {
namespace {

// Bounded label set: a client cannot invent methods to grow the map.
std::string_view method_label(std::string_view method) {
  for (std::string_view m : {"GET", "POST", "PUT", "PATCH", "DELETE", "HEAD", "OPTIONS"}) {
    if (method == m) return m;
  }
  return "other";
}

// Shortest round-trip text, independent of the locale; +Inf/-Inf/NaN as Prometheus spells them.
void append_number(std::string& out, double x) {
  if (x != x) {
    out += "NaN";
    return;
  }
  if (x == std::numeric_limits<double>::infinity()) {
    out += "+Inf";
    return;
  }
  if (x == -std::numeric_limits<double>::infinity()) {
    out += "-Inf";
    return;
  }
  char buffer[64];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, r.ec == std::errc() ? r.ptr : buffer);
}

void append_number(std::string& out, std::uint64_t x) { out += std::to_string(x); }

// Label values escape backslash, double quote and newline (exposition format 0.0.4).
void append_label(std::string& out, std::string_view name, std::string_view value) {
  out += name;
  out += "=\"";
  for (char c : value) {
    switch (c) {
      case '\\':
        out += "\\\\";
        break;
      case '"':
        out += "\\\"";
        break;
      case '\n':
        out += "\\n";
        break;
      default:
        out += c;
    }
  }
  out += '"';
}

void append_header(std::string& out, std::string_view name, std::string_view type,
                   std::string_view help) {
  out += "# HELP ";
  out += name;
  out += ' ';
  out += help;
  out += "\n# TYPE ";
  out += name;
  out += ' ';
  out += type;
  out += '\n';
}

// `labels` is empty or `name="value"` pairs without braces, e.g. route="/healthz".
void append_histogram(std::string& out, std::string_view name, const std::string& labels,
                      const Metrics::Histogram& h) {
  const std::string prefix = labels.empty() ? "" : labels + ",";
  std::uint64_t cumulative = 0;
  for (std::size_t b = 0; b <= Metrics::kBuckets.size(); ++b) {
    cumulative += h.counts[b];
    out += name;
    out += "_bucket{";
    out += prefix;
    out += "le=\"";
    if (b < Metrics::kBuckets.size()) {
      append_number(out, Metrics::kBuckets[b]);
    } else {
      out += "+Inf";
    }
    out += "\"} ";
    append_number(out, cumulative);
    out += '\n';
  }
  const std::string braces = labels.empty() ? "" : "{" + labels + "}";
  const auto total = [&](std::string_view suffix, auto value) {
    out += name;
    out += suffix;
    out += braces;
    out += ' ';
    append_number(out, value);
    out += '\n';
  };
  total("_sum", h.sum);
  total("_count", h.count);
}

void append_gauge(std::string& out, std::string_view name, std::string_view help, double value) {
  append_header(out, name, "gauge", help);
  out += name;
  out += ' ';
  append_number(out, value);
  out += '\n';
}

}  // namespace

void Metrics::Histogram::observe(double seconds) {
  std::size_t b = 0;
  while (b < kBuckets.size() && seconds > kBuckets[b]) ++b;  // le: upper bound inclusive
  ++counts[b];
  sum += seconds;
  ++count;
}

Metrics::Metrics()
    : start_(std::chrono::steady_clock::now()),
      start_unix_s_(
          std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch())
              .count()) {}

void Metrics::record_request(const std::string& method, const std::string& route, int status,
                             double seconds) {
  const std::string_view m = method_label(method);
  std::lock_guard lock(mutex_);
  const auto key = std::tuple<std::string_view, std::string_view, int>(m, route, status);
  if (auto it = requests_.find(key); it != requests_.end()) {
    ++it->second;
  } else {
    requests_.emplace(RequestKey(std::string(m), route, status), 1);
  }
  auto h = durations_.find(std::string_view(route));
  if (h == durations_.end()) h = durations_.emplace(route, Histogram{}).first;
  h->second.observe(seconds);
}

void Metrics::record_replan(double seconds) {
  std::lock_guard lock(mutex_);
  replans_.observe(seconds);
}

std::string Metrics::prometheus_text(std::size_t jobs_queued, std::size_t jobs_running) const {
  std::string out;
  out.reserve(8192);
  {
    std::lock_guard lock(mutex_);
    append_header(out, "waverley_http_requests_total", "counter",
                  "HTTP requests served, by method, route pattern and status.");
    for (const auto& [key, count] : requests_) {
      out += "waverley_http_requests_total{";
      append_label(out, "method", std::get<0>(key));
      out += ',';
      append_label(out, "route", std::get<1>(key));
      out += ',';
      append_label(out, "status", std::to_string(std::get<2>(key)));
      out += "} ";
      append_number(out, count);
      out += '\n';
    }
    append_header(out, "waverley_http_request_duration_seconds", "histogram",
                  "HTTP request latency from routing to the response, by route pattern.");
    for (const auto& [route, h] : durations_) {
      std::string label;
      append_label(label, "route", route);
      append_histogram(out, "waverley_http_request_duration_seconds", label, h);
    }
    append_header(out, "waverley_replan_duration_seconds", "histogram",
                  "Time to answer a replan request with a new plan version.");
    append_histogram(out, "waverley_replan_duration_seconds", "", replans_);
  }
  append_gauge(out, "waverley_jobs_queued", "Planning jobs waiting for a worker.",
               static_cast<double>(jobs_queued));
  append_gauge(out, "waverley_jobs_running", "Planning jobs being run.",
               static_cast<double>(jobs_running));
  append_gauge(out, "waverley_process_uptime_seconds", "Seconds since the server started.",
               std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count());
  append_gauge(out, "process_start_time_seconds",
               "Start time of the process since the Unix epoch, in seconds.", start_unix_s_);
  return out;
}

}  // namespace waverley::server
