#include "campaign_store.hpp"

#include "database.hpp"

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

CampaignStore::CampaignStore(Database& db) : db_(db) {}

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

bool CampaignStore::finish_done(const std::string& id, const std::string& replica,
                                const std::map<std::string, std::string>& outputs,
                                std::int64_t finished) {
  std::lock_guard lock(db_.mutex());
  Transaction transaction(db_);
  {
    // Only while the replica still holds the campaign (a takeover flies it again anyway).
    Statement s(db_,
                "UPDATE campaigns SET status = 'done', error = '', finished = ? WHERE id = ?"
                " AND claimed_by = ? AND status = 'running'");
    s.bind(1, finished).bind(2, id).bind(3, replica);
    s.step();
    if (s.changes() != 1) return false;
  }
  for (const auto& [name, body] : outputs) {
    Statement s(db_,
                "INSERT INTO campaign_outputs (campaign_id, name, body) VALUES (?,?,?)"
                " ON CONFLICT (campaign_id, name) DO UPDATE SET body = excluded.body");
    s.bind(1, id).bind(2, name).bind(3, body);
    s.step();
  }
  transaction.commit();
  return true;
}

std::optional<CampaignRecord> CampaignStore::record(const std::string& id) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, std::string("SELECT ") + kRecordColumns + " WHERE id = ?");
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
  Statement s(db_, std::string("SELECT ") + kRecordColumns + " ORDER BY created DESC, " +
                       db_.insertion_order() + " DESC");
  std::vector<CampaignRecord> out;
  while (s.step()) out.push_back(read_record(s));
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
