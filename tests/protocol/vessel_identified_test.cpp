// The vessel format's joint uncertainty block (uncertainty.identified, written by `waverley
// identify`): it round-trips, its absence changes nothing, and every malformed block is refused
// with the JSON pointer of what is wrong.
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::protocol::test {
namespace {

json asv() { return read_json_file(source_path("examples/vessels/waverley-asv.json")); }

json with_block(json block) {
  json v = asv();
  v["uncertainty"]["identified"] = std::move(block);
  return v;
}

json valid_block() {
  return {{"parameters", {"x_u", "n_r", "power_scale", "hotel_w"}},
          {"covariance",
           {{4e-4, 1e-4, 0.0, 0.0},
            {1e-4, 9e-4, 0.0, 0.0},
            {0.0, 0.0, 1e-6, -2e-7},
            {0.0, 0.0, -2e-7, 4e-6}}}};
}

TEST(VesselIdentified, RoundTripsExactly) {
  const json file = with_block(valid_block());
  const Vessel v = parse_vessel(file);
  ASSERT_EQ(v.uncertainty.identified.parameters,
            (std::vector<std::string>{"x_u", "n_r", "power_scale", "hotel_w"}));
  EXPECT_DOUBLE_EQ(v.uncertainty.identified.covariance[0][1], 1e-4);
  EXPECT_DOUBLE_EQ(v.uncertainty.identified.covariance[3][2], -2e-7);
  const json written = to_json(v);
  EXPECT_EQ(written["uncertainty"]["identified"], file["uncertainty"]["identified"]);
  EXPECT_EQ(to_json(parse_vessel(written)), written);
}

TEST(VesselIdentified, AbsentBlockIsNotWritten) {
  const Vessel v = parse_vessel(asv());
  EXPECT_TRUE(v.uncertainty.identified.empty());
  EXPECT_FALSE(to_json(v)["uncertainty"].contains("identified"));
}

TEST(VesselIdentified, NamesAreTheIdentifiableParameters) {
  const auto& names = identifiable_parameters();
  // Every hull derivative but the symmetric added-mass coupling, then the power factors.
  EXPECT_EQ(names.size(), 13u);
  for (const char* excluded : {"y_rdot", "n_vdot", "mass_kg"}) {
    EXPECT_EQ(std::find(names.begin(), names.end(), excluded), names.end()) << excluded;
  }
  EXPECT_EQ(names[names.size() - 2], "power_scale");
  EXPECT_EQ(names.back(), "hotel_w");
  // Each one parses as a single-parameter block.
  for (const std::string& name : names) {
    EXPECT_NO_THROW(parse_vessel(with_block({{"parameters", {name}}, {"covariance", {{0.01}}}})))
        << name;
  }
}

struct BadBlock {
  const char* name;
  json block;
  ErrorCode code;
  const char* field;
  const char* contains;
};
void PrintTo(const BadBlock& c, std::ostream* os) { *os << c.name; }

class BadIdentified : public ::testing::TestWithParam<BadBlock> {};

TEST_P(BadIdentified, NamesTheField) {
  const BadBlock& c = GetParam();
  EXPECT_TRUE(fails_with([&] { parse_vessel(with_block(c.block)); }, c.code, c.field, c.contains));
}

json patched(const std::string& pointer, json value) {
  json b = valid_block();
  b[json::json_pointer(pointer)] = std::move(value);
  return b;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadIdentified,
    ::testing::Values(
        BadBlock{"UnknownParameter", patched("/parameters/1", "n_rrr"), ErrorCode::kInvalidField,
                 "/uncertainty/identified/parameters/1", "unknown parameter \"n_rrr\""},
        BadBlock{"CouplingTermRefused", patched("/parameters/0", "y_rdot"),
                 ErrorCode::kInvalidField, "/uncertainty/identified/parameters/0",
                 "unknown parameter"},
        BadBlock{"DuplicateParameter", patched("/parameters/2", "x_u"), ErrorCode::kInvalidField,
                 "/uncertainty/identified/parameters/2", "duplicate parameter \"x_u\""},
        BadBlock{"NoParameters",
                 {{"parameters", json::array()}, {"covariance", json::array()}},
                 ErrorCode::kInvalidField,
                 "/uncertainty/identified/parameters",
                 "at least one"},
        BadBlock{"MissingCovariance",
                 {{"parameters", {"x_u"}}},
                 ErrorCode::kMissingField,
                 "/uncertainty/identified/covariance",
                 ""},
        BadBlock{"TooFewRows", patched("/covariance", {{4e-4, 0.0, 0.0, 0.0}}),
                 ErrorCode::kInvalidField, "/uncertainty/identified/covariance", "expected 4 rows"},
        BadBlock{"ShortRow", patched("/covariance/2", {0.0, 0.0, 1e-6}), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covariance/2", "expected 4 numbers"},
        BadBlock{"NotANumber", patched("/covariance/1/1", "big"), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covariance/1/1", ""},
        BadBlock{"NegativeVariance", patched("/covariance/1/1", -9e-4), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covariance/1/1", "variance in (0, 1]"},
        BadBlock{"VarianceAboveOne", patched("/covariance/0/0", 2.0), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covariance/0/0", "variance in (0, 1]"},
        BadBlock{"NotSymmetric", patched("/covariance/1/0", 2e-4), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covariance/1/0", "symmetric"},
        BadBlock{"NotPositiveDefinite",
                 // |correlation| > 1 between x_u and n_r.
                 patched("/covariance/0/1", 7e-4)
                     .patch(json::parse(
                         R"([{"op": "replace", "path": "/covariance/1/0", "value": 7e-4}])")),
                 ErrorCode::kInvalidField, "/uncertainty/identified/covariance",
                 "positive definite"},
        BadBlock{"UnknownKey", patched("/covarience", json::array()), ErrorCode::kInvalidField,
                 "/uncertainty/identified/covarience", "did you mean \"covariance\""}));

}  // namespace
}  // namespace waverley::protocol::test
