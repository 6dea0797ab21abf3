// Wire and log names of the agent's enums as tables of {value, name} pairs, looked up in one
// place: a name is written once, next to its value, and an enum value missing from its table
// reads "unknown" instead of failing. Private to vehicle_agent until a core library offers the
// same (then only this header changes).
#pragma once

#include <array>
#include <cstddef>

namespace waverley::agent {

template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

template <typename Enum, std::size_t N>
constexpr const char* enum_name(const std::array<EnumName<Enum>, N>& table, Enum value) {
  for (const EnumName<Enum>& entry : table) {
    if (entry.value == value) return entry.name;
  }
  return "unknown";
}

}  // namespace waverley::agent
