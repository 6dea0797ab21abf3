// httplib::Response (what handlers fill) to HTTP/1.1 bytes on the wire.
#pragma once

#include <httplib.h>

#include <string>
#include <string_view>

namespace waverley::server::http {

// Seconds a client is told to wait on a 503 or 429 that does not say.
inline constexpr const char* kDefaultRetryAfterS = "1";

// Status line and headers, with Content-Length (or Transfer-Encoding: chunked for a streamed
// answer) and Connection. Every 503 and 429 carries Retry-After.
std::string response_head(httplib::Response& res, bool keep_alive);
// The whole answer; a HEAD request gets the head only, with the length of the body it omits.
std::string response_bytes(httplib::Response& res, bool keep_alive, bool head_only);
// One chunk of a chunked body ("" is the last chunk, which ends the body).
std::string chunk_bytes(std::string_view data);

}  // namespace waverley::server::http
