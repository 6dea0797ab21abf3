// The one error shape on the wire: {"error": {"code", "message", "field"}}, with the code's wire
// name and HTTP status taken from the product's single table (protocol/error.hpp).
#pragma once

#include "waverley/protocol/error.hpp"

#include <nlohmann/json.hpp>

#include <string>

namespace waverley::server {

nlohmann::json error_json(ErrorCode code, const std::string& message,
                          const std::string& field = {});
nlohmann::json error_json(const Error& e);
int http_status(ErrorCode code);

}  // namespace waverley::server
