// Files: missing, unreadable and malformed files give errors naming the file; vessel files are
// found relative to the mission file.
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace waverley::protocol::test {
namespace {

TEST(ReadJsonFile, MissingFile) {
  EXPECT_TRUE(fails_with([] { read_json_file("/nonexistent/mission.json"); }, ErrorCode::kNotFound,
                         "", "/nonexistent/mission.json"));
}

TEST(ReadJsonFile, Directory) {
  const auto dir = scratch_dir();
  EXPECT_TRUE(fails_with([&] { read_json_file(dir.string()); }, ErrorCode::kNotFound, "",
                         "is a directory"));
  std::filesystem::remove_all(dir);
}

TEST(ReadJsonFile, SyntaxErrorGivesLineAndColumn) {
  const auto dir = scratch_dir();
  const auto file = dir / "bad.json";
  std::ofstream(file) << "{\n  \"version\": 1,\n  \"tasks\": [,]\n}\n";
  try {
    read_json_file(file.string());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParseError);
    EXPECT_NE(e.message().find("bad.json"), std::string::npos) << e.message();
    EXPECT_NE(e.message().find("line 3"), std::string::npos) << e.message();
    EXPECT_EQ(e.message().find("[json.exception"), std::string::npos) << e.message();
  }
  std::filesystem::remove_all(dir);
}

TEST(ReadMissionFile, VesselFileRelativeToMission) {
  const auto dir = scratch_dir();
  json boat = default_vessel_resolver()("waverley-asv");
  boat["name"] = "asv-variant";
  boat["hotel"]["mean_w"] = 30.0;
  std::filesystem::create_directories(dir / "vessels");
  std::ofstream(dir / "vessels" / "variant.json") << boat.dump(2);
  json mission = native_mission();
  mission["vehicles"][0]["vessel"] = "vessels/variant.json";
  std::ofstream(dir / "mission.json") << mission.dump(2);

  const Mission m = read_mission_file((dir / "mission.json").string());
  EXPECT_EQ(m.vehicles[0].vessel.name, "asv-variant");
  EXPECT_DOUBLE_EQ(m.vehicles[0].vessel.hotel.mean_w, 30.0);
  EXPECT_EQ(m.vehicles[0].vessel_ref, "vessels/variant.json");
  std::filesystem::remove_all(dir);
}

TEST(ReadMissionFile, ErrorInReferencedVesselNamesBothDocuments) {
  const auto dir = scratch_dir();
  json boat = default_vessel_resolver()("waverley-asv");
  boat["hull"]["mass_kg"] = -1;
  std::ofstream(dir / "broken.json") << boat.dump();
  json mission = native_mission();
  mission["vehicles"][0]["vessel"] = "broken.json";
  std::ofstream(dir / "mission.json") << mission.dump();
  EXPECT_TRUE(fails_with([&] { read_mission_file((dir / "mission.json").string()); },
                         ErrorCode::kInvalidField, "/vehicles/0/vessel",
                         "in vessel \"broken.json\": /hull/mass_kg: expected a positive number"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace waverley::protocol::test

namespace waverley::protocol::test {
namespace {

TEST(ReadJsonFile, DuplicateKeyNamedByPointer) {
  const auto dir = scratch_dir();
  const auto file = dir / "dup.json";
  std::ofstream(file) << R"({"version": 1, "tasks": [{"id": "a"}, 3, [1, {"x": 0}],
    {"id": "b", "reward": 1, "nested": {"reward": 2}, "reward": 9}]})";
  EXPECT_TRUE(fails_with([&] { read_json_file(file.string()); }, ErrorCode::kParseError,
                         "/tasks/3/reward", "key given twice"));
  std::ofstream(file) << R"({"a": {"k": 1}, "b": [{"k": 1}, {"k": 2}], "c": {"k": {"k": 3}}})";
  EXPECT_NO_THROW(read_json_file(file.string()));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace waverley::protocol::test

namespace waverley::protocol::test {
namespace {

TEST(ParseJsonText, NamesTheSourceAndRejectsWhatJsonParsersLetThrough) {
  EXPECT_TRUE(fails_with([] { parse_json_text(R"({"a": 1, "a": 2})", "request body"); },
                         ErrorCode::kParseError, "/a", "request body: key given twice"));
  EXPECT_TRUE(fails_with([] { parse_json_text("{\"id\": \"\xff\xfe\"}", "request body"); },
                         ErrorCode::kParseError, "", "request body is not valid JSON"));
  EXPECT_TRUE(fails_with([] { parse_json_text(R"({"x": NaN})", "request body"); },
                         ErrorCode::kParseError, "", "line 1, column"));
  EXPECT_TRUE(fails_with([] { parse_json_text(R"({"x": Infinity})", "request body"); },
                         ErrorCode::kParseError, "", "not valid JSON"));
  EXPECT_TRUE(fails_with([] { parse_json_text(R"({"x": 1e999})", "request body"); },
                         ErrorCode::kParseError, "", "number overflow"));
}

TEST(ParseJsonText, DepthLimitStopsBeforeBuilding) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  std::string sixty_fifth;  // the pointer of the first array too deep: /0 64 times
  for (int level = 0; level < 64; ++level) sixty_fifth += "/0";
  EXPECT_TRUE(fails_with([&] { parse_json_text(deep, "request body"); }, ErrorCode::kParseError,
                         sixty_fifth, "nests deeper than 64 levels"));
  // The pointer says where: three objects down, the limit is 2.
  EXPECT_TRUE(fails_with([] { parse_json_text(R"({"a": {"b": {"c": 1}}})", "body", 2); },
                         ErrorCode::kParseError, "/a/b", "deeper than 2"));
  EXPECT_NO_THROW(parse_json_text(std::string(64, '[') + std::string(64, ']'), "body"));
}

}  // namespace
}  // namespace waverley::protocol::test
