#include "solve_instance.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "waverley/planner/solve_json.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/solver/instance.hpp"

namespace waverley::cli {

solver::Problem load_solve_instance(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open instance file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const bool is_json = path.size() >= 5 && path.compare(path.size() - 5, 5, ".json") == 0;
  if (is_json) return planner::parse_matrix_instance(text, "'" + path + "'");
  std::istringstream stream(text);
  try {
    // A Chao file starts with "n"; the OP format starts with a number.
    const auto first = text.find_first_not_of(" \t\r\n");
    if (first != std::string::npos && text[first] != 'n') return solver::ReadOrienteering(stream);
    return solver::ReadChaoTop(stream);
  } catch (const std::invalid_argument& e) {
    throw Error(ErrorCode::kParseError, path + ": " + e.what());
  }
}

}  // namespace waverley::cli
