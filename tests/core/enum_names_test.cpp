#include <gtest/gtest.h>

#include <string_view>

#include "waverley/core/enum_names.hpp"

namespace waverley::test_enum {

enum class Colour { kRed, kGreen, kBlue };
inline constexpr core::EnumName<Colour> kColourNames[] = {
    {Colour::kRed, "red"},
    {Colour::kGreen, "green"},
    {Colour::kBlue, "blue"},
};
constexpr const auto& enum_names(Colour) { return kColourNames; }

namespace {

TEST(EnumNames, NameOfEveryValue) {
  EXPECT_EQ(core::name_of(Colour::kRed), "red");
  EXPECT_EQ(core::name_of(Colour::kBlue), "blue");
  EXPECT_EQ(core::name_of(static_cast<Colour>(7)), "unknown");
  // Names are literals: .data() is NUL-terminated.
  EXPECT_STREQ(core::name_of(Colour::kGreen).data(), "green");
}

TEST(EnumNames, ParseRoundTripsAndRejectsUnknownNames) {
  for (const auto& entry : kColourNames) {
    EXPECT_EQ(core::parse<Colour>(entry.name), entry.value);
  }
  EXPECT_EQ(core::parse<Colour>("purple"), std::nullopt);
  EXPECT_EQ(core::parse<Colour>(""), std::nullopt);
  EXPECT_EQ(core::parse<Colour>("Red"), std::nullopt);  // case-sensitive
}

TEST(EnumNames, UsableAtCompileTime) {
  static_assert(core::name_of(Colour::kGreen) == "green");
  static_assert(core::parse<Colour>("blue") == Colour::kBlue);
  static_assert(!core::parse<Colour>("cyan"));
}

}  // namespace
}  // namespace waverley::test_enum
