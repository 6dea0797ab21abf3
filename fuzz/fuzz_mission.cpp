// Mission documents, native JSON and GeoJSON (protocol::parse_mission, as the CLI and the server
// read them). An accepted mission must also read back from its own to_json and to_geojson: the
// header promises parse_mission(to_json(m)) reproduces m, so a refusal there is a finding.
#include "fuzz_support.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace {

using namespace waverley;

// Presets only: the default resolver would also open any path the input names (/dev/stdin...).
nlohmann::json preset_only(const std::string& ref) {
  const auto names = protocol::vessel_preset_names();
  if (std::find(names.begin(), names.end(), ref) == names.end()) {
    throw Error(ErrorCode::kNotFound, "fuzz: only presets resolve", "");
  }
  return protocol::default_vessel_resolver("/nonexistent")(ref);
}

const protocol::MissionParseOptions& options() {
  static const protocol::MissionParseOptions o = [] {
    protocol::MissionParseOptions opts;
    opts.resolve_vessel = preset_only;
    opts.default_vessel = protocol::parse_vessel(preset_only("waverley-asv"));
    return opts;
  }();
  return o;
}

void reads_back(const nlohmann::json& document) {
  try {
    protocol::parse_mission(document, options());
  } catch (const Error&) {
    std::abort();  // our own output refused
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::expect_error_or_success([&] {
    const nlohmann::json j = protocol::parse_json_text(fuzz::as_text(data, size), "fuzz input");
    const protocol::Mission mission = protocol::parse_mission(j, options());
    reads_back(protocol::to_json(mission));
    reads_back(protocol::to_geojson(mission));
  });
  return 0;
}
