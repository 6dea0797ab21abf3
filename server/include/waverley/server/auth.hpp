// Bearer-token authentication from a tokens file. Roles: "operator" (everything), "viewer" (reads
// what an operator reads, changes nothing: the people on the shore who watch) and "vehicle"
// (bound to one vehicle id). Tokens are compared in constant time and never logged.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

enum class Role { kOperator, kViewer, kVehicle };

struct Principal {
  Role role = Role::kOperator;
  std::string vehicle;  // only for Role::kVehicle
};

struct TokenEntry {
  std::string token;
  Principal principal;
};

// Shorter tokens are refused: they are guessable over a long-lived link.
inline constexpr std::size_t kMinTokenLength = 16;

class TokenTable {
 public:
  TokenTable() = default;
  explicit TokenTable(std::vector<TokenEntry> entries) : entries_(std::move(entries)) {}

  // The principal for an `Authorization` header value ("Bearer <token>"), or nothing.
  std::optional<Principal> authenticate(const std::string& authorization_header) const;

 private:
  std::vector<TokenEntry> entries_;
};

// Reads {"tokens": [{"token", "role", "vehicle"?}]}; throws waverley::Error (field = JSON
// pointer) for a missing file, bad JSON, a short token, an unknown role or a duplicate token.
TokenTable load_tokens_file(const std::string& path);
TokenTable parse_tokens(const std::string& json_text);

// Compares without an early exit so that timing does not reveal a matching prefix.
bool constant_time_equal(const std::string& a, const std::string& b);

}  // namespace waverley::server
