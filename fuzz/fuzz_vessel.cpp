// Vessel files (protocol::parse_vessel, as the CLI's --vessel and the server's vessel upload read
// them). An accepted vessel must read back from its own to_json.
#include "fuzz_support.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace waverley;
  fuzz::expect_error_or_success([&] {
    const nlohmann::json j = protocol::parse_json_text(fuzz::as_text(data, size), "fuzz input");
    const protocol::Vessel vessel = protocol::parse_vessel(j, "fuzz.json");
    try {
      protocol::parse_vessel(protocol::to_json(vessel));
    } catch (const Error&) {
      std::abort();  // our own output refused
    }
  });
  return 0;
}
