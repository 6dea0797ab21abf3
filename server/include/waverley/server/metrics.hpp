// Server metrics in the Prometheus text exposition format (GET /metrics): requests by route
// and status, request latency histograms, planning jobs queued/running and replan latency.
#pragma once

#include <cstddef>
#include <string>

namespace waverley::server {

class Metrics {
 public:
  // `route` is the route's pattern (e.g. /v1/missions/{id}), never the raw path, so that ids
  // do not explode the label set; "unmatched" for requests no route served.
  void record_request(const std::string& method, const std::string& route, int status,
                      double seconds);
  void record_replan(double seconds);
  std::string prometheus_text(std::size_t jobs_queued, std::size_t jobs_running) const;
};

}  // namespace waverley::server
