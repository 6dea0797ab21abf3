#include "waverley/protocol/json_text.hpp"

#include <charconv>
#include <cmath>

namespace waverley::protocol {
namespace {

void write_double(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";  // as dump(): JSON has no NaN or infinity
    return;
  }
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  const std::string_view digits(buffer, static_cast<std::size_t>(r.ptr - buffer));
  out += digits;
  // dump() marks a whole-valued double as one ("1.0"), so that it reads back as a double.
  if (digits.find_first_of(".eE") == std::string_view::npos) out += ".0";
}

template <typename Json>
void write(std::string& out, const Json& j, int indent, int depth) {
  const auto newline = [&](int level) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<std::size_t>(indent * level), ' ');
  };
  if (j.is_number_float()) {
    write_double(out, j.template get<double>());
  } else if (j.is_object() || j.is_array()) {
    const bool object = j.is_object();
    out += object ? '{' : '[';
    if (j.empty()) {
      out += object ? '}' : ']';
      return;
    }
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      if (object) {
        out += Json(it.key()).dump(-1, ' ', false, Json::error_handler_t::replace);
        out += indent < 0 ? ":" : ": ";
      }
      write(out, *it, indent, depth + 1);
    }
    newline(depth);
    out += object ? '}' : ']';
  } else {
    out += j.dump(-1, ' ', false, Json::error_handler_t::replace);  // scalars: dump()'s form
  }
}

template <typename Json>
std::string text(const Json& j, int indent) {
  std::string out;
  write(out, j, indent, 0);
  return out;
}

}  // namespace

std::string json_text(const nlohmann::json& j, int indent) { return text(j, indent); }
std::string json_text(const nlohmann::ordered_json& j, int indent) { return text(j, indent); }

}  // namespace waverley::protocol
