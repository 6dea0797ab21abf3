// What every harness shares: the input as text, and the rule that the product's documented
// error (waverley::Error) is a normal outcome for bad input. Any other exception escapes the
// harness, and libFuzzer (or replay_main) reports it as a finding.
#pragma once

#include "waverley/protocol/error.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace waverley::fuzz {

inline std::string_view as_text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs `body`; waverley::Error is the parsers' answer to bad input, not a finding.
template <typename Body>
void expect_error_or_success(Body&& body) {
  try {
    body();
  } catch (const Error&) {
  }
}

}  // namespace waverley::fuzz
