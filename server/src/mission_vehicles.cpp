#include "mission_vehicles.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/server/missions.hpp"
#include "waverley/server/store.hpp"

namespace waverley::server {

std::shared_ptr<const MissionFacts> MissionVehicles::require(const std::string& mission,
                                                             const std::string& vehicle) {
  std::shared_ptr<const MissionFacts> facts;
  {
    std::lock_guard lock(mutex_);
    if (auto it = cache_.find(mission); it != cache_.end()) facts = it->second;
  }
  if (!facts) {
    const auto record = store_.mission(mission);
    if (!record) throw Error(ErrorCode::kNotFound, "no mission " + mission);
    const protocol::Mission parsed = parse_mission_body(record->body);
    auto fresh = std::make_shared<MissionFacts>();
    for (const auto& v : parsed.vehicles) fresh->vehicles.insert(v.id);
    fresh->home = parsed.home_geo;
    facts = fresh;
    std::lock_guard lock(mutex_);
    cache_.emplace(mission, facts);
  }
  if (!facts->vehicles.contains(vehicle)) {
    throw Error(ErrorCode::kNotFound, "mission " + mission + " has no vehicle " + vehicle);
  }
  return facts;
}

}  // namespace waverley::server
