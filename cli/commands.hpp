// Subcommands of the `waverley` program. Each lives in its own file and registers itself with
// WAVERLEY_REGISTER_COMMAND(name, function); main() adds them in name order. A command reports
// failures by throwing waverley::Error; main() prints "error: <field>: <message>" on stderr and
// exits 2 for bad input, 1 for anything else. Output documents are built completely before the
// first byte is written, so a failing command never leaves partial JSON on stdout.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>
#include <utility>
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

// A subcommand whose callback runs `run` on the arguments its options are parsed into: the
// subcommand (to add those options to) and the arguments, which live as long as the program.
template <typename Args>
std::pair<CLI::App*, Args*> add_command(CLI::App& app, const std::string& name,
                                        const std::string& description, void (*run)(const Args&)) {
  auto args = std::make_shared<Args>();
  CLI::App* command = app.add_subcommand(name, description);
  command->callback([args, run] { run(*args); });
  return {command, args.get()};
}

#define WAVERLEY_REGISTER_COMMAND(name, fn) \
  static const ::waverley::cli::CommandRegistrar waverley_registrar_##fn { name, fn }

}  // namespace waverley::cli
