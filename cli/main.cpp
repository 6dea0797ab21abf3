#include "commands.hpp"
#include "waverley/protocol/command_line.hpp"

#include <algorithm>

namespace waverley::cli {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> registry;
  return registry;
}
}  // namespace waverley::cli

int main(int argc, char** argv) {
  CLI::App app{"waverley: energy-aware mission planning for small electric marine vehicles"};
  app.require_subcommand(1);
  auto commands = waverley::cli::command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (const auto& command : commands) command.add(app);
  waverley::add_version_flag(app, "waverley");
  // Subcommands run inside parsing (their CLI11 callbacks).
  return waverley::run_guarded(
      "error: ", [&] { return waverley::parse_command_line(app, argc, argv).value_or(0); });
}
