// waverley-server: the shoreside planning server (see server/README.md).
#include "waverley/protocol/command_line.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/server.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <thread>

int main(int argc, char** argv) {
  using waverley::server::ServerConfig;
  ServerConfig config;
  std::string tokens_file;
  bool insecure_no_auth = false;
  double max_body_mb = static_cast<double>(config.max_body_bytes) / (1u << 20);
  double drain_s = 10.0;

  CLI::App app(
      "waverley-server: HTTP/JSON planning server (missions, planning jobs, plans, replans, "
      "telemetry)");
  app.set_config("--config", "",
                 "Read options from a TOML/INI file: one `name = value` line per long option "
                 "below, e.g. port = 8080 (command-line options take precedence)");
  app.add_option("--host", config.host, "Address to listen on")->capture_default_str();
  app.add_option("--port", config.port, "TCP port (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--db", config.db, "SQLite database file (created on first start)")
      ->capture_default_str();
  app.add_option("--threads", config.http_threads, "HTTP worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--job-workers", config.job_workers,
                 "Planning jobs run at once (each already uses every core)")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--queue", config.queue_capacity,
                 "Planning jobs that may wait; beyond it POST /v1/missions gets 503 queue_full")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--tokens", tokens_file,
                 "Tokens file: {\"tokens\": [{\"token\", \"role\": \"operator\"|\"vehicle\", "
                 "\"vehicle\"?}]}, tokens >= 16 characters");
  app.add_flag("--insecure-no-auth", insecure_no_auth,
               "Serve without authentication. For local experiments only: anyone who can reach "
               "the port can create and read missions");
  app.add_option("--tls-cert", config.tls_cert, "PEM certificate: serve HTTPS (needs --tls-key)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", config.tls_key, "PEM private key of --tls-cert")
      ->check(CLI::ExistingFile);
  app.add_option("--web", config.web_dir, "Directory of the operator page, served at /")
      ->check(CLI::ExistingDirectory);
  app.add_option("--max-body-mb", max_body_mb, "Largest request body, MiB (413 beyond)")
      ->check(CLI::Range(0.001, 1024.0))
      ->capture_default_str();
  app.add_option("--max-tasks", config.limits.max_tasks, "Most tasks in one mission (413 beyond)")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  app.add_option("--max-vehicles", config.limits.max_vehicles, "Most vehicles in one mission")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--max-samples", config.limits.max_samples, "Most Monte Carlo samples")
      ->check(CLI::Range(1, 100000000))
      ->capture_default_str();
  app.add_option("--max-scenarios", config.limits.max_scenarios, "Most stored scenarios")
      ->check(CLI::Range(0, 10000000))
      ->capture_default_str();
  app.add_option("--max-time-limit", config.limits.max_time_limit_s,
                 "Longest solver time limit a mission may ask for, s")
      ->check(CLI::Range(0.001, 3600.0))
      ->capture_default_str();
  app.add_option("--drain", drain_s,
                 "On SIGTERM/SIGINT: seconds requests in flight get to finish while new ones "
                 "get 503")
      ->check(CLI::Range(0.0, 600.0))
      ->capture_default_str();
  waverley::add_version_flag(app, "waverley-server");
  if (const auto code = waverley::parse_command_line(app, argc, argv)) return *code;
  config.max_body_bytes = static_cast<std::size_t>(max_body_mb * (1u << 20));

  try {
    if (!tokens_file.empty() && insecure_no_auth) {
      std::cerr << "waverley-server: --tokens and --insecure-no-auth are mutually exclusive\n";
      return 2;
    }
    if (!tokens_file.empty()) {
      config.tokens = waverley::server::load_tokens_file(tokens_file);
    } else if (!insecure_no_auth) {
      // No silent "auth off": running open must be a visible, deliberate choice.
      std::cerr << "waverley-server: refusing to start without --tokens FILE (use "
                   "--insecure-no-auth for local experiments only)\n";
      return 2;
    } else {
      std::cerr << "waverley-server: WARNING: authentication is OFF (--insecure-no-auth)\n";
    }

    // Signals are taken synchronously on the main thread (sigwait) instead of in a handler,
    // because stopping the server is not async-signal-safe. Blocked before any thread starts
    // so that every thread inherits the mask.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    const bool tls = !config.tls_cert.empty();
    waverley::server::Server server(std::move(config));
    std::cerr << "waverley-server: listening on port " << server.port() << (tls ? " (https)" : "")
              << '\n';
    server.start();
    int received = 0;
    sigwait(&signals, &received);
    std::cerr << "waverley-server: signal " << received << ", draining for up to " << drain_s
              << " s\n";
    server.drain(std::chrono::milliseconds(static_cast<long>(drain_s * 1000.0)));
    std::cerr << "waverley-server: stopped\n";
  } catch (const waverley::Error& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    return e.code() == waverley::ErrorCode::kInternal ? 1 : 2;
  } catch (const std::exception& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
