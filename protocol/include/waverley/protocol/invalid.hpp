// The IsValid(std::string* why) convention of every options struct: write the reason when the
// caller asked for it, and answer false.
#pragma once

#include <string>
#include <utility>

namespace waverley {

inline bool invalid(std::string* why, std::string reason) {
  if (why != nullptr) *why = std::move(reason);
  return false;
}

}  // namespace waverley
