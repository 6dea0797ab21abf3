// Running the real `waverley` binaries from the CLI tests.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace waverley::cli::testing {

struct CommandRun {
  int status = -1;  // exit code, -1 when the process did not exit normally
  std::string out;  // stdout (the JSON document, for most commands)
  std::string err;  // stderr (progress, events, error messages)
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// Runs the binary (`waverley`, or another of the build's, e.g. `waverley-bench`) with stderr
// folded into a file of its own, so that stdout holds the JSON only.
inline CommandRun run(const std::string& args, const std::string& binary = "waverley") {
  static std::atomic<int> counter{0};
  const std::filesystem::path err_path =
      std::filesystem::temp_directory_path() / ("waverley_cli_test_" + std::to_string(::getpid()) +
                                                "_" + std::to_string(counter++) + ".err");
  const std::string command =
      std::string(WAVERLEY_BIN_DIR) + "/" + binary + " " + args + " 2>" + err_path.string();
  CommandRun r;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return r;
  std::array<char, 4096> buffer{};
  std::size_t n = 0;
  while ((n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    r.out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = slurp(err_path.string());
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace waverley::cli::testing
