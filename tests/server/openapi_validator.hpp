// Every answer the server tests receive is checked against the served /openapi.json with a real
// JSON Schema validator (valijson), so the document cannot drift from what the handlers send.
// TestServer::client() (test_server.hpp) installs check_answer() as the client's logger, which
// httplib calls after each response: the test that got a mismatching answer fails, naming the
// method, path, status, content type and the validator's error.
#pragma once

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include <memory>
#include <string>

namespace waverley::server::testing {

class OpenApiValidator {
 public:
  // The one validator of the test binary. Every test server serves the same document, so the
  // first one asked (load) provides it.
  static OpenApiValidator& instance();

  // Fetches GET /openapi.json from the server on `port` unless a document is already loaded.
  // Test servers call it right after they start (before any test could drain them).
  void load(int port);

  // Empty when the answer matches the document; else what does not. `path` may carry a query.
  std::string check(const std::string& method, const std::string& path, int status,
                    const std::string& content_type, const std::string& body);

 private:
  OpenApiValidator();
  ~OpenApiValidator();
  struct Impl;  // tests/support/openapi_validator.cpp
  std::unique_ptr<Impl> impl_;
};

// httplib's client logger: fails the running test when an answer does not match the document.
inline void check_answer(const httplib::Request& req, const httplib::Response& res) {
  const std::string problem = OpenApiValidator::instance().check(
      req.method, req.path, res.status, res.get_header_value("Content-Type"), res.body);
  if (!problem.empty()) ADD_FAILURE() << "OpenAPI mismatch: " << problem;
}

// Routes every answer `cli` (a client of the server on `port`) receives through the validator.
inline void validate_answers(httplib::Client& cli, int port) {
  OpenApiValidator::instance().load(port);
  cli.set_logger(check_answer);
}

}  // namespace waverley::server::testing
