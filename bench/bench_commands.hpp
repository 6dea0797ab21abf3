// Subcommands of `waverley-bench` (one file per benchmark area), registered like the CLI's.
#pragma once

#include <CLI/CLI.hpp>

#include <ctime>
#include <functional>
#include <string>
#include <vector>

namespace waverley::bench {

struct BenchEntry {
  std::string name;
  std::function<void(CLI::App&)> add;
};

std::vector<BenchEntry>& bench_registry();

struct BenchRegistrar {
  BenchRegistrar(std::string name, std::function<void(CLI::App&)> add) {
    bench_registry().push_back({std::move(name), std::move(add)});
  }
};

// This thread's CPU time in seconds: what an onboard computation costs, whatever else the machine
// runs.
inline double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

#define WAVERLEY_REGISTER_BENCH(name, fn) \
  static const ::waverley::bench::BenchRegistrar waverley_bench_registrar_##fn { name, fn }

}  // namespace waverley::bench
