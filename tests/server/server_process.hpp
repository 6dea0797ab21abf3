// The waverley-server binary in a child process for the tests that need the real executable
// (its signals, its exit): a scratch folder with a tokens file, and the process with its stderr.
#pragma once

#include "test_server.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

namespace waverley::server::testing {

namespace process_fs = std::filesystem;

// A scratch folder with a tokens file, removed at the end.
class ProcessScratch {
 public:
  ProcessScratch()
      : dir_(process_fs::temp_directory_path() /
             ("waverley-binary-" + std::to_string(getpid()) + "-" + std::to_string(counter()++))) {
    process_fs::create_directories(dir_);
    std::ofstream(path("tokens.json"))
        << nlohmann::json{{"tokens", {{{"token", kOperatorToken}, {"role", "operator"}}}}}.dump();
  }
  ~ProcessScratch() { process_fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

 private:
  static int& counter() {
    static int n = 0;
    return n;
  }
  process_fs::path dir_;
};

// The binary running with `args`; stderr is read until it says which port it listens on.
class BinaryServer {
 public:
  explicit BinaryServer(std::vector<std::string> args) {
    int fds[2];
    if (pipe(fds) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDERR_FILENO);
      close(fds[0]);
      close(fds[1]);
      const std::string exe = std::string(WAVERLEY_BIN_DIR) + "/waverley-server";
      std::vector<char*> argv{const_cast<char*>(exe.c_str())};
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
    close(fds[1]);
    err_ = fdopen(fds[0], "r");
    static const std::regex listening(R"(listening on port (\d+))");
    char line[4096];
    while (std::fgets(line, sizeof line, err_)) {
      stderr_ += line;
      std::smatch m;
      const std::string text = line;
      if (std::regex_search(text, m, listening)) {
        port_ = std::stoi(m[1]);
        break;
      }
    }
  }
  ~BinaryServer() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    if (err_) std::fclose(err_);
  }
  BinaryServer(const BinaryServer&) = delete;
  BinaryServer& operator=(const BinaryServer&) = delete;

  int port() const { return port_; }
  // Sends `signal` (if any) and waits for the exit; returns the exit code, -1 if killed.
  int wait_exit(int signal = 0) {
    if (signal) kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    char line[4096];
    while (std::fgets(line, sizeof line, err_)) stderr_ += line;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string& stderr_text() const { return stderr_; }

 private:
  pid_t pid_ = -1;
  FILE* err_ = nullptr;
  int port_ = 0;
  std::string stderr_;
};

// An operator's client of the server on `port`, its answers checked against /openapi.json.
inline httplib::Client operator_client(int port) {
  httplib::Client cli("127.0.0.1", port);
  validate_answers(cli, port);
  cli.set_bearer_token_auth(kOperatorToken.c_str());
  cli.set_read_timeout(60, 0);
  return cli;
}

}  // namespace waverley::server::testing
