// One table per enum for its wire / display names, instead of a switch each way.
//
// Next to the enum, in the enum's own namespace (found by argument-dependent lookup):
//
//   enum class Colour { kRed, kBlue };
//   inline constexpr waverley::core::EnumName<Colour> kColourNames[] = {
//       {Colour::kRed, "red"}, {Colour::kBlue, "blue"}};
//   constexpr const auto& enum_names(Colour) { return kColourNames; }
//
// then core::name_of(Colour::kRed) == "red" and core::parse<Colour>("blue") == Colour::kBlue,
// core::parse<Colour>("green") == std::nullopt. Names must be string literals (name_of(e).data()
// is then NUL-terminated, for C interfaces).
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace waverley::core {

template <typename E>
struct EnumName {
  E value;
  std::string_view name;
};

// The name of `e`; "unknown" for a value missing from its table (a cast integer).
template <typename E>
constexpr std::string_view name_of(E e) {
  for (const auto& entry : enum_names(E{})) {
    if (entry.value == e) return entry.name;
  }
  return "unknown";
}

// The value named `name` (exact, case-sensitive match), or nullopt.
template <typename E>
constexpr std::optional<E> parse(std::string_view name) {
  for (const auto& entry : enum_names(E{})) {
    if (entry.name == name) return entry.value;
  }
  return std::nullopt;
}

// Every name of E, quoted and comma-separated ("\"red\", \"blue\""), for the error that lists
// what was expected.
template <typename E>
std::string quoted_names() {
  std::string out;
  for (const auto& entry : enum_names(E{})) {
    out += (out.empty() ? "\"" : ", \"") + std::string(entry.name) + "\"";
  }
  return out;
}

}  // namespace waverley::core
