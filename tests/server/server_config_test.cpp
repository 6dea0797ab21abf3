// ServerConfig::validate: each bad field is refused naming its waverley-server option, and a
// Server is never built from a bad configuration.
#include "test_server.hpp"

#include "waverley/protocol/error.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <utility>
#include <vector>

namespace waverley::server::testing {
namespace {

// The field the validity check names for `config`, or "" when it passes.
std::string refused_field(const ServerConfig& config) {
  try {
    config.validate();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField);
    return e.field();
  }
  return "";
}

TEST(ServerConfigCheck, TheDefaultsAndTheTestConfigurationsPass) {
  EXPECT_EQ(refused_field(ServerConfig{}), "");
  TempDb db;
  EXPECT_EQ(refused_field(quiet_config(db.path())), "");
  ServerConfig any_origin;
  any_origin.cors_origin = "*";
  EXPECT_EQ(refused_field(any_origin), "");
  ServerConfig with_port;
  with_port.cors_origin = "http://localhost:5173";
  EXPECT_EQ(refused_field(with_port), "");
}

TEST(ServerConfigCheck, EachBadFieldIsNamedByItsOption) {
  const std::vector<std::pair<std::function<void(ServerConfig&)>, std::string>> cases = {
      {[](ServerConfig& c) { c.host.clear(); }, "--host"},
      {[](ServerConfig& c) { c.port = 70000; }, "--port"},
      {[](ServerConfig& c) { c.port = -1; }, "--port"},
      {[](ServerConfig& c) { c.db.clear(); }, "--db"},
      {[](ServerConfig& c) { c.http_threads = 0; }, "--threads"},
      {[](ServerConfig& c) { c.replan_threads = 0; }, "--replan-threads"},
      {[](ServerConfig& c) { c.http.head_timeout = std::chrono::milliseconds(0); },
       "--head-timeout"},
      {[](ServerConfig& c) { c.http.body_budget_bytes = 1; }, "--body-budget-mb"},
      {[](ServerConfig& c) { c.http.max_connections_per_client = 0; },
       "--max-connections-per-client"},
      {[](ServerConfig& c) { c.job_workers = 0; }, "--job-workers"},
      {[](ServerConfig& c) { c.http.max_body_bytes = 0; }, "--max-body-mb"},
      {[](ServerConfig& c) { c.limits.max_tasks = 0; }, "--max-tasks"},
      {[](ServerConfig& c) { c.limits.max_vehicles = 0; }, "--max-vehicles"},
      {[](ServerConfig& c) { c.limits.max_samples = 0; }, "--max-samples"},
      {[](ServerConfig& c) { c.limits.max_scenarios = -1; }, "--max-scenarios"},
      {[](ServerConfig& c) { c.limits.max_time_limit_s = 0.0; }, "--max-time-limit"},
      {[](ServerConfig& c) { c.tls_key = "key.pem"; }, "--tls-cert"},
      {[](ServerConfig& c) { c.tls_cert = "cert.pem"; }, "--tls-key"},
      {[](ServerConfig& c) { c.cors_origin = "ops.example.org"; }, "--cors-origin"},
      {[](ServerConfig& c) { c.cors_origin = "https://ops.example.org/page"; }, "--cors-origin"},
      {[](ServerConfig& c) { c.cors_origin = "https://a\r\nX-Evil: 1"; }, "--cors-origin"},
  };
  for (const auto& [spoil, field] : cases) {
    ServerConfig c;
    spoil(c);
    EXPECT_EQ(refused_field(c), field);
  }
}

TEST(ServerConfigCheck, TheServerRefusesABadConfigurationBeforeOpeningAnything) {
  TempDb db;
  ServerConfig c = quiet_config(db.path());
  c.http_threads = 0;
  EXPECT_THROW(Server{std::move(c)}, Error);
  EXPECT_FALSE(std::filesystem::exists(db.path()));  // the store was never opened
}

}  // namespace
}  // namespace waverley::server::testing
