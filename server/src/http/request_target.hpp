// From a parsed request to the httplib::Request the handlers read: the target split into a
// percent-decoded path and query parameters, as httplib's own server did.
#pragma once

#include "request_parser.hpp"

#include <httplib.h>

#include <string>
#include <string_view>

namespace waverley::server::http {

// %XX decoded; '+' becomes a space only in a query (form encoding). Malformed escapes stay as
// they are.
std::string percent_decode(std::string_view text, bool plus_is_space);

httplib::Request to_handler_request(ParsedRequest parsed);

// application/json, or any application/*+json (GeoJSON: application/geo+json), parameters
// (charset) aside: the only bodies the server reads.
bool is_json_type(const std::string& content_type);

}  // namespace waverley::server::http
