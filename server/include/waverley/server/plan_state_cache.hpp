// Planning states (scenario matrices and solver problems, planner/replan.hpp) kept in memory
// for replans, per mission, least recently used first out. Filled by the planning job when it
// finishes; a replan that misses (evicted, or the server restarted) rebuilds the state from the
// stored mission body, which is deterministic. Also hands out the per-mission lock that
// serialises a mission's replans (replans of different missions run in parallel).
#pragma once

#include "waverley/planner/replan.hpp"
#include "waverley/protocol/mission.hpp"

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace waverley::server {

struct MissionPlanning {
  std::shared_ptr<const protocol::Mission> mission;
  std::shared_ptr<planner::PlanState> state;
};

class PlanStateCache {
 public:
  // At most `max_missions` states, and at most `max_bytes` of matrices over all of them (the
  // newest state is kept whatever its size).
  explicit PlanStateCache(std::size_t max_missions = 4,
                          std::size_t max_bytes = std::size_t{1} << 30);

  // Inserts or replaces the mission's state (also after a state grew: groups are built lazily).
  void put(const std::string& id, MissionPlanning planning);
  // The state, marked most recently used; nothing when absent.
  std::optional<MissionPlanning> get(const std::string& id);
  std::size_t size() const;

  // The mutex serialising replans of mission `id`; the same object for as long as anyone
  // holds it, whatever the cache evicts meanwhile.
  std::shared_ptr<std::mutex> mission_lock(const std::string& id);

 private:
  struct Entry {
    MissionPlanning planning;
    std::size_t bytes = 0;
    std::list<std::string>::iterator lru;
  };
  void evict();

  std::size_t max_missions_, max_bytes_;
  mutable std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  std::list<std::string> lru_;  // front: most recently used
  std::size_t bytes_ = 0;
  std::map<std::string, std::weak_ptr<std::mutex>> locks_;
};

}  // namespace waverley::server
