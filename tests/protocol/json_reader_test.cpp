// JsonReader / ObjectReader: pointers, bounds, unknown and misspelt keys.
#include "waverley/protocol/json_reader.hpp"
#include "protocol_test_support.hpp"

#include <gtest/gtest.h>

namespace waverley::protocol::test {
namespace {

TEST(JsonPointer, EscapesPerRfc6901) {
  EXPECT_EQ(json_pointer_append("/x", "a/b~c"), "/x/a~1b~0c");
  EXPECT_EQ(json_pointer_append("", "tasks"), "/tasks");
  EXPECT_EQ(json_pointer_append("/tasks", std::size_t{3}), "/tasks/3");
}

TEST(JsonReader, NumberOutOfRangeNamesFieldAndBound) {
  const json j = {{"lat", 91.5}};
  ObjectReader o = JsonReader(j, "/tasks/3/position").object();
  try {
    o.number("lat", Bound::closed(-90, 90));
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidField);
    EXPECT_STREQ(e.what(), "/tasks/3/position/lat: expected a number in [-90, 90]");
  }
}

TEST(JsonReader, WrongTypeSaysWhatItGot) {
  const json j = {{"reward", "lots"}};
  ObjectReader o = JsonReader(j, "").object();
  EXPECT_TRUE(fails_with([&] { o.number("reward", Bound::non_negative()); },
                         ErrorCode::kInvalidField, "/reward", "expected a number >= 0"));
  EXPECT_TRUE(fails_with([&] { JsonReader(j, "/x").array_size(); }, ErrorCode::kInvalidField, "/x",
                         "expected an array, got object"));
}

TEST(JsonReader, IntegerAcceptsWholeFloatsOnly) {
  const json whole = 3.0, fractional = 3.5, negative = -1;
  EXPECT_EQ(JsonReader(whole, "/n").integer(0, 10), 3);
  EXPECT_TRUE(fails_with([&] { JsonReader(fractional, "/n").integer(0, 10); },
                         ErrorCode::kInvalidField, "/n", "integer in [0, 10]"));
  EXPECT_TRUE(fails_with([&] { JsonReader(negative, "/n").unsigned_integer(); },
                         ErrorCode::kInvalidField, "/n", "integer >= 0"));
}

TEST(JsonReader, IntegerChecksBothEndsWhateverTheStorage) {
  // Parsed literals: 0 and 7 are stored unsigned, -3 signed.
  const json j =
      json::parse(R"({"zero": 0, "seven": 7, "minus": -3, "huge": 18446744073709551615})");
  EXPECT_TRUE(fails_with([&] { JsonReader(j["zero"], "/zero").integer(1, 10); },
                         ErrorCode::kInvalidField, "/zero", "integer in [1, 10]"));
  EXPECT_TRUE(fails_with([&] { JsonReader(j["seven"], "/seven").integer(-10, -1); },
                         ErrorCode::kInvalidField, "/seven", "integer in [-10, -1]"));
  EXPECT_TRUE(fails_with([&] { JsonReader(j["huge"], "/huge").integer(0, 10); },
                         ErrorCode::kInvalidField, "/huge"));
  EXPECT_EQ(JsonReader(j["seven"], "/seven").integer(1, 10), 7);
  EXPECT_EQ(JsonReader(j["minus"], "/minus").integer(-5, 0), -3);
}

TEST(ObjectReader, UnknownKeySuggestsClosestKnownKey) {
  const json j = {{"reward", 1}, {"knd", "hold"}};
  ObjectReader o = JsonReader(j, "/tasks/0").object();
  o.number("reward");
  o.optional("kind");
  EXPECT_TRUE(fails_with([&] { o.finish(); }, ErrorCode::kInvalidField, "/tasks/0/knd",
                         "unknown field \"knd\" (did you mean \"kind\"?)"));
}

TEST(ObjectReader, UnknownKeyFarFromAnyKnownKeyHasNoSuggestion) {
  const json j = {{"reward", 1}, {"colour", "red"}};
  ObjectReader o = JsonReader(j, "").object();
  o.number("reward");
  try {
    o.finish();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.field(), "/colour");
    EXPECT_EQ(e.message().find("did you mean"), std::string::npos) << e.message();
  }
}

TEST(ObjectReader, MissingRequiredKeyPointsAtMisspelling) {
  const json j = {{"id", "a"}, {"rewrad", 1}};
  ObjectReader o = JsonReader(j, "/tasks/0").object();
  o.required("id");
  EXPECT_TRUE(fails_with([&] { o.required("reward"); }, ErrorCode::kMissingField, "/tasks/0/reward",
                         "is \"rewrad\" a misspelling?"));
}

TEST(ObjectReader, ExclusiveKeys) {
  const json j = {{"budget_j", 1}, {"reserve_fraction", 0.2}};
  const ObjectReader o = JsonReader(j, "/v").object();
  EXPECT_TRUE(fails_with([&] { o.exclusive("budget_j", "reserve_fraction"); },
                         ErrorCode::kInvalidField, "/v/reserve_fraction", "mutually exclusive"));
}

}  // namespace
}  // namespace waverley::protocol::test
