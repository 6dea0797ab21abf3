// A throwaway PostgreSQL cluster for tests: scripts/pg-cluster.sh (initdb, fsync off) in a
// temporary folder, one per test process, stopped when the process exits; and a fresh empty
// database in it for each test. Where PostgreSQL is not installed the tests skip, saying so.
#pragma once

#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace waverley::testing {

class PostgresCluster {
 public:
  // The process's cluster, started on first use; nullptr, with the reason in `why`, when
  // PostgreSQL is not installed. A cluster that is installed but fails to start fails the test.
  static PostgresCluster* get(std::string& why) {
    static std::unique_ptr<PostgresCluster> cluster;
    static std::string reason;
    static bool tried = false;
    if (!tried) {
      tried = true;
      if (!installed()) {
        reason =
            "PostgreSQL is not installed (no initdb: apt-get install postgresql, which "
            "scripts/install-deps.sh does): the PostgreSQL tests are skipped";
      } else {
        cluster.reset(new PostgresCluster());
      }
    }
    why = reason;
    return cluster.get();
  }

  ~PostgresCluster() {
    run(script() + " stop " + dir_ + " 2>/dev/null");
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }

  // A new empty database of its own; its libpq URI.
  std::string fresh_database() {
    static std::atomic<int> counter{0};
    const std::string name = "t" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
    PGconn* conn = PQconnectdb(uri_.c_str());
    EXPECT_EQ(PQstatus(conn), CONNECTION_OK) << PQerrorMessage(conn);
    PGresult* r = PQexec(conn, ("CREATE DATABASE " + name).c_str());
    EXPECT_EQ(PQresultStatus(r), PGRES_COMMAND_OK) << PQresultErrorMessage(r);
    PQclear(r);
    PQfinish(conn);
    return uri_.substr(0, uri_.rfind('/') + 1) + name;
  }

  const std::string& uri() const { return uri_; }

 private:
  PostgresCluster() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "waverley-pg-XXXXXX").string();
    dir_ = ::mkdtemp(tmpl.data());
    uri_ = run(script() + " start " + dir_ + " --fast 2>" + dir_ + "/start.log");
    while (!uri_.empty() && (uri_.back() == '\n' || uri_.back() == '\r')) uri_.pop_back();
    if (uri_.rfind("postgresql://", 0) != 0) {
      ADD_FAILURE() << "scripts/pg-cluster.sh start failed; see " << dir_ << "/start.log";
    }
  }

  static bool installed() {
    if (std::system("command -v pg_config >/dev/null 2>&1 && test -x \"$(pg_config "
                    "--bindir)/initdb\"") == 0) {
      return true;
    }
    return std::system("ls /usr/lib/postgresql/*/bin/initdb >/dev/null 2>&1") == 0;
  }

  static std::string script() {
    return std::string(WAVERLEY_SOURCE_DIR) + "/scripts/pg-cluster.sh";
  }

  // The command's stdout.
  static std::string run(const std::string& command) {
    std::string out;
    FILE* p = ::popen(command.c_str(), "r");
    if (!p) return out;
    std::array<char, 512> buffer{};
    while (std::fgets(buffer.data(), buffer.size(), p)) out += buffer.data();
    ::pclose(p);
    return out;
  }

  std::string dir_;
  std::string uri_;
};

// In a test: the URI of a fresh PostgreSQL database, or GTEST_SKIP with the reason.
#define WAVERLEY_FRESH_POSTGRES(uri_var)                              \
  std::string uri_var;                                                \
  {                                                                   \
    std::string why_;                                                 \
    auto* cluster_ = ::waverley::testing::PostgresCluster::get(why_); \
    if (!cluster_) GTEST_SKIP() << why_;                              \
    uri_var = cluster_->fresh_database();                             \
  }

}  // namespace waverley::testing
