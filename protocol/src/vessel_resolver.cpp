// Vessel references in missions: a built-in preset name, else a JSON file.
#include "vessel_presets.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <filesystem>

namespace waverley::protocol {

std::vector<std::string> vessel_preset_names() {
  std::vector<std::string> names;
  for (const auto& preset : detail::vessel_presets()) names.emplace_back(preset.first);
  return names;
}

VesselResolver default_vessel_resolver(std::string base_dir) {
  return [base = std::move(base_dir)](const std::string& ref) -> nlohmann::json {
    // Presets win over files of the same name: "waverley-asv" must mean the same vessel
    // whichever directory the mission is read from.
    for (const auto& [name, text] : detail::vessel_presets()) {
      if (name != ref) continue;
      try {
        return nlohmann::json::parse(text);
      } catch (const nlohmann::json::parse_error& e) {
        throw Error(ErrorCode::kInternal,
                    "built-in vessel preset \"" + ref + "\" is not valid JSON: " + e.what());
      }
    }
    std::filesystem::path file(ref);
    if (file.is_relative()) file = std::filesystem::path(base) / file;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) {
      std::string presets;
      for (const auto& name : vessel_preset_names()) {
        presets += (presets.empty() ? "\"" : ", \"") + name + "\"";
      }
      throw Error(ErrorCode::kNotFound, "unknown vessel \"" + ref + "\": not a built-in preset (" +
                                            presets + ") and no file " + file.string());
    }
    return read_json_file(file.string());
  };
}

}  // namespace waverley::protocol
