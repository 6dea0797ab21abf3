// Subcommands of the `waverley` program. Each lives in its own file and registers itself with
// WAVERLEY_REGISTER_COMMAND(name, function); main() adds them in name order. A command reports
// failures by throwing waverley::Error; main() prints "error: <field>: <message>" on stderr and
// exits 2 for bad input, 1 for anything else. Output documents are built completely before the
// first byte is written, so a failing command never leaves partial JSON on stdout.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace waverley::cli {

struct CommandEntry {
  std::string name;
  std::function<void(CLI::App&)> add;
};

std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, std::function<void(CLI::App&)> add) {
    command_registry().push_back({std::move(name), std::move(add)});
  }
};

#define WAVERLEY_REGISTER_COMMAND(name, fn) \
  static const ::waverley::cli::CommandRegistrar waverley_registrar_##fn { name, fn }

}  // namespace waverley::cli
