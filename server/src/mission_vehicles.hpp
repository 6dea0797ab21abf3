// Which vehicles each mission has, and where its home is. A stored mission never changes, so
// both are parsed from the body once and then served from memory: telemetry and command polls
// arrive at about 1 Hz per vehicle, and a full mission parse per request would be wasted work.
// Private to server/src.
#pragma once

#include "waverley/protocol/geo.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>

namespace waverley::server {

class Store;

struct MissionFacts {
  std::set<std::string> vehicles;
  protocol::LatLon home;  // origin of the mission's local frame
};

class MissionVehicles {
 public:
  explicit MissionVehicles(Store& store) : store_(store) {}

  // Throws kNotFound for an unknown mission or a vehicle the mission does not include.
  std::shared_ptr<const MissionFacts> require(const std::string& mission,
                                              const std::string& vehicle);

 private:
  Store& store_;
  std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const MissionFacts>> cache_;
};

}  // namespace waverley::server
