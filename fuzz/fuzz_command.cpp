// Operator command bodies (POST .../commands; protocol::parse_command), then the vehicle's
// reading of the stored form (protocol::read_command), which must accept what the server stores.
#include "fuzz_support.hpp"
#include "waverley/protocol/command.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <cstdlib>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace waverley;
  // The home of the example missions (the trial site).
  const protocol::LatLon home{-41.431043, 147.188485};
  fuzz::expect_error_or_success([&] {
    const nlohmann::json j = protocol::parse_json_text(fuzz::as_text(data, size), "request body");
    nlohmann::json stored = protocol::parse_command(j, home);
    stored["seq"] = 1;  // as the server adds
    try {
      if (!protocol::read_command(stored).command) std::abort();  // a known command unknown
    } catch (const Error&) {
      std::abort();  // the vehicle refuses what the server stored
    }
  });
  return 0;
}
