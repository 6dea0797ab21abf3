#include "vessel_profiles.hpp"

#include "waverley/protocol/error.hpp"

#include "database.hpp"

namespace waverley::server {
namespace {

VesselProfile read_profile(const Statement& s) {
  return {s.text(0), s.text(1), s.text(2), s.integer(3)};
}

}  // namespace

VesselProfiles::VesselProfiles(Database& db) : db_(db) {}

bool VesselProfiles::put(const VesselProfile& p, std::size_t max_profiles) {
  std::lock_guard lock(db_.mutex());
  {
    Statement existing(db_, "SELECT body FROM vessels WHERE name = ?");
    existing.bind(1, p.name);
    if (existing.step()) {
      if (existing.text(0) == p.body) return false;
      throw Error(ErrorCode::kConflict,
                  "a different vessel profile \"" + p.name +
                      "\" is stored already; profiles never change (missions are pinned to "
                      "them): post this one under another name",
                  "?name");
    }
  }
  Statement count(db_, "SELECT COUNT(*) FROM vessels");
  if (count.step() && static_cast<std::size_t>(count.integer(0)) >= max_profiles) {
    throw Error(ErrorCode::kTooLarge,
                "vessel profile count at the server's limit of " + std::to_string(max_profiles));
  }
  count.finish();
  Statement s(db_, "INSERT INTO vessels (name, description, body, created) VALUES (?,?,?,?)");
  s.bind(1, p.name).bind(2, p.description).bind(3, p.body).bind(4, p.created);
  s.step();
  return true;
}

std::optional<VesselProfile> VesselProfiles::get(const std::string& name) {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT name, description, body, created FROM vessels WHERE name = ?");
  s.bind(1, name);
  if (!s.step()) return std::nullopt;
  return read_profile(s);
}

std::vector<VesselProfile> VesselProfiles::list() {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT name, description, '', created FROM vessels ORDER BY name");
  std::vector<VesselProfile> out;
  while (s.step()) out.push_back(read_profile(s));
  return out;
}

std::size_t VesselProfiles::count() {
  std::lock_guard lock(db_.mutex());
  Statement s(db_, "SELECT COUNT(*) FROM vessels");
  return s.step() ? static_cast<std::size_t>(s.integer(0)) : 0;
}

std::optional<nlohmann::json> VesselProfiles::document(const std::string& name) {
  const auto profile = get(name);
  if (!profile) return std::nullopt;
  return nlohmann::json::parse(profile->body);
}

}  // namespace waverley::server
