// `waverley identify`: fit a vessel's uncertain coefficients (power-curve scale, hotel load, hull
// damping and added mass where the logs excite them, and the battery's capacity and internal
// resistance) from logged missions with Ceres, write the identified vessel file (values, their
// covariance as uncertainty.identified, the battery block, provenance), and print the report:
// every coefficient's prior, estimate and sigma, what was not identified and why, and the fit's
// residuals.
#include "commands.hpp"
#include "mission_loading.hpp"
#include "progress.hpp"
#include "waverley/energy_model/identification.hpp"
#include "waverley/energy_model/vehicle_log.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace waverley::cli {
namespace {

struct IdentifyArguments {
  std::vector<std::string> logs;
  std::string vessel = "waverley-asv";
  std::string out;
  std::string name;
  double window_s = energy::IdentificationOptions{}.window_s;
  double sigma_ratio = energy::IdentificationOptions{}.identified_sigma_ratio;
  int threads = 1;
};

void run_identify(const IdentifyArguments& a) {
  // Everything the command is given is checked before any work, naming the flag.
  protocol::Vessel prior;
  try {
    prior = load_vessel(a.vessel);
  } catch (const Error& e) {
    throw Error(e.code(), e.message() + (e.field().empty() ? "" : " (at " + e.field() + ")"),
                "--vessel");
  }
  energy::IdentificationOptions options;
  options.window_s = a.window_s;
  options.identified_sigma_ratio = a.sigma_ratio;
  options.threads = a.threads;
  options.name = a.name;
  if (!(a.window_s > 0.0)) {
    throw Error(ErrorCode::kInvalidField, "expected a positive number of seconds", "--window");
  }
  if (!(a.sigma_ratio > 0.0 && a.sigma_ratio <= 1.0)) {
    throw Error(ErrorCode::kInvalidField, "expected a number in (0, 1]", "--sigma-ratio");
  }
  {
    // The output's directory must exist: found out now, not after the fit.
    const std::filesystem::path parent = std::filesystem::path(a.out).parent_path();
    std::error_code ec;
    if (!parent.empty() && !std::filesystem::is_directory(parent, ec)) {
      throw Error(ErrorCode::kInvalidField, "no directory " + parent.string(), "--out");
    }
  }
  std::vector<energy::VehicleLog> logs;
  {
    ProgressBar bar("reading logs");
    for (std::size_t i = 0; i < a.logs.size(); ++i) {
      std::error_code ec;
      if (!std::filesystem::is_directory(a.logs[i], ec)) {
        throw Error(ErrorCode::kNotFound,
                    "no log directory " + a.logs[i] + " (expected one with timeseries.csv)",
                    "--logs");
      }
      try {
        logs.push_back(energy::read_vehicle_log(a.logs[i], prior.thrusters.size()));
      } catch (const Error& e) {
        throw Error(e.code(), e.message(), "--logs");
      }
      if (logs.back().rows() == 0) {
        throw Error(ErrorCode::kInvalidField, logs.back().path + " holds no rows", "--logs");
      }
      bar.update(i + 1, a.logs.size());
    }
  }
  energy::IdentificationResult result;
  {
    ProgressBar bar("identifying");
    try {
      result = energy::identify_vessel(
          logs, prior, options,
          [&bar](std::size_t done, std::size_t total) { bar.update(done, total); });
    } catch (const Error& e) {
      // The library names its input as "/logs/<i>"; here that is the flag.
      if (e.field().rfind("/logs", 0) != 0) throw;
      throw Error(e.code(), e.message(), "--logs");
    }
  }
  nlohmann::json report = energy::to_json(result);
  report["prior_vessel"] = prior.name;
  report["out"] = a.out;
  // Both documents are complete before either is written.
  const std::string vessel_text = protocol::to_json(result.vessel).dump(2) + "\n";
  const std::string report_text = report.dump(1) + "\n";
  write_document(vessel_text, a.out);
  std::cout << report_text;
}

void add_identify_command(CLI::App& app) {
  const auto [c, args] = add_command<IdentifyArguments>(
      app, "identify",
      "Identify a vessel's coefficients from logged missions (Ceres): power-curve scale, hotel "
      "load, surge/sway/yaw damping and added mass where the logs excite them; and the "
      "battery's capacity and internal resistance (shared by the logs; each log's starting "
      "charge fitted too) from the logged voltage V, current I and energy E against the "
      "vessel's open-circuit curve, V = V_oc(soc_0 - E / C) - I R. The capacity needs logs that "
      "span enough charge to move the open-circuit voltage (0.1 V per 12 V: a long discharge, "
      "or one from low charge into the lead-acid curve's knee below 10 %), the resistance a "
      "current that varies; otherwise the prior's values are kept and the report says why. "
      "Writes the vessel file with their covariance as its uncertainty and the battery block; "
      "prints a JSON report of each coefficient's prior, estimate and sigma (the battery's "
      "under \"battery\"), and of what was not identified and why. Assumes calm water.",
      run_identify);
  c->add_option("--logs", args->logs,
                "Log directories (the agent's --log / waverley sim --out: timeseries.csv with "
                "t, u, v, r, duty_i, P, V, mode; I and E for the battery, else P / V and V I "
                "integrated), pooled")
      ->required()
      ->expected(1, -1);
  c->add_option("--vessel", args->vessel,
                "The prior vessel the logs were flown with: preset (waverley-asv, otter) or JSON "
                "file")
      ->capture_default_str();
  c->add_option("--out", args->out, "Where to write the identified vessel file (JSON)")->required();
  c->add_option("--name", args->name,
                "Name of the identified vessel (default: the prior's name + \"-identified\")");
  c->add_option("--window", args->window_s, "Output-error window length, s")->capture_default_str();
  c->add_option("--sigma-ratio", args->sigma_ratio,
                "A coefficient counts as identified when the data give it a sigma at most this "
                "fraction of the prior's")
      ->capture_default_str();
  c->add_option("--threads", args->threads, "Ceres evaluation threads")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
}

}  // namespace

WAVERLEY_REGISTER_COMMAND("identify", add_identify_command);

}  // namespace waverley::cli
