// Running the real `waverley` binary from the CLI tests.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

namespace waverley::cli::testing {

struct CommandRun {
  int status;
  std::string out;
};

// Runs the binary with stderr folded into a file, so that stdout holds the JSON only.
inline CommandRun run(const std::string& args, const std::string& err_file = "/dev/null") {
  const std::string command =
      std::string(WAVERLEY_BIN_DIR) + "/waverley " + args + " 2>" + err_file;
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) out += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace waverley::cli::testing
