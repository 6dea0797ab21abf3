// read_json_file: the one place files become JSON, so that every file error looks the same.
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace waverley::protocol {

nlohmann::json read_json_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw Error(ErrorCode::kNotFound, "\"" + path + "\" is a directory, not a JSON file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open \"" + path + "\"");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // what() is "[json.exception.parse_error.101] parse error at line L, column C: ..."; the
    // bracketed id means nothing to a user, the line and column do.
    std::string detail = e.what();
    if (const auto close = detail.find("] ");
        detail.starts_with("[json.") && close != std::string::npos) {
      detail.erase(0, close + 2);
    }
    throw Error(ErrorCode::kParseError, "\"" + path + "\" is not valid JSON: " + detail);
  }
}

}  // namespace waverley::protocol
