// Telemetry batch bodies (POST .../telemetry; protocol::parse_telemetry_batch), any JSON value:
// the parser is a library function and must not rely on the server checking for an object.
#include "fuzz_support.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/protocol/telemetry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace waverley;
  fuzz::expect_error_or_success([&] {
    const nlohmann::json j = protocol::parse_json_text(fuzz::as_text(data, size), "request body");
    protocol::parse_telemetry_batch(j);
  });
  return 0;
}
