// Replan requests and their answers (issue 4: idempotent on request_id), in table `replans` of
// the shared database, keyed (mission, vehicle, request_id). A replan's new plan version and its
// answer are written in one transaction, so that a crash can never leave a plan version whose
// request would be replanned a second time on retry, nor an answer naming a missing version.
#pragma once

#include "waverley/server/store.hpp"

#include <cstdint>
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
  bool replayed = false;  // found stored (the request_id answered already), not made now
};

class ReplanStore {
 public:
  // Creates the table if needed. Each commit also deletes what `retention` no longer keeps of
  // the mission's plan versions and the vehicle's replans (a bounded batch, same transaction).
  explicit ReplanStore(Database& db, RetentionPolicy retention = {});

  std::optional<StoredReplan> find(const std::string& mission, const std::string& vehicle,
                                   const std::string& request_id);

  // In one transaction holding the mission's plan lock: if the request_id has an answer by
  // now (another replica's), that answer (replayed); if the mission's latest version is no
  // longer `base_version` (another replan came first), nothing: the caller prepares again on
  // the new one. Otherwise the next version v = base_version + 1: calls build(v) for the plan
  // JSON and the answer and stores both. Throws what build throws (nothing is stored then).
  using Build = std::function<std::pair<std::string, std::string>(int version)>;
  std::optional<StoredReplan> commit(const std::string& mission, const std::string& vehicle,
                                     const std::string& request_id, const std::string& request,
                                     int base_version, const Build& build);

 private:
  // Rows deleted per table and commit at most: a commit after a lowered retention catches up
  // within a few replans without one of them paying for the whole backlog.
  static constexpr std::int64_t kPruneBatch = 256;
  // Every kReclaimEvery commits, free pages beyond kKeepFreePages (4 KiB each) go back to the
  // file system, at most kReclaimPages at a time.
  static constexpr std::uint64_t kReclaimEvery = 64;
  static constexpr std::int64_t kKeepFreePages = 1024;
  static constexpr std::int64_t kReclaimPages = 2048;

  void prune(const std::string& mission, const std::string& vehicle, int version);
  std::optional<StoredReplan> find_locked(const std::string& mission, const std::string& vehicle,
                                          const std::string& request_id);

  Database& db_;
  RetentionPolicy retention_;
  std::uint64_t commits_ = 0;  // under the database mutex
};

}  // namespace waverley::server
