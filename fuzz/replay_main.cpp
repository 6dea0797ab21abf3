// The main of a harness outside libFuzzer: runs every file of the given directories (and any
// plain files given) through LLVMFuzzerTestOneInput once, so that the corpus is a regression
// test (ctest fuzz_replay.*). A crash or sanitizer report ends the process; an exception that
// escapes the harness is reported with the file's name. WAVERLEY_REPLAY_VERBOSE=1 prints each
// file before it runs, to find the one that crashed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

std::vector<std::uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg)) {
        if (entry.is_regular_file()) files.push_back(entry.path());
      }
    } else if (fs::is_regular_file(arg)) {
      files.push_back(arg);
    } else {
      std::fprintf(stderr, "replay: %s: no such file or directory\n", argv[i]);
      return 2;
    }
  }
  // An empty corpus would pass without testing anything: a wrong path, not a success.
  if (files.empty()) {
    std::fprintf(stderr, "replay: no inputs (usage: %s CORPUS_DIR|FILE...)\n", argv[0]);
    return 2;
  }
  std::sort(files.begin(), files.end());
  const char* verbose_env = std::getenv("WAVERLEY_REPLAY_VERBOSE");
  const bool verbose =
      verbose_env != nullptr && std::string(verbose_env) != "" && std::string(verbose_env) != "0";
  for (const auto& file : files) {
    if (verbose) std::fprintf(stderr, "replay: %s\n", file.c_str());
    const std::vector<std::uint8_t> bytes = read_bytes(file);
    try {
      LLVMFuzzerTestOneInput(bytes.data(), bytes.size());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "replay: %s: uncaught exception: %s\n", file.c_str(), e.what());
      return 1;
    } catch (...) {
      std::fprintf(stderr, "replay: %s: uncaught non-standard exception\n", file.c_str());
      return 1;
    }
  }
  std::printf("replayed %zu inputs\n", files.size());
  return 0;
}
