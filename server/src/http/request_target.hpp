// From a parsed request to the httplib::Request the handlers read: the target split into a
// percent-decoded path and query parameters, as httplib's own server did.
#pragma once

#include "request_parser.hpp"

#include <httplib.h>

#include <optional>
#include <string>
#include <string_view>

namespace waverley::server::http {

// %XX decoded; '+' becomes a space only in a query (form encoding). Malformed escapes stay as
// they are.
std::string percent_decode(std::string_view text, bool plus_is_space);

httplib::Request to_handler_request(ParsedRequest parsed);

// Once `parser` has a request's head: the 415 for a body that is not JSON (application/json, or
// any application/*+json such as GeoJSON's application/geo+json, parameters aside; none is not
// JSON), the only bodies the server reads, so that it is refused before it is read.
std::optional<ParseError> body_type_refusal(const RequestParser& parser);

}  // namespace waverley::server::http
