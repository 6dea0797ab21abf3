// `waverley fit-power`: identify a thruster's thrust -> power curve P = k_dir |T|^a from a bollard
// table (a built-in Blue Robotics T200 table or the operator's own CSV) with Ceres, and print
// the curve in the vessel file's `power` form with the fit's errors.
#include "commands.hpp"
#include "waverley/energy_model/power_curve.hpp"
#include "waverley/energy_model/power_curve_fit.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace waverley::cli {
namespace {

struct FitPowerArguments {
  std::string table = "t200-12v";
  std::optional<double> fix_exponent;
  double dead_band_n = 0.0;
};

// One row per line: thrust_n, power_w (comma, semicolon or whitespace separated; negative thrust
// is reverse). Blank lines and lines starting with '#' are skipped; a first line that is not
// numeric is a header. `lines` receives each row's line number for error messages.
std::vector<energy::PowerSample> read_csv(const std::string& path, std::vector<int>& lines) {
  std::ifstream in(path);
  if (!in) throw Error(ErrorCode::kNotFound, "cannot open \"" + path + "\"", "--table");
  std::vector<energy::PowerSample> rows;
  std::string line;
  int number = 0;
  bool header_allowed = true;
  while (std::getline(in, line)) {
    ++number;
    for (char& c : line) {
      if (c == ',' || c == ';' || c == '\t' || c == '\r') c = ' ';
    }
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    double thrust = 0.0, power = 0.0;
    std::string rest;
    if (!(fields >> thrust >> power) || (fields >> rest)) {
      if (header_allowed && rows.empty()) {
        header_allowed = false;
        continue;
      }
      throw Error(ErrorCode::kInvalidField,
                  "line " + std::to_string(number) + " of \"" + path +
                      "\": expected two numbers, thrust_n and power_w",
                  "--table");
    }
    header_allowed = false;
    rows.push_back({thrust, power});
    lines.push_back(number);
  }
  if (rows.empty()) {
    throw Error(ErrorCode::kInvalidField, "\"" + path + "\" holds no (thrust_n, power_w) rows",
                "--table");
  }
  return rows;
}

void run_fit_power(const FitPowerArguments& a) {
  std::vector<energy::PowerSample> table;
  std::vector<int> lines;
  if (a.table == "t200-12v") {
    table = energy::t200_12v_table();
  } else if (a.table == "t200-16v") {
    table = energy::t200_16v_table();
  } else {
    table = read_csv(a.table, lines);
  }
  energy::PowerCurveFitOptions options;
  options.dead_band_n = a.dead_band_n;
  if (a.fix_exponent) {
    options.fit_exponent = false;
    options.initial_exponent = *a.fix_exponent;
  }
  // Option errors name the command-line flag, not the library's option struct.
  if (!(a.dead_band_n >= 0.0 && std::isfinite(a.dead_band_n))) {
    throw Error(ErrorCode::kInvalidField, "expected a finite number >= 0", "--dead-band");
  }
  if (a.fix_exponent && !(*a.fix_exponent >= 0.5 && *a.fix_exponent <= 3.0)) {
    throw Error(ErrorCode::kInvalidField, "expected a number in [0.5, 3]", "--fix-exponent");
  }

  energy::PowerCurveFit fit;
  try {
    fit = energy::fit_power_curve(table, options);
  } catch (const Error& e) {
    // Row errors come as "/<row>/<column>": say which table (and line) they are in.
    std::string message = e.message();
    if (!lines.empty() && e.field().size() > 1) {
      const std::size_t row = std::stoul(e.field().substr(1));
      if (row < lines.size()) message += " (line " + std::to_string(lines[row]) + ")";
    }
    throw Error(e.code(), message, "/table" + e.field());
  }

  nlohmann::json rows = nlohmann::json::array();
  for (const energy::PowerSample& s : table) {
    const double model = energy::thruster_power_w(fit.curve, s.thrust_n);
    rows.push_back({{"thrust_n", s.thrust_n},
                    {"power_w", s.power_w},
                    {"model_w", model},
                    {"relative_error", (model - s.power_w) / s.power_w}});
  }
  const nlohmann::json out = {{"table", a.table},
                              {"rows", table.size()},
                              {"k_forward", fit.curve.k_forward},
                              {"k_reverse", fit.curve.k_reverse},
                              {"exponent", fit.curve.exponent},
                              {"exponent_fitted", !a.fix_exponent.has_value()},
                              {"dead_band_n", fit.curve.dead_band_n},
                              {"max_relative_error", fit.max_relative_error},
                              {"rms_relative_error", fit.rms_relative_error},
                              {"converged", fit.converged},
                              {"power", protocol::to_json(fit.curve)},
                              {"residuals", rows},
                              {"solver", fit.report}};
  std::cout << out.dump(1) << "\n";
}

void add_fit_power_command(CLI::App& app) {
  const auto [c, args] = add_command<FitPowerArguments>(
      app, "fit-power",
      "Fit a thruster's power curve P = k_forward T^a (T > 0), k_reverse |T|^a (T < 0) to a "
      "bollard table with Ceres; prints the vessel file's `power` block and the fit errors",
      run_fit_power);
  c->add_option("--table", args->table,
                "t200-12v, t200-16v (Blue Robotics T200 bollard data) or a CSV file of "
                "thrust_n,power_w rows (negative thrust = reverse)")
      ->capture_default_str();
  c->add_option("--fix-exponent", args->fix_exponent,
                "Keep the exponent a fixed at this value (1.5 = propeller theory) instead of "
                "fitting it");
  c->add_option("--dead-band", args->dead_band_n,
                "Thrust dead band (N) copied into the curve: no power below it; table rows must "
                "lie outside it")
      ->capture_default_str();
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("fit-power", add_fit_power_command);

}  // namespace waverley::cli
