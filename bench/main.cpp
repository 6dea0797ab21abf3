#include "bench_commands.hpp"
#include "waverley/protocol/command_line.hpp"

#include <algorithm>
#include <exception>
#include <iostream>

namespace waverley::bench {
std::vector<BenchEntry>& bench_registry() {
  static std::vector<BenchEntry> registry;
  return registry;
}
}  // namespace waverley::bench

int main(int argc, char** argv) {
  CLI::App app{"waverley-bench: measured performance figures for docs/performance.md"};
  app.require_subcommand(1);
  auto benches = waverley::bench::bench_registry();
  std::sort(benches.begin(), benches.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& bench : benches) bench.add(app);
  waverley::add_version_flag(app, "waverley-bench");
  try {
    if (const auto code = waverley::parse_command_line(app, argc, argv)) return *code;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
