// The product's one table of error codes: wire name, HTTP status and a summary per code.
#include "waverley/protocol/error.hpp"

#include <array>
#include <cstddef>

namespace waverley {
namespace {

constexpr std::array<ErrorCodeInfo, 20> kTable = {{
    {ErrorCode::kInvalidField, "invalid_field", 400,
     "a value has the wrong type or is out of range"},
    {ErrorCode::kMissingField, "missing_field", 400, "a required field is absent"},
    {ErrorCode::kParseError, "parse_error", 400, "the document is not valid JSON"},
    {ErrorCode::kUnsupported, "unsupported", 422, "well-formed but not supported by this version"},
    {ErrorCode::kNotFound, "not_found", 404, "a referenced resource does not exist"},
    {ErrorCode::kConflict, "conflict", 409, "the request conflicts with the current state"},
    {ErrorCode::kTooLarge, "too_large", 413, "over a configured size limit"},
    {ErrorCode::kInfeasible, "infeasible", 422, "the problem has no feasible answer"},
    {ErrorCode::kUnauthorized, "unauthorized", 401, "no or unknown credentials"},
    {ErrorCode::kForbidden, "forbidden", 403, "credentials not valid for this resource"},
    {ErrorCode::kMethodNotAllowed, "method_not_allowed", 405,
     "HTTP method not served on this route"},
    {ErrorCode::kQueueFull, "queue_full", 503, "the job queue is full"},
    {ErrorCode::kDraining, "draining", 503, "the server is shutting down"},
    {ErrorCode::kRateLimited, "rate_limited", 429, "too many requests or connections"},
    {ErrorCode::kTimeout, "timeout", 408, "the request did not arrive in time"},
    {ErrorCode::kUriTooLong, "uri_too_long", 414, "the request target is too long"},
    {ErrorCode::kHeadersTooLarge, "headers_too_large", 431, "the request head is too large"},
    {ErrorCode::kUnsupportedMediaType, "unsupported_media_type", 415,
     "the body's content type is not one the endpoint reads"},
    {ErrorCode::kUnavailable, "unavailable", 503,
     "a service the server depends on is unreachable; retry"},
    {ErrorCode::kInternal, "internal", 500, "internal error"},
}};

// The table must list every code once, in enum order, so that lookup is an index.
constexpr bool table_in_enum_order() {
  for (std::size_t i = 0; i < kTable.size(); ++i) {
    if (static_cast<std::size_t>(kTable[i].code) != i) return false;
  }
  return static_cast<std::size_t>(ErrorCode::kInternal) + 1 == kTable.size();
}
static_assert(table_in_enum_order(), "error table out of sync with ErrorCode");

std::string compose(const std::string& field, const std::string& message) {
  return field.empty() ? message : field + ": " + message;
}

}  // namespace

const ErrorCodeInfo& error_code_info(ErrorCode code) {
  const auto i = static_cast<std::size_t>(code);
  return i < kTable.size() ? kTable[i] : kTable.back();
}

std::string_view error_code_name(ErrorCode code) { return error_code_info(code).name; }

Error::Error(ErrorCode code, std::string message, std::string field)
    : std::runtime_error(compose(field, message)),
      code_(code),
      message_(std::move(message)),
      field_(std::move(field)) {}

void throw_invalid(const std::string& field, const std::string& message) {
  throw Error(ErrorCode::kInvalidField, message, field);
}

void throw_missing(const std::string& field) {
  throw Error(ErrorCode::kMissingField, "missing required field", field);
}

}  // namespace waverley
