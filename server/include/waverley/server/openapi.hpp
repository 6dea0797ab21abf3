// The OpenAPI 3.1 description of every endpoint the server serves (GET /openapi.json). One
// place: the document server/openapi.json, compiled in. A test checks that its operations are
// exactly Server::routes(), in both directions.
#pragma once

#include <nlohmann/json.hpp>

namespace waverley::server {

nlohmann::ordered_json openapi_document();

}  // namespace waverley::server
