// Replan request bodies (POST .../replan; protocol::parse_replan_request), validated against a
// fixed mission with a few tasks so that task ids can match.
#include "fuzz_support.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/replan.hpp"

namespace {

using namespace waverley;

const protocol::Mission& mission() {
  static const protocol::Mission m = [] {
    protocol::MissionParseOptions options;
    options.resolve_vessel = protocol::default_vessel_resolver("/nonexistent");
    return protocol::parse_mission(nlohmann::json::parse(R"({
      "version": 1, "home": {"lat": -41.431043, "lon": 147.188485},
      "vehicles": [{"id": "asv-1", "vessel": "waverley-asv", "budget_j": 150000}],
      "tasks": [{"id": "t1", "position": {"east_m": 100, "north_m": 50}, "reward": 5},
                {"id": "t2", "position": {"east_m": -80, "north_m": 120}, "reward": 3},
                {"id": "3", "position": {"east_m": 20, "north_m": -60}, "reward": 1,
                 "kind": "hold", "hold_s": 30}]})"),
                                   options);
  }();
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const protocol::Mission& m = mission();
  fuzz::expect_error_or_success([&] {
    const nlohmann::json j = protocol::parse_json_text(fuzz::as_text(data, size), "request body");
    protocol::parse_replan_request(j, m);
  });
  return 0;
}
