// Outcome campaigns (POST /v1/campaigns), durable in the server's database: table `campaigns`
// (the validated request with every mission inlined, a small info document for status answers,
// status, error, times) and `campaign_outputs` (campaign, name -> summary.json, runs.csv and
// the SVG plots) (schema.cpp). Outputs are written in the transaction that marks the campaign
// done. The campaign's job is claimed through the Store (JobKind::kCampaign). Private to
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
  // The outputs and status done, in one transaction, if `replica` still holds the campaign's
  // job; false (nothing written) when another replica took it over.
  bool finish_done(const std::string& id, const std::string& replica,
                   const std::map<std::string, std::string>& outputs, std::int64_t finished);

  std::optional<CampaignRecord> record(const std::string& id);
  std::optional<std::string> request(const std::string& id);
  std::vector<CampaignRecord> all();  // newest first

  std::optional<std::string> output(const std::string& id, const std::string& name);
  std::vector<std::string> output_names(const std::string& id);

 private:
  Database& db_;
};

}  // namespace waverley::server
