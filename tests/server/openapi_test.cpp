// GET /openapi.json: served without a token, OpenAPI 3.1, and its operations are exactly the
// routes the server serves (Server::routes()), in both directions.
#include "test_server.hpp"
#include "waverley/protocol/events.hpp"
#include "waverley/protocol/telemetry.hpp"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <regex>
#include <set>
#include <vector>

namespace waverley::server::testing {
namespace {

using nlohmann::json;

const std::set<std::string> kMethods = {"get", "post", "put", "patch", "delete"};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

json fetch_document(const TestServer& server) {
  auto r = server.client("").Get("/openapi.json");  // no token
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body;
  return json::parse(r->body);
}

std::set<std::string> served_routes(const std::string& db) {
  Server s(quiet_config(db));
  std::set<std::string> out;
  for (const auto& r : s.routes()) out.insert(lower(r.method) + " " + r.path);
  return out;
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const auto& x : s) out += "\n  " + x;
  return out;
}

TEST(ServerOpenApi, DocumentsExactlyTheServedRoutes) {
  TempDb db;
  const std::set<std::string> served = served_routes(db.path());
  TestServer server(db.path());
  const json doc = fetch_document(server);
  std::set<std::string> documented;
  for (const auto& [path, item] : doc["paths"].items()) {
    for (const auto& [method, op] : item.items()) {
      if (kMethods.count(method)) documented.insert(method + " " + path);
    }
  }
  std::set<std::string> undocumented, not_served;
  for (const auto& r : served) {
    if (!documented.count(r)) undocumented.insert(r);
  }
  for (const auto& d : documented) {
    if (!served.count(d)) not_served.insert(d);
  }
  EXPECT_TRUE(undocumented.empty())
      << "served by the server but missing from /openapi.json (server/openapi.json):"
      << join(undocumented);
  EXPECT_TRUE(not_served.empty()) << "in /openapi.json but not served (Server::routes()):"
                                  << join(not_served);
}

// Every $ref in the document points at something in it.
void check_refs(const json& doc, const json& node, const std::string& where) {
  if (node.is_object()) {
    if (node.contains("$ref")) {
      const std::string ref = node["$ref"];
      ASSERT_EQ(ref.rfind("#/", 0), 0u) << where;
      EXPECT_NO_THROW((void)doc.at(json::json_pointer(ref.substr(1)))) << where << ": " << ref;
    }
    for (const auto& [k, v] : node.items()) check_refs(doc, v, where + "/" + k);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_refs(doc, node[i], where + "/" + std::to_string(i));
    }
  }
}

TEST(ServerOpenApi, IsAUsableOpenApi31Document) {
  TempDb db;
  TestServer server(db.path());
  const json doc = fetch_document(server);
  EXPECT_EQ(doc["openapi"], "3.1.0");
  EXPECT_TRUE(doc["info"].contains("title"));
  EXPECT_EQ(doc["components"]["securitySchemes"]["bearerAuth"]["scheme"], "bearer");
  for (const char* schema : {"Error", "Mission", "Plan", "VehiclePlan", "ReplanRequest",
                             "TelemetryBatch", "MatrixInstance", "SolveResult"}) {
    EXPECT_TRUE(doc["components"]["schemas"].contains(schema)) << schema;
  }
  check_refs(doc, doc, "");

  static const std::regex param(R"(\{([^}/]+)\})");
  std::set<std::string> ids;
  for (const auto& [path, item] : doc["paths"].items()) {
    std::set<std::string> in_path;
    for (auto it = std::sregex_iterator(path.begin(), path.end(), param);
         it != std::sregex_iterator(); ++it) {
      in_path.insert((*it)[1]);
    }
    for (const auto& [method, op] : item.items()) {
      const std::string where = method + " " + path;
      ASSERT_TRUE(kMethods.count(method)) << where;
      EXPECT_TRUE(op.contains("operationId")) << where;
      EXPECT_TRUE(ids.insert(op.value("operationId", where)).second) << "duplicate id " << where;
      ASSERT_TRUE(op.contains("security")) << where << ": per-operation security";
      ASSERT_TRUE(op.contains("responses")) << where;
      bool success = false;
      for (const auto& [status, r] : op["responses"].items()) {
        success |= status[0] == '2';
        // A response object: a $ref, or a description with optional content by media type.
        ASSERT_TRUE(r.is_object()) << where << " " << status;
        if (r.contains("$ref")) continue;
        EXPECT_TRUE(r.contains("description") && r["description"].is_string())
            << where << " " << status;
        if (r.contains("content")) {
          for (const auto& [type, media] : r["content"].items()) {
            EXPECT_TRUE(media.is_object() && media.contains("schema")) << where << " " << type;
          }
        }
      }
      EXPECT_TRUE(success) << where << ": no 2xx response";
      std::set<std::string> declared;
      for (const auto& p : op.value("parameters", json::array())) {
        if (p["in"] == "path") {
          declared.insert(p["name"].get<std::string>());
          EXPECT_EQ(p["required"], true) << where;
        }
      }
      EXPECT_EQ(declared, in_path) << where << ": path parameters";
      if (method == "post") {
        EXPECT_TRUE(op.contains("requestBody")) << where;
      }
      // Everything but the health check and this document needs a token, and says so.
      const bool open = path == "/healthz" || path == "/openapi.json";
      EXPECT_EQ(op["security"].empty(), open) << where;
      if (!open) {
        EXPECT_TRUE(op["responses"].contains("401")) << where;
      }
    }
  }
}

// Every object schema says what it holds (properties or additionalProperties): a bare
// {"type": "object"} makes generated clients type answers as unknown.
void check_no_bare_objects(const json& node, const std::string& where,
                           std::vector<std::string>& bare) {
  if (node.is_object()) {
    const bool object_type =
        node.contains("type") && (node["type"] == "object" ||
                                  (node["type"].is_array() &&
                                   std::count(node["type"].begin(), node["type"].end(), "object")));
    if (object_type && !node.contains("properties") && !node.contains("additionalProperties")) {
      bare.push_back(where);
    }
    for (const auto& [k, v] : node.items()) check_no_bare_objects(v, where + "/" + k, bare);
  } else if (node.is_array()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      check_no_bare_objects(node[i], where + "/" + std::to_string(i), bare);
    }
  }
}

TEST(ServerOpenApi, HasNoBareObjectSchemas) {
  TempDb db;
  TestServer server(db.path());
  const json doc = fetch_document(server);
  std::vector<std::string> bare;
  check_no_bare_objects(doc["components"], "#/components", bare);
  check_no_bare_objects(doc["paths"], "#/paths", bare);
  std::string list;
  for (const auto& b : bare) list += "\n  " + b;
  EXPECT_TRUE(bare.empty()) << "object schemas without properties or additionalProperties:" << list;
}

TEST(ServerOpenApi, DocumentsTheAcceptedMediaTypesAndTheFieldsAnswersCarry) {
  TempDb db;
  TestServer server(db.path());
  const json doc = fetch_document(server);
  const json& upload = doc["paths"]["/v1/missions"]["post"]["requestBody"]["content"];
  EXPECT_TRUE(upload.contains("application/json"));
  EXPECT_TRUE(upload.contains("application/geo+json"));
  const json& schemas = doc["components"]["schemas"];
  for (const char* field : {"replan_status", "return_home", "task_energies_j"}) {
    EXPECT_TRUE(schemas["VehiclePlan"]["properties"].contains(field)) << field;
  }
  EXPECT_TRUE(schemas["EnergyMatrix"]["properties"].contains("scenario_bytes"));
  EXPECT_EQ(schemas["EnergyMatrix"]["properties"]["nodes"]["items"]["type"], "string");
  EXPECT_TRUE(schemas["GeoJsonFeatureCollection"]["properties"].contains("name"));
}

// The document is data (server/openapi.json): the limits and names it states are protocol's.
TEST(ServerOpenApi, StatesProtocolsLimitsAndEventKinds) {
  TempDb db;
  TestServer server(db.path());
  const json doc = fetch_document(server);
  const json& schemas = doc["components"]["schemas"];
  EXPECT_EQ(schemas["TelemetryBatch"]["properties"]["samples"]["maxItems"],
            protocol::kMaxTelemetryBatch);
  const json& events = schemas["TelemetrySample"]["properties"]["events"];
  EXPECT_EQ(events["maxItems"], protocol::kMaxEventsPerSample);
  const std::string kinds = events["items"]["properties"]["kind"]["description"];
  for (const auto& entry : protocol::kEventKindNames) {
    EXPECT_NE(kinds.find(std::string(entry.name)), std::string::npos) << entry.name;
  }
}

// The validator every test's answers go through (openapi_validator.hpp) does reject what does
// not match, names where, and accepts what does.
TEST(ServerOpenApi, TheAnswerValidatorRejectsWhatTheDocumentDoesNotDescribe) {
  TempDb db;
  TestServer server(db.path());
  OpenApiValidator& v = OpenApiValidator::instance();
  EXPECT_EQ(v.check("GET", "/healthz", 200, "application/json", R"({"status":"ok"})"), "");
  const std::string wrong =
      v.check("GET", "/healthz", 200, "application/json", R"({"status":"fine"})");
  EXPECT_NE(wrong.find("GET /healthz 200"), std::string::npos) << wrong;
  const std::string extra =
      v.check("GET", "/healthz", 200, "application/json", R"({"status":"ok","x":1})");
  EXPECT_NE(extra, "");
  EXPECT_NE(v.check("GET", "/healthz", 418, "application/json", "{}"), "");
  EXPECT_NE(v.check("GET", "/healthz", 200, "text/html", "<p>"), "");
  // Templated paths resolve, refs into components/responses too.
  EXPECT_EQ(v.check("GET", "/v1/missions/abc?wait=1", 404, "application/json; charset=utf-8",
                    R"({"error":{"code":"not_found","message":"no mission abc","field":""}})"),
            "");
  EXPECT_NE(v.check("GET", "/v1/missions/abc", 404, "application/json", R"({"error":"no"})"), "");
}

// The hook itself: a client of TestServer (or validate_answers) fails the running test when an
// answer does not match. Shown with a stand-in server whose /healthz says something else.
TEST(ServerOpenApi, AClientOfATestServerFailsTheTestOnAMismatchingAnswer) {
  TempDb db;
  TestServer server(db.path());  // loads the document
  httplib::Server impostor;
  impostor.Get("/healthz", [](const httplib::Request&, httplib::Response& res) {
    res.set_content(R"({"status":"fine"})", "application/json");
  });
  const int port = impostor.bind_to_any_port("127.0.0.1");
  std::thread serving([&] { impostor.listen_after_bind(); });
  while (!impostor.is_running()) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  httplib::Client cli("127.0.0.1", port);
  validate_answers(cli, port);
  ::testing::TestPartResultArray failures;
  {
    ::testing::ScopedFakeTestPartResultReporter capture(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &failures);
    auto r = cli.Get("/healthz");
    EXPECT_TRUE(r);
  }
  impostor.stop();
  serving.join();
  ASSERT_EQ(failures.size(), 1);
  const std::string message = failures.GetTestPartResult(0).message();
  EXPECT_NE(message.find("OpenAPI mismatch: GET /healthz 200"), std::string::npos) << message;
  // The real server's answer passes.
  auto real = server.client().Get("/healthz");
  ASSERT_TRUE(real);
  EXPECT_EQ(real->status, 200);
}

}  // namespace
}  // namespace waverley::server::testing
