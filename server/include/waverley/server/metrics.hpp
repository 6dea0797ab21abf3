// Server metrics in the Prometheus text exposition format 0.0.4 (GET /metrics): requests by
// method, route and status, request latency histograms by route, planning jobs queued/running,
// replan latency and process uptime. Recording is thread-safe and cheap: one mutex, a lookup
// without allocation once a (method, route, status) has been seen, no formatting.
#pragma once

#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <tuple>

namespace waverley::server {

class Metrics {
 public:
  // Upper bounds (seconds) of the latency histogram buckets, 1 ms to 60 s; +Inf is implicit.
  static constexpr std::array<double, 15> kBuckets = {
      0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 60.0};

  Metrics();

  // `route` is the route's pattern (e.g. /v1/missions/{id}), never the raw path, so that ids
  // do not explode the label set; "unmatched" for requests no route served. Methods other than
  // the standard HTTP ones are counted as "other" for the same reason.
  void record_request(const std::string& method, const std::string& route, int status,
                      double seconds);
  void record_replan(double seconds);
  std::string prometheus_text(std::size_t jobs_queued, std::size_t jobs_running) const;

  struct Histogram {
    std::array<std::uint64_t, kBuckets.size() + 1> counts{};  // per bucket (not cumulative)
    double sum = 0.0;
    std::uint64_t count = 0;
    void observe(double seconds);
  };

 private:
  // (method, route, status); std::less<> lets a lookup use string_views, without allocating.
  using RequestKey = std::tuple<std::string, std::string, int>;
  struct KeyLess {
    using is_transparent = void;
    template <class A, class B>
    bool operator()(const A& a, const B& b) const {
      return std::tuple<std::string_view, std::string_view, int>(a) <
             std::tuple<std::string_view, std::string_view, int>(b);
    }
  };

  mutable std::mutex mutex_;
  std::map<RequestKey, std::uint64_t, KeyLess> requests_;
  std::map<std::string, Histogram, std::less<>> durations_;  // by route
  Histogram replans_;
  std::chrono::steady_clock::time_point start_;
  double start_unix_s_ = 0.0;
};

}  // namespace waverley::server
