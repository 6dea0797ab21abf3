// The one error shape for bad input, unknown ids and wrong methods; the server keeps serving.
#include "raw_http.hpp"
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <vector>

namespace waverley::server::testing {
namespace {

void expect_error(const httplib::Result& r, int status, const std::string& code,
                  const std::string& field = {}) {
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, status) << r->body;
  const auto j = body_json(r);
  ASSERT_TRUE(j.contains("error")) << r->body;
  EXPECT_EQ(j["error"]["code"], code) << r->body;
  EXPECT_TRUE(j["error"]["message"].is_string());
  if (!field.empty()) {
    EXPECT_EQ(j["error"]["field"], field) << r->body;
  }
}

class ServerErrors : public ::testing::Test {
 protected:
  TempDb db_;
  TestServer server_{db_.path()};
};

TEST_F(ServerErrors, VesselFilesAreNotReadFromDisk) {
  auto m = medium_mission();
  m["vehicles"][0]["vessel"] = "/etc/passwd";
  auto r = server_.client().Post("/v1/missions", m.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 404) << r->body;
}

TEST_F(ServerErrors, UnknownIdIsNotFound) {
  expect_error(server_.client().Get("/v1/missions/nope"), 404, "not_found");
  expect_error(server_.client().Get("/v1/missions/nope/plan"), 404, "not_found");
  expect_error(server_.client().Get("/v1/nothing-here"), 404, "not_found");
}

TEST_F(ServerErrors, WrongMethodIsNotAllowed) {
  auto r = server_.client().Delete("/v1/missions/nope");
  expect_error(r, 405, "method_not_allowed");
  EXPECT_EQ(r->get_header_value("Allow"), "GET");
  r = server_.client().Delete("/v1/missions");
  expect_error(r, 405, "method_not_allowed");
  EXPECT_EQ(r->get_header_value("Allow"), "GET, POST");
  expect_error(server_.client().Post("/healthz", "", "application/json"), 405,
               "method_not_allowed");
}

TEST_F(ServerErrors, BadWaitParameter) {
  expect_error(server_.client().Get("/v1/missions/nope?wait=soon"), 400, "invalid_field", "?wait");
}

// Issue 4's bad-input table: each row gets its 4xx with the one error shape (and the field when
// one is to blame), and the server answers the next request normally.
struct BadInput {
  std::string name;
  std::string body;
  int status;
  std::string code;
  std::string field;  // empty: not checked
};

std::string with(const std::function<void(nlohmann::json&)>& edit) {
  auto m = medium_mission();
  edit(m);
  return m.dump();
}

std::string replaced(std::string text, const std::string& what, const std::string& by) {
  return text.replace(text.find(what), what.size(), by);
}

std::string chunk_of(const std::string& data) {
  char size[20];
  std::snprintf(size, sizeof size, "%zx\r\n", data.size());
  return size + data + "\r\n";
}

std::string many_tasks(std::size_t count) {
  // Native form, compact: 100,000 tasks are about 4 MB.
  std::string body =
      R"({"version": 1, "home": {"lat": -41.431, "lon": 147.188}, "vehicles": [{"id": "asv-1",)"
      R"( "vessel": "waverley-asv", "budget_j": 47200}], "tasks": [)";
  for (std::size_t i = 0; i < count; ++i) {
    body += (i ? "," : "") + std::string(R"({"id":"t)") + std::to_string(i) +
            R"(","x":1,"y":2,"reward":1})";
  }
  return body + "]}";
}

TEST(ServerBadInput, EachRowIsAClear4xxAndTheServerKeepsServing) {
  TempDb db;
  TestServer server(db.path(), true, 64, /*max_body_bytes=*/8u << 20);
  const std::vector<BadInput> table = {
      {"malformed JSON", R"({"version": 1,)", 400, "parse_error", ""},
      {"empty body", "", 400, "parse_error", ""},
      {"not an object", "[1, 2, 3]", 400, "invalid_field", ""},
      {"wrong type", with([](auto& m) { m["features"][1]["properties"]["reward"] = "high"; }), 400,
       "invalid_field", "/features/1/properties/reward"},
      {"NaN", R"({"version": 1, "vehicles": [{"budget_j": NaN}]})", 400, "parse_error", ""},
      {"Infinity", R"({"version": 1, "vehicles": [{"budget_j": Infinity}]})", 400, "parse_error",
       ""},
      {"number overflowing to infinity",
       replaced(with([](auto& m) { m["vehicles"][0]["budget_j"] = 1.5; }), "1.5", "1e999"), 400,
       "parse_error", ""},
      {"negative budget", with([](auto& m) { m["vehicles"][0]["budget_j"] = -5; }), 400,
       "invalid_field", "/vehicles/0/budget_j"},
      {"zero budget", with([](auto& m) { m["vehicles"][0]["budget_j"] = 0; }), 400, "invalid_field",
       "/vehicles/0/budget_j"},
      {"negative reward", with([](auto& m) { m["features"][1]["properties"]["reward"] = -1; }), 400,
       "invalid_field", "/features/1/properties/reward"},
      {"duplicate task id", with([](auto& m) {
         m["features"][2]["properties"]["id"] = m["features"][1]["properties"]["id"];
       }),
       400, "invalid_field", "/features/2/properties/id"},
      {"repeated key", R"({"version": 1, "version": 1})", 400, "parse_error", "/version"},
      {"unknown vessel", with([](auto& m) { m["vehicles"][0]["vessel"] = "no-such-boat"; }), 404,
       "not_found", "/vehicles/0/vessel"},
      {"deep nesting", std::string(100000, '[') + std::string(100000, ']'), 400, "parse_error", ""},
      {"invalid UTF-8",
       replaced(with([](auto& m) { m["name"] = "NAME"; }), "NAME", "\xff\xfe\xfd\xfc"), 400,
       "parse_error", ""},
      {"10 MB body", std::string(10000000, ' '), 413, "too_large", ""},
      {"100,000 tasks", many_tasks(100000), 413, "too_large", "/tasks"},
      {"too many features", with([](auto& m) {
         for (int i = 0; i < 600; ++i) m["features"].push_back(m["features"][1]);
       }),
       413, "too_large", "/features"},
      {"too many vehicles", with([](auto& m) {
         for (int i = 0; i < 20; ++i) m["vehicles"].push_back(m["vehicles"][0]);
       }),
       413, "too_large", "/vehicles"},
  };
  for (const BadInput& row : table) {
    SCOPED_TRACE(row.name);
    expect_error(server.client().Post("/v1/missions", row.body, "application/json"), row.status,
                 row.code, row.field);
    auto next = server.client().Get("/healthz");
    ASSERT_TRUE(next);
    EXPECT_EQ(next->status, 200);
  }
  // Nothing bad was stored, and a good mission still goes through.
  auto good = server.client().Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(good);
  EXPECT_EQ(good->status, 201);
}

// The same table for what the HTTP layer refuses before any handler runs (issue 11): raw bytes,
// because httplib's client would not send most of them.
struct RawBadInput {
  std::string name;
  std::string bytes;
  bool half_close;  // the client shuts its sending side down after the bytes
  int status;
  std::string code;
};

std::string mission_head(const std::string& extra_headers) {
  return "POST /v1/missions HTTP/1.1\r\nHost: test\r\nAuthorization: Bearer " + kOperatorToken +
         "\r\n" + extra_headers + "\r\n";
}

std::string chunked_spaces(std::size_t mib) {
  std::string out;
  const std::string chunk(1u << 20, ' ');
  for (std::size_t i = 0; i < mib; ++i) out += "100000\r\n" + chunk + "\r\n";
  return out;
}

TEST(ServerBadInput, EachHttpLevelRowIsTheErrorShapeAndTheServerKeepsServing) {
  TempDb db;
  TestServer server(db.path());
  const std::string mission = medium_mission().dump();
  const std::string json = "Content-Type: application/json\r\n";
  const std::string length = "Content-Length: " + std::to_string(mission.size()) + "\r\n";
  std::string many_headers;
  for (int i = 0; i < 200; ++i) many_headers += "X-H" + std::to_string(i) + ": v\r\n";
  const std::vector<RawBadInput> table = {
      {"chunked body over the size limit",
       mission_head(json + "Transfer-Encoding: chunked\r\n") + chunked_spaces(5), false, 413,
       "too_large"},
      {"Content-Length over the size limit", mission_head(json + "Content-Length: 5000000\r\n"),
       false, 413, "too_large"},
      {"200 header lines", mission_head(many_headers), false, 431, "headers_too_large"},
      {"a 40 kB header", mission_head("X-Big: " + std::string(40000, 'x') + "\r\n"), false, 431,
       "headers_too_large"},
      {"a 9 kB path", "GET /v1/missions/" + std::string(9000, 'a') + " HTTP/1.1\r\n\r\n", false,
       414, "uri_too_long"},
      {"text/plain", mission_head("Content-Type: text/plain\r\n" + length) + mission, false, 415,
       "unsupported_media_type"},
      {"application/xml", mission_head("Content-Type: application/xml\r\n" + length) + mission,
       false, 415, "unsupported_media_type"},
      {"no Content-Type", mission_head(length) + mission, false, 415, "unsupported_media_type"},
      {"half-close mid-body", mission_head(json + length) + mission.substr(0, 100), true, 400,
       "parse_error"},
      {"both framings",
       mission_head(json + length + "Transfer-Encoding: chunked\r\n") + "0\r\n\r\n", false, 400,
       "parse_error"},
      {"a malformed chunk", mission_head(json + "Transfer-Encoding: chunked\r\n") + "zz\r\n", false,
       400, "parse_error"},
      {"HTTP/2 preface", "PRI * HTTP/2.0\r\n\r\nSM\r\n\r\n", false, 400, "parse_error"},
  };
  for (const RawBadInput& row : table) {
    SCOPED_TRACE(row.name);
    RawConnection c(server.port());
    ASSERT_TRUE(c.connected());
    c.send(row.bytes);
    if (row.half_close) c.shutdown_write();
    const std::string answer = c.read_answer();
    EXPECT_EQ(answer_status(answer), row.status) << answer.substr(0, 300);
    const auto body = nlohmann::json::parse(answer_body(answer), nullptr, false);
    ASSERT_TRUE(body.is_object()) << answer.substr(0, 300);
    EXPECT_EQ(body["error"]["code"], row.code);
    EXPECT_TRUE(body["error"]["message"].is_string());
    auto next = server.client().Get("/healthz");
    ASSERT_TRUE(next);
    EXPECT_EQ(next->status, 200);
  }
  // A good mission still goes through, chunked too.
  RawConnection c(server.port());
  c.send(mission_head(json + "Transfer-Encoding: chunked\r\n") + chunk_of(mission) + "0\r\n\r\n");
  EXPECT_EQ(answer_status(c.read_answer()), 201);
}

TEST_F(ServerErrors, OverLimitMissionIsTooLarge) {
  auto m = medium_mission();
  m["planner"]["samples"] = 1000000;  // valid for the protocol, over the server limit
  expect_error(server_.client().Post("/v1/missions", m.dump(), "application/json"), 413,
               "too_large", "/planner/samples");
}

TEST(ServerQueue, FullQueueIsServiceUnavailable) {
  TempDb db;
  TestServer server(db.path(), true, 0);  // a queue that holds nothing is always full
  auto full = server.client().Post("/v1/missions", medium_mission().dump(), "application/json");
  expect_error(full, 503, "queue_full");
  EXPECT_FALSE(full->get_header_value("Retry-After").empty());
  auto r = server.client().Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
}

}  // namespace
}  // namespace waverley::server::testing
