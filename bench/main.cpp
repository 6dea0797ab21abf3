#include "bench_commands.hpp"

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
