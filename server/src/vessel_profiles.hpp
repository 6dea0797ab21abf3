// Stored vessel profiles (POST /v1/vessels), in table `vessels` of the shared database: a vessel
// document under a name, validated by protocol's parser before it gets here and stored in its
// canonical form. A profile never changes once stored (posting the same name again with the
// same vessel is a no-op, with another one a conflict): a mission that named it is pinned to
// it, and every planning state rebuilt from that mission sees the same vessel. Missions submitted
// to the server name a profile in vehicles[].vessel as they name a preset; the server inlines it
// into the stored mission (missions.cpp). Private to server/src.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace waverley::server {

class Database;

struct VesselProfile {
  std::string name;
  std::string description;
  std::string body;          // canonical vessel JSON (protocol::to_json)
  std::int64_t created = 0;  // unix seconds
};

class VesselProfiles {
 public:
  explicit VesselProfiles(Database& db);  // creates the table if needed

  // Stores the profile; false when the same name already holds the same body (nothing
  // changes). Throws Error(kConflict) when it holds another one, Error(kTooLarge) when
  // `max_profiles` are stored already.
  bool put(const VesselProfile& profile, std::size_t max_profiles);
  std::optional<VesselProfile> get(const std::string& name);
  std::vector<VesselProfile> list();  // by name, without their bodies
  std::size_t count();

  // The stored vessel document of `name`, for mission parsing; nothing when there is none.
  std::optional<nlohmann::json> document(const std::string& name);

 private:
  Database& db_;
};

}  // namespace waverley::server
