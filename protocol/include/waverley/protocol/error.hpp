// One table of error codes for the whole product (Valhalla-style): each code has a stable wire
// name and the HTTP status the server maps it to. Errors that come from bad input name the field
// as a JSON pointer (RFC 6901), e.g. "/tasks/3/position/lat".
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace waverley {

enum class ErrorCode {
  kInvalidField,          // a value has the wrong type or is out of range
  kMissingField,          // a required field is absent
  kParseError,            // the document is not valid JSON / not a valid instance file
  kUnsupported,           // well-formed but asks for something this version does not do
  kNotFound,              // a referenced mission, vehicle, vessel or file does not exist
  kConflict,              // stale plan version and similar state conflicts
  kTooLarge,              // body, mission or sample count over a configured limit
  kInfeasible,            // the problem has no feasible answer (e.g. budget below any route)
  kUnauthorized,          // no or unknown credentials
  kForbidden,             // credentials valid but not for this resource
  kMethodNotAllowed,      // HTTP method not served on this route
  kQueueFull,             // job queue saturated
  kDraining,              // server shutting down
  kRateLimited,           // a client over its request rate or connection cap
  kTimeout,               // a request that did not arrive within its deadline
  kUriTooLong,            // request target over the URL limit
  kHeadersTooLarge,       // request head over its size or header-count limit
  kUnsupportedMediaType,  // a body in a content type the endpoint does not read
  kUnavailable,           // a service the server depends on (its database) is unreachable
  kInternal,              // a bug: never the caller's fault
};

struct ErrorCodeInfo {
  ErrorCode code;
  std::string_view name;  // wire name, e.g. "invalid_field"
  int http_status;
  std::string_view summary;
};

// The single table; ErrorCodeInfo for every ErrorCode, in enum order.
const ErrorCodeInfo& error_code_info(ErrorCode code);
std::string_view error_code_name(ErrorCode code);

// The product's one exception type. `field` is a JSON pointer or empty.
class Error : public std::runtime_error {
 public:
  Error(ErrorCode code, std::string message, std::string field = {});

  ErrorCode code() const { return code_; }
  const std::string& field() const { return field_; }
  // The bare message without the field prefix.
  const std::string& message() const { return message_; }

 private:
  ErrorCode code_;
  std::string message_;
  std::string field_;
};

// Convenience constructors used by validation code.
[[noreturn]] void throw_invalid(const std::string& field, const std::string& message);
[[noreturn]] void throw_missing(const std::string& field);

}  // namespace waverley
