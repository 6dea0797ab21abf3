#include "command_store.hpp"

#include "database.hpp"
#include "waverley/server/json_text.hpp"

#include <chrono>
#include <exception>
#include <mutex>

namespace waverley::server {
namespace {

nlohmann::json served(const std::string& body, std::int64_t seq, std::int64_t created_at) {
  nlohmann::json j = nlohmann::json::parse(body);
  j["seq"] = seq;
  j["created_at"] = created_at;
  return j;
}

}  // namespace

CommandStore::CommandStore(Database& db) : db_(db) {}

nlohmann::json CommandStore::append(const std::string& mission, const std::string& vehicle,
                                    const nlohmann::json& command) {
  const std::string body = json_text(command);
  const std::int64_t now = unix_seconds_now();
  std::lock_guard lock(db_.mutex());
  // Next seq and insert in one transaction: two operators posting at once get 1 and 2.
  Transaction transaction(db_, "commands/" + mission + "/" + vehicle);
  std::int64_t seq = 0;
  {
    Statement s(db_,
                "SELECT COALESCE(MAX(seq), 0) + 1 FROM commands WHERE mission = ? AND vehicle = ?");
    s.bind(1, mission).bind(2, vehicle);
    if (!s.step()) db_.fail("next command seq");
    seq = s.integer(0);
  }
  {
    Statement s(db_,
                "INSERT INTO commands (mission, vehicle, seq, body, created_at)"
                " VALUES (?, ?, ?, ?, ?)");
    s.bind(1, mission).bind(2, vehicle).bind(3, seq).bind(4, body).bind(5, now);
    s.step();
  }
  transaction.commit();
  return served(body, seq, now);
}

std::vector<nlohmann::json> CommandStore::after(const std::string& mission,
                                                const std::string& vehicle, std::int64_t after,
                                                std::size_t limit, bool& more) {
  std::vector<nlohmann::json> out;
  more = false;
  std::lock_guard lock(db_.mutex());
  Statement s(db_,
              "SELECT seq, body, created_at FROM commands WHERE mission = ? AND vehicle = ?"
              " AND seq > ? ORDER BY seq LIMIT ?");
  s.bind(1, mission).bind(2, vehicle).bind(3, after).bind(4, static_cast<std::int64_t>(limit) + 1);
  while (s.step()) {
    if (out.size() == limit) {
      more = true;
      break;
    }
    out.push_back(served(s.text(1), s.integer(0), s.integer(2)));
  }
  return out;
}

}  // namespace waverley::server
