// JSON text with numbers in shortest round-trip form. nlohmann-json's dump() prints doubles
// with Grisu2, which is round-trip but not always shortest: 147.188485 comes out as
// 147.18848499999999 (the same double, with float noise in the text). Here every double goes
// through std::to_chars, which is shortest by the standard; everything else is as dump() writes
// it (strings escaped, invalid UTF-8 replaced rather than thrown on, NaN and infinities null).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace waverley::protocol {

// `indent` < 0: compact, as dump(); otherwise that many spaces per level, as dump(indent).
std::string json_text(const nlohmann::json& j, int indent = -1);
std::string json_text(const nlohmann::ordered_json& j, int indent = -1);

}  // namespace waverley::protocol
