#include "request_target.hpp"

#include <cctype>
#include <utility>

namespace waverley::server::http {
namespace {

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

void add_params(std::string_view query, httplib::Params& params) {
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (!pair.empty()) {
      const std::size_t eq = pair.find('=');
      params.emplace(
          percent_decode(pair.substr(0, eq), true),
          eq == std::string_view::npos ? std::string() : percent_decode(pair.substr(eq + 1), true));
    }
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
}

bool is_json_type(const std::string& content_type) {
  std::string type = content_type.substr(0, content_type.find(';'));
  while (!type.empty() && type.back() == ' ') type.pop_back();
  for (char& c : type) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return type == "application/json" ||
         (type.starts_with("application/") && type.ends_with("+json"));
}

}  // namespace

std::string percent_decode(std::string_view text, bool plus_is_space) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '%' && i + 2 < text.size()) {
      const int hi = hex_value(text[i + 1]);
      const int lo = hex_value(text[i + 2]);
      if (hi >= 0 && lo >= 0) {
        out += static_cast<char>(hi * 16 + lo);
        i += 2;
        continue;
      }
    }
    out += plus_is_space && c == '+' ? ' ' : c;
  }
  return out;
}

httplib::Request to_handler_request(ParsedRequest parsed) {
  httplib::Request req;
  const std::string_view target = parsed.target;
  const std::size_t question = target.find('?');
  req.path = percent_decode(target.substr(0, question), false);
  if (question != std::string_view::npos) add_params(target.substr(question + 1), req.params);
  req.method = std::move(parsed.method);
  req.target = std::move(parsed.target);
  req.version = std::move(parsed.version);
  req.headers = std::move(parsed.headers);
  req.body = std::move(parsed.body);
  return req;
}

std::optional<ParseError> body_type_refusal(const RequestParser& parser) {
  const httplib::Headers& headers = parser.head().headers;
  const bool has_body = parser.body_bytes_expected() > 0 || headers.count("Transfer-Encoding") > 0;
  const auto type = headers.find("Content-Type");
  if (!has_body || (type != headers.end() && is_json_type(type->second))) return std::nullopt;
  return ParseError{ErrorCode::kUnsupportedMediaType,
                    "Content-Type must be application/json or application/geo+json, not " +
                        (type == headers.end() ? std::string("none") : type->second)};
}

}  // namespace waverley::server::http
