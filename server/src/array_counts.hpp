// A streaming look at a request body's top-level arrays, so that an oversized mission is refused
// before a document is built for it.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace waverley::server {

struct ArrayLimit {
  std::string key;    // a key of the top-level object
  std::size_t limit;  // most elements its array may have
};

// The key of the first top-level array found with more elements than its limit. Reads only as far
// as the first one over, and builds nothing. Empty when none is over, including when the text is
// not valid JSON: the full parse that follows reports that, with its position.
std::optional<std::string> first_array_over_limit(std::string_view text,
                                                  const std::vector<ArrayLimit>& limits);

}  // namespace waverley::server
