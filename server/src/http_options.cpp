// HTTP details that are not an endpoint of their own: OPTIONS on every registered path, and
// CORS, which is off unless ServerConfig::cors_origin is set (a browser then may call the API
// from a page served elsewhere; without it no CORS header is ever sent).
#include "context.hpp"

namespace waverley::server {
namespace {

// What a page may send beyond the CORS-safelisted headers, and read beyond the safelisted ones.
constexpr const char* kAllowHeaders = "Authorization, Content-Type, Last-Event-ID";
constexpr const char* kExposeHeaders =
    "Allow, Location, Retry-After, Idempotent-Replay, WWW-Authenticate";
constexpr const char* kPreflightMaxAgeS = "600";

}  // namespace

void add_cors_headers(const std::string& cors_origin, httplib::Response& res) {
  if (cors_origin.empty()) return;
  res.set_header("Access-Control-Allow-Origin", cors_origin);
  res.set_header("Access-Control-Expose-Headers", kExposeHeaders);
  // A fixed origin other than "*": caches must not hand this answer to another origin.
  if (cors_origin != "*") res.set_header("Vary", "Origin");
}

Handler options_handler(const std::string& allow, const std::string& cors_origin) {
  const std::string with_options = allow + ", OPTIONS";
  return [with_options, cors_origin](const httplib::Request&, httplib::Response& res) {
    res.status = 204;
    res.set_header("Allow", with_options);
    if (cors_origin.empty()) return;
    res.set_header("Access-Control-Allow-Methods", with_options);
    res.set_header("Access-Control-Allow-Headers", kAllowHeaders);
    res.set_header("Access-Control-Max-Age", kPreflightMaxAgeS);
  };
}

}  // namespace waverley::server
