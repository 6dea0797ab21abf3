// TOP instance files: every input goes through the three readers, the Chao TOP and the
// Tsiligirides / Chao OP text formats (solver::ReadChaoTop, ReadOrienteering: errors are
// std::invalid_argument, as documented) and the matrix JSON (planner::parse_matrix_instance:
// waverley::Error), as `waverley solve` and POST /v1/solve read them.
#include "fuzz_support.hpp"
#include "waverley/planner/solve_json.hpp"
#include "waverley/solver/instance.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace {

template <typename Reader>
void read_text(const std::string& text, Reader reader) {
  std::istringstream in(text);
  try {
    reader(in);
  } catch (const std::invalid_argument&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace waverley;
  const std::string text(fuzz::as_text(data, size));
  read_text(text, solver::ReadChaoTop);
  read_text(text, solver::ReadOrienteering);
  fuzz::expect_error_or_success([&] { planner::parse_matrix_instance(text, "fuzz input"); });
  return 0;
}
