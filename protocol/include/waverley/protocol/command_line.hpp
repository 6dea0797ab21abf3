// The programs' command-line conventions, one place for all five: `--version` prints the
// project's version; `--help` and `--version` print to stdout and exit 0; a usage error (an
// unknown option, a missing or out-of-range value) prints CLI11's message, which names the
// option, on stderr and exits 2, the project's exit code for bad input (CLI11's own codes are
// 105-109); what the program throws maps to an exit code the same way in each (run_guarded).
#pragma once

#include "waverley/protocol/error.hpp"

#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>
#include <optional>
#include <string>

namespace waverley {

inline constexpr int kUsageExitCode = 2;

// Adds --version: "PROGRAM VERSION", the project version the build was configured with.
inline void add_version_flag(CLI::App& app, const std::string& program) {
  app.set_version_flag("--version", program + " " + WAVERLEY_VERSION);
}

// Parses the command line (running a subcommand's callback, if any, as CLI11 does). Returns the
// exit code to leave with when parsing ended the program (help, version, usage error), or
// nullopt to carry on. Exceptions other than CLI11's parse errors propagate.
inline std::optional<int> parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // help and version to stdout, errors to stderr
    return code == 0 ? 0 : kUsageExitCode;
  }
  return std::nullopt;
}

// Runs the program's work and maps what escapes it to the exit code, with the message on stderr
// after `prefix`: waverley::Error is bad input (2; 1 for kInternal), anything else a fault (1).
template <typename Body>
int run_guarded(const std::string& prefix, Body&& body) {
  try {
    return body();
  } catch (const Error& e) {
    std::cerr << prefix << e.what() << "\n";
    return e.code() == ErrorCode::kInternal ? 1 : kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << prefix << e.what() << "\n";
    return 1;
  }
}

}  // namespace waverley
