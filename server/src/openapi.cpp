// The API description is a document, server/openapi.json, compiled in (cmake/EmbedText.cmake):
// edited as OpenAPI, served as written. Adding a route without an entry fails
// tests/server/openapi_test.cpp, which also checks that the limits it states are protocol's,
// and every answer the server tests receive is validated against it
// (tests/server/openapi_validator.hpp).
#include "waverley/server/openapi.hpp"

#include <string_view>

namespace waverley::server {
namespace detail {
std::string_view openapi_text();  // generated from server/openapi.json
}  // namespace detail

nlohmann::ordered_json openapi_document() {
  return nlohmann::ordered_json::parse(detail::openapi_text());
}

}  // namespace waverley::server
