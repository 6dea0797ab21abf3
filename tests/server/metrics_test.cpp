// GET /metrics: the Prometheus text format, parsed line by line, after known requests.
#include "waverley/server/metrics.hpp"
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

namespace waverley::server::testing {
namespace {

struct Sample {
  std::string name;
  std::map<std::string, std::string> labels;
  double value = 0.0;
};

struct Exposition {
  std::map<std::string, std::string> types;  // family -> counter|gauge|histogram
  std::set<std::string> helps;
  std::vector<Sample> samples;
};

// Parses the text exposition format 0.0.4; every malformed line is a test failure.
Exposition parse(const std::string& text) {
  static const std::regex help(R"(^# HELP ([a-zA-Z_:][a-zA-Z0-9_:]*) .+$)");
  static const std::regex type(R"(^# TYPE ([a-zA-Z_:][a-zA-Z0-9_:]*) (counter|gauge|histogram)$)");
  static const std::regex sample(
      R"(^([a-zA-Z_:][a-zA-Z0-9_:]*)(\{(.*)\})? ([-+0-9.eE]+|\+Inf|NaN)$)");
  static const std::regex label(R"re(([a-zA-Z_][a-zA-Z0-9_]*)="((?:[^"\\]|\\.)*)"(,|$))re");
  Exposition e;
  std::istringstream in(text);
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    std::smatch m;
    if (std::regex_match(line, m, help)) {
      e.helps.insert(m[1]);
    } else if (std::regex_match(line, m, type)) {
      EXPECT_TRUE(e.helps.count(m[1])) << "TYPE before HELP for " << m[1];
      EXPECT_FALSE(e.types.count(m[1])) << "second TYPE for " << m[1];
      e.types[m[1]] = m[2];
    } else if (std::regex_match(line, m, sample)) {
      Sample s;
      s.name = m[1];
      const std::string labels = m[3];
      std::string rest = labels;
      std::smatch l;
      while (!rest.empty() && std::regex_search(rest, l, label) && l.position() == 0) {
        s.labels[l[1]] = l[2];
        rest = l.suffix();
      }
      EXPECT_TRUE(rest.empty()) << "line " << n << ": bad labels: " << line;
      s.value = m[4] == "+Inf" ? std::numeric_limits<double>::infinity() : std::stod(m[4]);
      // The family's TYPE comes first; histogram samples carry a suffix.
      std::string family = s.name;
      for (const char* suffix : {"_bucket", "_sum", "_count"}) {
        const std::string sf = suffix;
        if (!e.types.count(family) && family.size() > sf.size() &&
            family.compare(family.size() - sf.size(), sf.size(), sf) == 0) {
          family = family.substr(0, family.size() - sf.size());
        }
      }
      EXPECT_TRUE(e.types.count(family)) << "line " << n << ": sample before TYPE: " << line;
      e.samples.push_back(std::move(s));
    } else {
      ADD_FAILURE() << "line " << n << " is not exposition format: '" << line << "'";
    }
  }
  return e;
}

double value_of(const Exposition& e, const std::string& name,
                const std::map<std::string, std::string>& labels) {
  for (const auto& s : e.samples) {
    if (s.name == name && s.labels == labels) return s.value;
  }
  return -1.0;
}

// Histogram buckets of one label set are cumulative, end with +Inf, and +Inf equals _count.
void expect_histogram(const Exposition& e, const std::string& name,
                      const std::map<std::string, std::string>& labels) {
  std::vector<std::pair<double, double>> buckets;  // (le, count)
  for (const auto& s : e.samples) {
    if (s.name != name + "_bucket") continue;
    auto l = s.labels;
    const std::string le = l["le"];
    l.erase("le");
    if (l != labels) continue;
    buckets.push_back(
        {le == "+Inf" ? std::numeric_limits<double>::infinity() : std::stod(le), s.value});
  }
  ASSERT_FALSE(buckets.empty()) << name;
  for (std::size_t k = 1; k < buckets.size(); ++k) {
    EXPECT_LT(buckets[k - 1].first, buckets[k].first) << name << ": le not increasing";
    EXPECT_LE(buckets[k - 1].second, buckets[k].second) << name << ": not cumulative";
  }
  EXPECT_EQ(buckets.back().first, std::numeric_limits<double>::infinity());
  EXPECT_EQ(buckets.back().second, value_of(e, name + "_count", labels)) << name;
  EXPECT_GE(value_of(e, name + "_sum", labels), 0.0) << name;
}

TEST(ServerMetrics, CountsRequestsByRoutePatternInPrometheusFormat) {
  TempDb db;
  TestServer server(db.path());
  auto cli = server.client();
  for (int i = 0; i < 3; ++i) ASSERT_EQ(cli.Get("/healthz")->status, 200);
  const std::string raw_id = "0123456789abcdef-not-a-mission";
  for (int i = 0; i < 2; ++i) ASSERT_EQ(cli.Get("/v1/missions/" + raw_id)->status, 404);
  ASSERT_EQ(cli.Post("/v1/missions", "{not json", "application/json")->status, 400);
  ASSERT_EQ(cli.Get("/no/such/endpoint")->status, 404);
  // Recorded by the logger after the response went out: wait for the last one.
  ASSERT_TRUE(server.wait_for_log("GET /no/such/endpoint 404")) << server.log();

  auto r = cli.Get("/metrics");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type").rfind("text/plain; version=0.0.4", 0), 0u)
      << r->get_header_value("Content-Type");
  const Exposition e = parse(r->body);

  EXPECT_EQ(e.types.at("waverley_http_requests_total"), "counter");
  EXPECT_EQ(e.types.at("waverley_http_request_duration_seconds"), "histogram");
  EXPECT_EQ(e.types.at("waverley_replan_duration_seconds"), "histogram");
  EXPECT_EQ(e.types.at("waverley_jobs_queued"), "gauge");
  EXPECT_EQ(e.types.at("waverley_jobs_running"), "gauge");
  EXPECT_EQ(e.types.at("waverley_process_uptime_seconds"), "gauge");

  const std::string total = "waverley_http_requests_total";
  EXPECT_EQ(value_of(e, total, {{"method", "GET"}, {"route", "/healthz"}, {"status", "200"}}), 3);
  EXPECT_EQ(
      value_of(e, total, {{"method", "GET"}, {"route", "/v1/missions/{id}"}, {"status", "404"}}),
      2);
  EXPECT_EQ(value_of(e, total, {{"method", "POST"}, {"route", "/v1/missions"}, {"status", "400"}}),
            1);
  EXPECT_EQ(value_of(e, total, {{"method", "GET"}, {"route", "unmatched"}, {"status", "404"}}), 1);
  // Patterns, never raw paths.
  EXPECT_EQ(r->body.find(raw_id), std::string::npos);
  EXPECT_EQ(r->body.find("/no/such/endpoint"), std::string::npos);

  expect_histogram(e, "waverley_http_request_duration_seconds", {{"route", "/healthz"}});
  expect_histogram(e, "waverley_http_request_duration_seconds", {{"route", "/v1/missions/{id}"}});
  EXPECT_EQ(value_of(e, "waverley_http_request_duration_seconds_count", {{"route", "/healthz"}}),
            3);
  expect_histogram(e, "waverley_replan_duration_seconds", {});
  EXPECT_EQ(value_of(e, "waverley_jobs_queued", {}), 0);
  EXPECT_EQ(value_of(e, "waverley_jobs_running", {}), 0);
  EXPECT_GE(value_of(e, "waverley_process_uptime_seconds", {}), 0.0);

  // The scrape itself shows up in the next one.
  ASSERT_TRUE(server.wait_for_log("GET /metrics 200"));
  const Exposition again = parse(cli.Get("/metrics")->body);
  EXPECT_EQ(value_of(again, total, {{"method", "GET"}, {"route", "/metrics"}, {"status", "200"}}),
            1);
}

TEST(ServerMetrics, NeedsTheOperatorToken) {
  TempDb db;
  TestServer server(db.path());
  auto none = server.client("").Get("/metrics");
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 401);
  auto vehicle = server.client(kVehicleToken).Get("/metrics");
  ASSERT_TRUE(vehicle);
  EXPECT_EQ(vehicle->status, 403);
}

TEST(ServerMetrics, HistogramBucketsAreInclusiveUpperBounds) {
  Metrics m;
  m.record_request("GET", "/x", 200, 0.001);   // le="0.001"
  m.record_request("GET", "/x", 200, 0.0011);  // le="0.0025"
  m.record_request("GET", "/x", 200, 1000.0);  // +Inf only
  m.record_request("BREW", "/x", 200, 0.0);    // unknown methods are "other"
  m.record_replan(0.2);
  const Exposition e = parse(m.prometheus_text(2, 1));
  const std::string h = "waverley_http_request_duration_seconds_bucket";
  EXPECT_EQ(value_of(e, h, {{"route", "/x"}, {"le", "0.001"}}), 2);
  EXPECT_EQ(value_of(e, h, {{"route", "/x"}, {"le", "0.0025"}}), 3);
  EXPECT_EQ(value_of(e, h, {{"route", "/x"}, {"le", "60"}}), 3);
  EXPECT_EQ(value_of(e, h, {{"route", "/x"}, {"le", "+Inf"}}), 4);
  EXPECT_EQ(value_of(e, "waverley_http_requests_total",
                     {{"method", "other"}, {"route", "/x"}, {"status", "200"}}),
            1);
  EXPECT_EQ(value_of(e, "waverley_replan_duration_seconds_bucket", {{"le", "0.25"}}), 1);
  EXPECT_EQ(value_of(e, "waverley_replan_duration_seconds_bucket", {{"le", "0.1"}}), 0);
  EXPECT_EQ(value_of(e, "waverley_jobs_queued", {}), 2);
  EXPECT_EQ(value_of(e, "waverley_jobs_running", {}), 1);
}

}  // namespace
}  // namespace waverley::server::testing
