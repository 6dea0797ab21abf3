// Outcome campaigns (POST /v1/campaigns), durable in the server's SQLite file: table `campaigns`
// (the validated request with every mission inlined, a small info document for status answers,
// status, error, times) and `campaign_outputs` (campaign, name -> summary.json, runs.csv and
// the SVG plots), both created on first use, so a database made by an older server simply
// gains them. Outputs are written in the transaction that marks the campaign done. Private to
// server/src.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

class Database;

struct CampaignRecord {
  std::string id;
  std::string info;    // JSON: {"missions": [names], "policies": [...], "runs": N}
  std::string status;  // queued | running | done | failed
  std::string error;   // the error document of a failed campaign, else empty
  std::int64_t runs_total = 0;
  std::int64_t created = 0;  // unix seconds
  std::optional<std::int64_t> finished;
};

class CampaignStore {
 public:
  explicit CampaignStore(Database& db);

  void insert(const CampaignRecord& record, const std::string& request);
  // Any status but done (which finish_done writes with its outputs); `finished` for failed.
  void set_status(const std::string& id, const std::string& status, const std::string& error,
                  std::optional<std::int64_t> finished);
  // The outputs and status done, in one transaction.
  void finish_done(const std::string& id, const std::map<std::string, std::string>& outputs,
                   std::int64_t finished);

  std::optional<CampaignRecord> record(const std::string& id);
  std::optional<std::string> request(const std::string& id);
  std::vector<CampaignRecord> all();  // newest first
  // Ids left queued or running by an earlier process, oldest first.
  std::vector<std::string> unfinished();

  std::optional<std::string> output(const std::string& id, const std::string& name);
  std::vector<std::string> output_names(const std::string& id);

 private:
  Database& db_;
};

}  // namespace waverley::server
