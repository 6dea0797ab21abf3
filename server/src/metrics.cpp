#include "waverley/server/metrics.hpp"

namespace waverley::server {

// Placeholder until the metrics work lands: records nothing.
void Metrics::record_request(const std::string&, const std::string&, int, double) {}
void Metrics::record_replan(double) {}
std::string Metrics::prometheus_text(std::size_t, std::size_t) const { return {}; }

}  // namespace waverley::server
