#include "waverley/server/auth.hpp"

#include "waverley/protocol/error.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <sstream>

namespace waverley::server {

bool constant_time_equal(const std::string& a, const std::string& b) {
  // Lengths are not secret (all tokens are >= 16 chars); the contents are.
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  }
  return diff == 0;
}

std::optional<Principal> TokenTable::authenticate(const std::string& header) const {
  static const std::string kPrefix = "Bearer ";
  if (header.size() <= kPrefix.size() || header.compare(0, kPrefix.size(), kPrefix) != 0) {
    return std::nullopt;
  }
  const std::string presented = header.substr(kPrefix.size());
  // Check every entry (no early return) so the position of a match is not observable.
  std::optional<Principal> found;
  for (const auto& e : entries_) {
    if (constant_time_equal(presented, e.token) && !found) found = e.principal;
  }
  return found;
}

TokenTable parse_tokens(const std::string& json_text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::parse_error& e) {
    throw Error(ErrorCode::kParseError, std::string("tokens file is not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("tokens") || !j["tokens"].is_array()) {
    throw_invalid("/tokens", "expected an object with a \"tokens\" array");
  }
  std::vector<TokenEntry> entries;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < j["tokens"].size(); ++i) {
    const auto& t = j["tokens"][i];
    const std::string at = "/tokens/" + std::to_string(i);
    if (!t.is_object()) throw_invalid(at, "expected an object");
    if (!t.contains("token") || !t["token"].is_string()) throw_missing(at + "/token");
    if (!t.contains("role") || !t["role"].is_string()) throw_missing(at + "/role");
    TokenEntry e;
    e.token = t["token"].get<std::string>();
    // The message never quotes the token itself: it may be a real secret.
    if (e.token.size() < kMinTokenLength) {
      throw_invalid(at + "/token",
                    "tokens must be at least " + std::to_string(kMinTokenLength) + " characters");
    }
    if (!seen.insert(e.token).second) throw_invalid(at + "/token", "duplicate token");
    const std::string role = t["role"].get<std::string>();
    if (role == "operator" || role == "viewer") {
      e.principal.role = role == "operator" ? Role::kOperator : Role::kViewer;
      if (t.contains("vehicle")) throw_invalid(at + "/vehicle", "only vehicle tokens name one");
    } else if (role == "vehicle") {
      e.principal.role = Role::kVehicle;
      if (!t.contains("vehicle") || !t["vehicle"].is_string() ||
          t["vehicle"].get<std::string>().empty()) {
        throw_missing(at + "/vehicle");
      }
      e.principal.vehicle = t["vehicle"].get<std::string>();
    } else {
      throw_invalid(at + "/role", "expected \"operator\", \"viewer\" or \"vehicle\"");
    }
    for (const auto& [key, value] : t.items()) {
      if (key != "token" && key != "role" && key != "vehicle") {
        throw_invalid(at + "/" + key, "unknown key");
      }
    }
    entries.push_back(std::move(e));
  }
  if (entries.empty()) throw_invalid("/tokens", "no tokens: nobody could use the server");
  return TokenTable(std::move(entries));
}

TokenTable load_tokens_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open tokens file " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parse_tokens(ss.str());
  } catch (const Error& e) {
    throw Error(e.code(), path + ": " + e.message(), e.field());
  }
}

}  // namespace waverley::server
