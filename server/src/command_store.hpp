// Operator commands, durable in the server's SQLite file (table `commands`, created on first
// use): (mission, vehicle, seq) -> the validated command, seq counting from 1 per mission and
// vehicle so that a vehicle polls with ?after= the last seq it has seen and gets each command
// once, also across server restarts. Private to server/src.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace waverley::server {

class Database;

class CommandStore {
 public:
  explicit CommandStore(Database& db);

  // Stores the command under the next seq in one transaction and returns it as served:
  // the command's fields plus "seq" and "created_at" (unix seconds).
  nlohmann::json append(const std::string& mission, const std::string& vehicle,
                        const nlohmann::json& command);

  // Commands with seq > after, ascending, at most `limit` (as append() returns them); `more`
  // is set when further ones follow.
  std::vector<nlohmann::json> after(const std::string& mission, const std::string& vehicle,
                                    std::int64_t after, std::size_t limit, bool& more);

 private:
  Database& db_;
};

}  // namespace waverley::server
