// Numbers in shortest round-trip form: json_text against nlohmann's dump, which prints some
// doubles with float noise (147.188485 as 147.18848499999999), and the served plan.
#include "test_server.hpp"

#include "waverley/server/json_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace waverley::server::testing {
namespace {

using nlohmann::json;

TEST(JsonText, PrintsDoublesShortestAndReadsBackTheSameValues) {
  // The trial datum's longitude: dump() writes 17 digits for it.
  EXPECT_EQ(json_text(json(147.188485)), "147.188485");
  EXPECT_EQ(json_text(json(-41.4313167)), "-41.4313167");
  EXPECT_EQ(json_text(json(0.1)), "0.1");
  EXPECT_EQ(json_text(json(2.0)), "2.0");  // still a double, as dump() marks it
  EXPECT_EQ(json_text(json(1e300)), "1e+300");
  EXPECT_EQ(json_text(json(std::numeric_limits<double>::quiet_NaN())), "null");
  const json doc = {{"lon", 147.188485},
                    {"n", 3},
                    {"big", 18446744073709551615ull},
                    {"neg", -7},
                    {"s", "a\"b\n\u00e9"},
                    {"list", {1.5, nullptr, true, json::object(), json::array()}},
                    {"nested", {{"x", 38327.80240076116}}}};
  const std::string compact = json_text(doc);
  EXPECT_EQ(json::parse(compact), doc);
  EXPECT_EQ(compact.find("147.18848499999999"), std::string::npos) << compact;
  // Indented like dump(indent), where dump() prints its numbers shortest too.
  json tidy = doc;
  tidy.erase("lon");
  EXPECT_EQ(json_text(tidy, 2), tidy.dump(2));
  EXPECT_EQ(json::parse(json_text(doc, 1)), doc);
}

TEST(JsonText, ReplacesInvalidUtf8InsteadOfThrowing) {
  const json bad = std::string("caf\xC3", 4);
  EXPECT_NO_THROW((void)json_text(bad));
  EXPECT_NO_THROW((void)json_text(json{{std::string("k\xFF", 2), 1}}));
}

TEST(JsonText, ThePlanComesBackWithTheCoordinatesAsSent) {
  TempDb db;
  TestServer server(db.path());
  const std::string id = post_and_wait(server);
  auto cli = server.client();
  for (const std::string path : {"/plan", "/plan.geojson", "/vehicles/asv-1/mission.plan"}) {
    auto r = cli.Get("/v1/missions/" + id + path);
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    // The medium example's home is at lon 147.188485 (examples/missions).
    EXPECT_NE(r->body.find("147.188485"), std::string::npos) << path;
    EXPECT_EQ(r->body.find("147.18848499999999"), std::string::npos) << path;
  }
}

}  // namespace
}  // namespace waverley::server::testing
