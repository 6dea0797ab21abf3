#include "waverley/server/error_json.hpp"

namespace waverley::server {

nlohmann::json error_json(ErrorCode code, const std::string& message, const std::string& field) {
  return {{"error",
           {{"code", std::string(error_code_info(code).name)},
            {"message", message},
            {"field", field}}}};
}

nlohmann::json error_json(const Error& e) { return error_json(e.code(), e.message(), e.field()); }

int http_status(ErrorCode code) { return error_code_info(code).http_status; }

}  // namespace waverley::server
