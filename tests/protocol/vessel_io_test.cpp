// Vessel presets: they parse, keep every number of their file, round-trip, and resolve by name;
// bad vessel documents name the failing field.
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace waverley::protocol::test {
namespace {

json preset_file(const std::string& name) {
  return read_json_file(source_path("examples/vessels/" + name + ".json"));
}

// Every leaf of `original` (by JSON pointer) must be in `written` with the same value.
void expect_leaves_preserved(const json& original, const json& written) {
  const json flat = original.flatten();
  for (const auto& [pointer, value] : flat.items()) {
    const json::json_pointer ptr(pointer);
    ASSERT_TRUE(written.contains(ptr)) << pointer << " dropped by to_json";
    if (value.is_number()) {
      EXPECT_DOUBLE_EQ(written.at(ptr).get<double>(), value.get<double>()) << pointer;
    } else {
      EXPECT_EQ(written.at(ptr), value) << pointer;
    }
  }
}

class Preset : public ::testing::TestWithParam<std::string> {};

TEST_P(Preset, ParsesKeepsEveryFieldAndRoundTrips) {
  const json file = preset_file(GetParam());
  const Vessel v = parse_vessel(file);
  EXPECT_EQ(v.name, GetParam());
  const json written = to_json(v);
  expect_leaves_preserved(file, written);
  const Vessel again = parse_vessel(written);
  EXPECT_EQ(to_json(again), written);
}

TEST_P(Preset, ResolvesByNameToTheCompiledInCopy) {
  // The compiled-in preset must be the file in examples/vessels (the build embeds it).
  EXPECT_EQ(default_vessel_resolver("/nonexistent")(GetParam()), preset_file(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Vessels, Preset, ::testing::Values("waverley-asv", "otter"));

TEST(VesselPresets, NamesListed) {
  const auto names = vessel_preset_names();
  EXPECT_EQ(names.size(), 2u);
  EXPECT_NE(std::find(names.begin(), names.end(), "waverley-asv"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "otter"), names.end());
}

TEST(VesselPresets, TrialAsvNumbersFromVesselsMd) {
  const Vessel v = parse_vessel(preset_file("waverley-asv"));
  EXPECT_DOUBLE_EQ(v.hull.mass_kg, 15.0);
  EXPECT_DOUBLE_EQ(v.hull.x_u, -21.1);
  EXPECT_DOUBLE_EQ(v.battery.capacity_j, 302400.0);
  EXPECT_DOUBLE_EQ(v.hotel.mean_w, 23.78);
  EXPECT_DOUBLE_EQ(v.control.cruise_speed_mps, 0.7);
  ASSERT_EQ(v.thrusters.size(), 3u);
  EXPECT_EQ(v.thrusters[0].name, "bow");
  EXPECT_DOUBLE_EQ(v.thrusters[1].f_max_n, 80.0);
  ASSERT_EQ(v.dynamic_positioning.azimuth_rad.size(), 3u);
  EXPECT_NEAR(v.dynamic_positioning.azimuth_rad[1], -0.25 * 3.14159265358979, 1e-9);
  EXPECT_DOUBLE_EQ(v.autopilot.slack_weight[2], 3e5);
}

TEST(VesselResolver, FileRelativeToBaseDirAndNotFound) {
  const auto dir = scratch_dir();
  json boat = preset_file("otter");
  boat["name"] = "my-boat";
  std::ofstream(dir / "my-boat.json") << boat.dump(2);
  const VesselResolver resolve = default_vessel_resolver(dir.string());
  EXPECT_EQ(parse_vessel(resolve("my-boat.json")).name, "my-boat");
  EXPECT_EQ(parse_vessel(resolve((dir / "my-boat.json").string())).name, "my-boat");
  EXPECT_TRUE(fails_with([&] { resolve("waverley-asw"); }, ErrorCode::kNotFound, "",
                         "not a built-in preset (\""));
  std::filesystem::remove_all(dir);
}

class BadVessel : public ::testing::Test {
 protected:
  json v = preset_file("waverley-asv");
};

TEST_F(BadVessel, WrongTypeNamesField) {
  v["hull"]["mass_kg"] = "15";
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField, "/hull/mass_kg",
                         "expected a positive number"));
}

TEST_F(BadVessel, PositiveDampingDerivativeRejected) {
  v["hull"]["y_v"] = 85.0;
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField, "/hull/y_v", "<= 0"));
}

TEST_F(BadVessel, AllocationArrayMustMatchThrusters) {
  v["allocation"]["autopilot"]["azimuth_rad"] = {0.0, 0.0};
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField,
                         "/allocation/autopilot/azimuth_rad", "array of 3 numbers"));
}

TEST_F(BadVessel, DuplicateThrusterName) {
  v["thrusters"][2]["name"] = "port";
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField, "/thrusters/2/name",
                         "duplicate thruster name"));
}

TEST_F(BadVessel, UnknownKeyWithSuggestion) {
  v["battery"]["capacity_jj"] = 1.0;
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField, "/battery/capacity_jj",
                         "did you mean \"capacity_j\""));
}

TEST_F(BadVessel, LimitVoltageAboveWarnVoltage) {
  v["battery"]["limit_voltage_v"] = 11.0;
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kInvalidField,
                         "/battery/limit_voltage_v", "(0, 10.5]"));
}

TEST_F(BadVessel, UnsupportedVersion) {
  v["version"] = 2;
  EXPECT_TRUE(fails_with([&] { parse_vessel(v); }, ErrorCode::kUnsupported, "/version"));
}

}  // namespace
}  // namespace waverley::protocol::test
