// waverley-server: the shoreside planning server (see server/README.md).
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
  std::size_t threads = config.http_threads;

  CLI::App app("waverley-server: HTTP/JSON planning server (missions, planning jobs, plans)");
  app.add_option("--host", config.host, "Address to listen on")->capture_default_str();
  app.add_option("--port", config.port, "TCP port (0: any free port)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--db", config.db, "SQLite database file (created on first start)")
      ->capture_default_str();
  app.add_option("--threads", threads, "HTTP worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  app.add_option("--tokens", tokens_file,
                 "Tokens file: {\"tokens\": [{\"token\", \"role\": \"operator\"|\"vehicle\", "
                 "\"vehicle\"?}]}, tokens >= 16 characters");
  app.add_flag("--insecure-no-auth", insecure_no_auth,
               "Serve without authentication. For local experiments only: anyone who can reach "
               "the port can create and read missions");
  CLI11_PARSE(app, argc, argv);
  config.http_threads = threads;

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

    waverley::server::Server server(std::move(config));
    std::cerr << "waverley-server: listening on port " << server.port() << '\n';
    server.start();
    int received = 0;
    sigwait(&signals, &received);
    std::cerr << "waverley-server: signal " << received << ", stopping\n";
    server.stop();
  } catch (const waverley::Error& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "waverley-server: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
