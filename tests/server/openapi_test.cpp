// GET /openapi.json: served without a token, OpenAPI 3.1, and its operations are exactly the
// routes the server serves (Server::routes()), in both directions.
#include "test_server.hpp"

#include <gtest/gtest.h>

#include <regex>
#include <set>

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
      << "served by the server but missing from /openapi.json (server/src/openapi.cpp):"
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

}  // namespace
}  // namespace waverley::server::testing
