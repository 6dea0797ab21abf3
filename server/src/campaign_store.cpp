#include "campaign_store.hpp"

#include "sqlite.hpp"

#include <mutex>

namespace waverley::server {
namespace {

constexpr const char* kRecordColumns =
    "id, info, status, error, runs_total, created, finished FROM campaigns";

CampaignRecord read_record(const Statement& s) {
  CampaignRecord r{s.text(0), s.text(1), s.text(2), s.text(3), s.integer(4), s.integer(5), {}};
  if (!s.is_null(6)) r.finished = s.integer(6);
  return r;
}

}  // namespace

CampaignStore::CampaignStore(Database& db) : db_(db) {
  db_.create_table(
      "CREATE TABLE IF NOT EXISTS campaigns ("
      " id TEXT PRIMARY KEY, request TEXT NOT NULL, info TEXT NOT NULL, status TEXT NOT NULL,"
      " error TEXT NOT NULL DEFAULT '', runs_total INTEGER NOT NULL, created INTEGER NOT NULL,"
      " finished INTEGER)");
  db_.create_table(
      "CREATE TABLE IF NOT EXISTS campaign_outputs ("
      " campaign_id TEXT NOT NULL REFERENCES campaigns(id), name TEXT NOT NULL,"
      " body TEXT NOT NULL, PRIMARY KEY (campaign_id, name)) WITHOUT ROWID");
}

void CampaignStore::insert(const CampaignRecord& r, const std::string& request) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_,
              "INSERT INTO campaigns (id, request, info, status, error, runs_total, created)"
              " VALUES (?, ?, ?, ?, ?, ?, ?)");
  s.bind(1, r.id).bind(2, request).bind(3, r.info).bind(4, r.status).bind(5, r.error);
  s.bind(6, r.runs_total).bind(7, r.created);
  s.step();
}

void CampaignStore::set_status(const std::string& id, const std::string& status,
                               const std::string& error, std::optional<std::int64_t> finished) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "UPDATE campaigns SET status = ?, error = ?, finished = ? WHERE id = ?");
  s.bind(1, status).bind(2, error);
  if (finished) s.bind(3, *finished);  // unbound stays NULL
  s.bind(4, id);
  s.step();
}

void CampaignStore::finish_done(const std::string& id,
                                const std::map<std::string, std::string>& outputs,
                                std::int64_t finished) {
  std::lock_guard lock(db_.mutex());
  Transaction transaction(db_);
  for (const auto& [name, body] : outputs) {
    Statement s(db_,
                "INSERT OR REPLACE INTO campaign_outputs (campaign_id, name, body) VALUES (?,?,?)");
    s.bind(1, id).bind(2, name).bind(3, body);
    s.step();
  }
  {
    Statement s(db_, "UPDATE campaigns SET status = 'done', error = '', finished = ? WHERE id = ?");
    s.bind(1, finished).bind(2, id);
    s.step();
  }
  transaction.commit();
}

std::optional<CampaignRecord> CampaignStore::record(const std::string& id) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, (std::string("SELECT ") + kRecordColumns + " WHERE id = ?").c_str());
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return read_record(s);
}

std::optional<std::string> CampaignStore::request(const std::string& id) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT request FROM campaigns WHERE id = ?");
  s.bind(1, id);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

std::vector<CampaignRecord> CampaignStore::all() {
  std::lock_guard lock(db_.mutex());
  Statement s(
      db_,
      (std::string("SELECT ") + kRecordColumns + " ORDER BY created DESC, rowid DESC").c_str());
  std::vector<CampaignRecord> out;
  while (s.step()) out.push_back(read_record(s));
  return out;
}

std::vector<std::string> CampaignStore::unfinished() {
  std::lock_guard lock(db_.mutex());
  Statement s(db_,
              "SELECT id FROM campaigns WHERE status IN ('queued', 'running')"
              " ORDER BY created, rowid");
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

std::optional<std::string> CampaignStore::output(const std::string& id, const std::string& name) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT body FROM campaign_outputs WHERE campaign_id = ? AND name = ?");
  s.bind(1, id).bind(2, name);
  if (!s.step()) return std::nullopt;
  return s.text(0);
}

std::vector<std::string> CampaignStore::output_names(const std::string& id) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT name FROM campaign_outputs WHERE campaign_id = ? ORDER BY name");
  s.bind(1, id);
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

}  // namespace waverley::server
