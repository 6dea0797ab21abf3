// Replan requests and their answers (issue 4: idempotent on request_id), in table `replans` of
// the shared database, keyed (mission, vehicle, request_id). A replan's new plan version and its
// answer are written in one transaction, so that a crash can never leave a plan version whose
// request would be replanned a second time on retry, nor an answer naming a missing version.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <utility>

namespace waverley::server {

class Database;

struct StoredReplan {
  std::string request;  // canonical JSON of the request body
  std::string answer;   // the response body
  int plan_version = 0;
};

class ReplanStore {
 public:
  explicit ReplanStore(Database& db);  // creates the table if needed

  std::optional<StoredReplan> find(const std::string& mission, const std::string& vehicle,
                                   const std::string& request_id);

  // In one transaction: picks the mission's next plan version v, calls build(v) for the plan
  // JSON and the answer, and stores both. Throws what build throws (nothing is stored then).
  using Build = std::function<std::pair<std::string, std::string>(int version)>;
  StoredReplan commit(const std::string& mission, const std::string& vehicle,
                      const std::string& request_id, const std::string& request,
                      const Build& build);

 private:
  Database& db_;
};

}  // namespace waverley::server
