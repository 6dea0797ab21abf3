#include "commands.hpp"
#include "waverley/protocol/command_line.hpp"
#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <exception>
#include <iostream>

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
  try {
    if (const auto code = waverley::parse_command_line(app, argc, argv)) return *code;
  } catch (const waverley::Error& e) {
    std::cerr << "error: " << e.what() << "\n";
    return e.code() == waverley::ErrorCode::kInternal ? 1 : 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
