// waverley-server: the shoreside planning server (see server/README.md). main() runs four named
// steps: flags -> ServerConfig (validated), tokens, signals, serve until SIGTERM/SIGINT.
#include "waverley/protocol/command_line.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/server/server.hpp"

#include <CLI/CLI.hpp>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <future>
#include <iostream>
#include <optional>
#include <string>
#include <thread>

namespace {

using waverley::server::ServerConfig;

double seconds(std::chrono::milliseconds t) { return static_cast<double>(t.count()) / 1000.0; }
std::chrono::milliseconds milliseconds(double s) {
  return std::chrono::milliseconds(static_cast<long>(s * 1000.0));
}

// What the flags give beyond ServerConfig's own fields.
struct Options {
  ServerConfig config;
  std::string tokens_file;
  bool insecure_no_auth = false;
  double max_body_mb = static_cast<double>(ServerConfig{}.http.max_body_bytes) / (1u << 20);
  double body_budget_mb = static_cast<double>(ServerConfig{}.http.body_budget_bytes) / (1u << 20);
  // HttpLimits' deadlines, in seconds on the command line.
  double idle_timeout_s = seconds(ServerConfig{}.http.idle_timeout);
  double head_timeout_s = seconds(ServerConfig{}.http.head_timeout);
  double body_timeout_s = seconds(ServerConfig{}.http.body_timeout);
  double write_timeout_s = seconds(ServerConfig{}.http.write_timeout);
  double drain_s = 10.0;
};

// An option with a range check and its default shown in --help.
template <typename T, typename Low, typename High>
void add_ranged(CLI::App& app, const std::string& name, T& value, const std::string& help, Low low,
                High high) {
  app.add_option(name, value, help)->check(CLI::Range(low, high))->capture_default_str();
}

void add_listener_options(CLI::App& app, Options& o) {
  ServerConfig& c = o.config;
  app.add_option("--host", c.host, "Address to listen on")->capture_default_str();
  add_ranged(app, "--port", c.port, "TCP port (0: any free port)", 0, 65535);
  app.add_option("--db", c.db,
                 "SQLite database file (created on first start; sqlite:PATH too) or a "
                 "PostgreSQL URI (postgresql://user@host:port/db) that replicas share")
      ->capture_default_str();
  app.add_option("--replica-id", c.replica_id,
                 "This replica's name among those sharing the database (default: random per "
                 "process); restarted under the same name it takes its abandoned jobs back at "
                 "once");
  add_ranged(app, "--job-lease", c.job_lease_s,
             "Seconds before a dead replica's claimed jobs are taken over by another", 3, 3600);
  add_ranged(app, "--threads", c.http_threads, "HTTP worker threads", 1, 256);
  add_ranged(app, "--replan-threads", c.replan_threads,
             "HTTP worker threads of replans alone (they queue on their mission's lock)", 1, 256);
  add_ranged(app, "--job-workers", c.job_workers,
             "Planning jobs run at once (each already uses every core)", 1, 64);
  add_ranged(app, "--queue", c.queue_capacity,
             "Planning jobs that may wait; beyond it POST /v1/missions gets 503 queue_full", 1,
             100000);
  app.add_option("--tokens", o.tokens_file,
                 "Tokens file: {\"tokens\": [{\"token\", \"role\": \"operator\"|\"vehicle\", "
                 "\"vehicle\"?}]}, tokens >= 16 characters");
  app.add_flag("--insecure-no-auth", o.insecure_no_auth,
               "Serve without authentication. For local experiments only: anyone who can reach "
               "the port can create and read missions");
  app.add_option("--tls-cert", c.tls_cert, "PEM certificate: serve HTTPS (needs --tls-key)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", c.tls_key, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--web", c.web_dir, "Directory of the operator page, served at /")
      ->check(CLI::ExistingDirectory);
  app.add_option("--cors-origin", c.cors_origin,
                 "Send CORS headers allowing this origin (* or scheme://host[:port]); default: "
                 "none, no CORS headers");
}

void add_limit_options(CLI::App& app, Options& o) {
  waverley::server::MissionLimits& l = o.config.limits;
  add_ranged(app, "--max-tasks", l.max_tasks, "Most tasks in one mission (413 beyond)", 1, 1000000);
  add_ranged(app, "--max-vehicles", l.max_vehicles, "Most vehicles in one mission", 1, 10000);
  add_ranged(app, "--max-samples", l.max_samples, "Most Monte Carlo samples", 1, 100000000);
  add_ranged(app, "--max-scenarios", l.max_scenarios, "Most stored scenarios", 0, 10000000);
  add_ranged(app, "--max-time-limit", l.max_time_limit_s,
             "Longest solver time limit a mission may ask for, s", 0.001, 3600.0);
  add_ranged(app, "--drain", o.drain_s,
             "On SIGTERM/SIGINT: seconds requests in flight get to finish while new ones get 503",
             0.0, 600.0);
}

// Outcome campaigns (POST /v1/campaigns; server/README.md "Campaigns").
void add_campaign_options(CLI::App& app, Options& o) {
  ServerConfig& c = o.config;
  add_ranged(app, "--campaign-workers", c.campaign_workers,
             "Campaigns run at once, on a pool of their own (planning jobs never wait for them)", 1,
             64);
  add_ranged(app, "--campaign-queue", c.campaign_queue,
             "Campaigns that may wait; beyond it POST /v1/campaigns gets 503 queue_full", 0,
             100000);
  add_ranged(app, "--campaign-threads", c.campaign_threads,
             "Flight threads of each running campaign (not every core: planning keeps the rest)", 1,
             256);
  add_ranged(app, "--max-campaign-runs", c.max_campaign_runs,
             "Most runs per mission one campaign may ask for (413 beyond)", 1, 100000000);
  add_ranged(app, "--max-campaign-missions", c.max_campaign_missions,
             "Most missions in one campaign (413 beyond)", 1, 10000);
}

// HttpLimits: what one connection, request and client may hold (server/README.md, "Limits").
void add_http_options(CLI::App& app, Options& o) {
  waverley::server::HttpLimits& h = o.config.http;
  add_ranged(app, "--max-body-mb", o.max_body_mb,
             "Largest request body, MiB (413 beyond; chunked bodies too)", 0.001, 1024.0);
  add_ranged(app, "--body-budget-mb", o.body_budget_mb,
             "Request bodies held at once, MiB, received or being handled (503 beyond)", 0.001,
             65536.0);
  add_ranged(app, "--idle-timeout", o.idle_timeout_s,
             "Seconds a connection with no request in progress may stay silent", 0.001, 3600.0);
  add_ranged(app, "--head-timeout", o.head_timeout_s,
             "Seconds from a request's first byte to the end of its headers (408 after)", 0.001,
             3600.0);
  add_ranged(app, "--body-timeout", o.body_timeout_s,
             "Seconds from the end of the headers to the end of the body (408 after)", 0.001,
             3600.0);
  add_ranged(app, "--write-timeout", o.write_timeout_s,
             "Seconds a client may take to read an answer before it is dropped", 0.001, 3600.0);
  add_ranged(app, "--keepalive-max-requests", h.keepalive_max_requests,
             "Requests on one keep-alive connection", 1, 1000000);
  add_ranged(app, "--max-url-bytes", h.max_url_bytes, "Longest request target (414 beyond)", 64,
             1048576);
  add_ranged(app, "--max-head-bytes", h.max_head_bytes,
             "Largest request head, request line included (431 beyond)", 128, 16777216);
  add_ranged(app, "--max-headers", h.max_header_count, "Most header lines (431 beyond)", 8, 100000);
  add_ranged(app, "--max-connections", h.max_connections, "Open connections at most (503 beyond)",
             1, 1000000);
  add_ranged(app, "--max-connections-per-client", h.max_connections_per_client,
             "Open connections from one client address at most (429 beyond)", 1, 1000000);
  add_ranged(app, "--max-event-streams", h.max_event_streams,
             "Open event streams (SSE) at most, each on a thread of its own (503 beyond)", 1,
             100000);
  add_ranged(app, "--max-queued-requests", h.max_queued_requests,
             "Complete requests waiting for an HTTP worker (503 beyond)", 1, 1000000);
}

// Retention and rate limits (issue 11; ServerConfig::retention and ::rate_limits).
void add_retention_options(CLI::App& app, Options& o) {
  waverley::server::RetentionPolicy& r = o.config.retention;
  waverley::server::RateLimits& l = o.config.rate_limits;
  add_ranged(app, "--keep-plan-versions", r.plan_versions,
             "Plan versions kept per mission besides the initial plan (0: all)", 0, 100000000);
  add_ranged(app, "--keep-replans", r.replans,
             "Replan answers kept per vehicle for idempotent replay (0: all)", 0, 100000000);
  add_ranged(app, "--keep-telemetry", r.telemetry_samples,
             "Telemetry samples kept per vehicle and mission, the latest by t (0: all)", 0,
             1000000000);
  add_ranged(app, "--replan-rate", l.replan.per_second,
             "Replans per second per vehicle, sustained (429 beyond; 0: no limit)", 0.0, 1e6);
  add_ranged(app, "--replan-burst", l.replan.burst, "Replans per vehicle at once", 1.0, 1e6);
  add_ranged(app, "--telemetry-rate", l.telemetry.per_second,
             "Telemetry posts per second per vehicle, sustained (429 beyond; 0: no limit)", 0.0,
             1e6);
  add_ranged(app, "--telemetry-burst", l.telemetry.burst, "Telemetry posts per vehicle at once",
             1.0, 1e6);
}

// The flags (and --config file) into `o`; the exit code when parsing ended the program.
std::optional<int> parse_options(int argc, char** argv, Options& o) {
  CLI::App app(
      "waverley-server: HTTP/JSON planning server (missions, planning jobs, plans, replans, "
      "telemetry)");
  app.set_config("--config", "",
                 "Read options from a TOML/INI file: one `name = value` line per long option "
                 "below, e.g. port = 8080 (command-line options take precedence)");
  add_listener_options(app, o);
  add_limit_options(app, o);
  add_campaign_options(app, o);
  add_http_options(app, o);
  add_retention_options(app, o);  // Retention and rate limits
  waverley::add_version_flag(app, "waverley-server");
  if (const auto code = waverley::parse_command_line(app, argc, argv)) return code;
  waverley::server::HttpLimits& h = o.config.http;
  h.max_body_bytes = static_cast<std::size_t>(o.max_body_mb * (1u << 20));
  h.body_budget_bytes = static_cast<std::size_t>(o.body_budget_mb * (1u << 20));
  h.idle_timeout = milliseconds(o.idle_timeout_s);
  h.head_timeout = milliseconds(o.head_timeout_s);
  h.body_timeout = milliseconds(o.body_timeout_s);
  h.write_timeout = milliseconds(o.write_timeout_s);
  return std::nullopt;
}

// Loads the tokens, or leaves authentication off when that was asked for explicitly; the exit
// code when neither or both were given.
std::optional<int> resolve_tokens(Options& o) {
  if (!o.tokens_file.empty() && o.insecure_no_auth) {
    std::cerr << "waverley-server: --tokens and --insecure-no-auth are mutually exclusive\n";
    return waverley::kUsageExitCode;
  }
  if (!o.tokens_file.empty()) {
    o.config.tokens = waverley::server::load_tokens_file(o.tokens_file);
  } else if (!o.insecure_no_auth) {
    // No silent "auth off": running open must be a visible, deliberate choice.
    std::cerr << "waverley-server: refusing to start without --tokens FILE (use "
                 "--insecure-no-auth for local experiments only)\n";
    return waverley::kUsageExitCode;
  } else {
    std::cerr << "waverley-server: WARNING: authentication is OFF (--insecure-no-auth)\n";
  }
  return std::nullopt;
}

// Signals are taken synchronously on the main thread (sigwait) instead of in a handler,
// because stopping the server is not async-signal-safe. Blocked before any thread starts so
// that every thread inherits the mask.
sigset_t block_stop_signals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

void serve_until_signal(Options o, const sigset_t& signals) {
  const bool tls = !o.config.tls_cert.empty();
  waverley::server::Server server(std::move(o.config));
  std::cerr << "waverley-server: listening on port " << server.port() << (tls ? " (https)" : "")
            << '\n';
  server.start();
  int received = 0;
  sigwait(&signals, &received);
  std::cerr << "waverley-server: signal " << received << ", draining for up to " << o.drain_s
            << " s\n";
  // The whole drain (requests in flight, then stopping) gets --drain seconds. A planning job
  // still running then is abandoned: the process exits without waiting for it, as after a
  // SIGKILL (every acknowledged write is already committed), and the mission, still "planning"
  // in the store, is planned again on the next start. Queued missions never start while draining.
  const auto grace = std::chrono::milliseconds(static_cast<long>(o.drain_s * 1000.0));
  auto drained = std::async(std::launch::async, [&server, grace] { server.drain(grace); });
  // Stopping the listener and the HTTP threads takes a moment past the in-flight deadline.
  if (drained.wait_for(grace + std::chrono::milliseconds(500)) == std::future_status::timeout) {
    std::cerr << "waverley-server: drain deadline reached; abandoning the running planning "
                 "job (re-queued on the next start)\n"
              << std::flush;
    std::_Exit(0);
  }
  drained.get();
  std::cerr << "waverley-server: stopped\n";
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  if (const auto code = parse_options(argc, argv, options)) return *code;
  try {
    // Bad combinations of valid flags (a lone --tls-key, a malformed --cors-origin) exit 2
    // before any file is opened, as usage errors do.
    options.config.validate();
    if (const auto code = resolve_tokens(options)) return *code;
    serve_until_signal(std::move(options), block_stop_signals());
  } catch (const waverley::Error& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    // The database unreachable is the machine's state, not a usage error.
    const bool environment =
        e.code() == waverley::ErrorCode::kInternal || e.code() == waverley::ErrorCode::kUnavailable;
    return environment ? 1 : waverley::kUsageExitCode;
  } catch (const std::exception& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
