// The deployment under load: two waverley-server processes on one PostgreSQL database behind
// nginx (deploy/nginx/waverley.conf.in), waverley-loadtest driving a fleet through nginx, and
// one replica killed with SIGKILL while it plans a mission and serves the fleet, then
// restarted. Nothing acknowledged is lost, the fleet keeps replanning through the survivor, and
// the dead replica's claimed job is planned by the survivor.
#include "../server/server_process.hpp"
#include "../support/postgres_cluster.hpp"

#include <gtest/gtest.h>
#include <libpq-fe.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <iomanip>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace waverley::server::testing {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A program in a child process, stdout and stderr to `log`.
class Child {
 public:
  Child(const std::string& exe, const std::vector<std::string>& args, const std::string& log)
      : log_(log) {
    pid_ = fork();
    if (pid_ == 0) {
      // Dies with the test, should the test itself die before its destructors run.
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      std::vector<char*> argv{const_cast<char*>(exe.c_str())};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(exe.c_str(), argv.data());
      _exit(127);
    }
  }
  ~Child() { kill_hard(); }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  void kill_hard() { stop(SIGKILL); }
  // Sends `signal` and reaps; the exit code (-1 when a signal ended it).
  int stop(int signal) {
    if (pid_ <= 0) return -1;
    kill(pid_, signal);
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Waits for a normal exit; its code.
  int wait() {
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // The first match of `pattern` in `file` (default: the log) within `timeout`, group 1;
  // nothing once the process has exited.
  std::string wait_for(const std::regex& pattern, std::chrono::seconds timeout,
                       const std::string& file = {}) {
    const auto end = Clock::now() + timeout;
    while (Clock::now() < end) {
      const std::string text = slurp(file.empty() ? log_ : file);
      std::smatch m;
      if (std::regex_search(text, m, pattern)) return m.size() > 1 ? m[1].str() : m[0].str();
      if (pid_ > 0 && waitpid(pid_, nullptr, WNOHANG) == pid_) {  // it exited
        pid_ = -1;
        return {};
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    return {};
  }
  const std::string& log() const { return log_; }

 private:
  std::string log_;
  pid_t pid_ = -1;
};

std::string nginx_binary() {
  for (const char* p : {"/usr/sbin/nginx", "/usr/bin/nginx"}) {
    if (access(p, X_OK) == 0) return p;
  }
  return {};
}

// The mission's `column` as the database has it (who claimed it, its status).
std::string mission_column(const std::string& uri, const std::string& id, const char* column) {
  PGconn* conn = PQconnectdb(uri.c_str());
  std::string out;
  const std::string sql = std::string("SELECT ") + column + " FROM missions WHERE id = $1";
  const char* values[] = {id.c_str()};
  PGresult* r = PQexecParams(conn, sql.c_str(), 1, nullptr, values, nullptr, nullptr, 0);
  if (PQresultStatus(r) == PGRES_TUPLES_OK && PQntuples(r) == 1) out = PQgetvalue(r, 0, 0);
  PQclear(r);
  PQfinish(conn);
  return out;
}

class Replica {
 public:
  Replica(const std::string& name, const std::string& uri, int port, const std::string& dir,
          const std::string& tokens)
      : name_(name) {
    const std::vector<std::string> args = {"--tokens", tokens, "--db", uri, "--port",
                                           std::to_string(port), "--replica-id", name,
                                           "--job-lease", "3",
                                           // Everything kept and no per-vehicle limit: the check
                                           // afterwards replays every acknowledged replan.
                                           "--keep-plan-versions", "0", "--keep-replans", "0",
                                           "--replan-rate", "0", "--telemetry-rate", "0"};
    child_ = std::make_unique<Child>(std::string(WAVERLEY_BIN_DIR) + "/waverley-server", args,
                                     dir + "/" + name + ".log");
    port_ = std::stoi(
        "0" + child_->wait_for(std::regex(R"(listening on port (\d+))"), std::chrono::seconds(60)));
  }
  int port() const { return port_; }
  const std::string& name() const { return name_; }
  void kill_hard() { child_->kill_hard(); }

 private:
  std::string name_;
  std::unique_ptr<Child> child_;
  int port_ = 0;
};

// A port nobody listens on now (the kernel's pick, released at once).
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0) {
    port = ntohs(addr.sin_port);
  }
  close(fd);
  return port;
}

TEST(ReplicaKill, NothingAcknowledgedIsLostAndTheSurvivorCarriesOnWhenAReplicaIsKilled) {
  const std::string loadtest = std::string(WAVERLEY_BIN_DIR) + "/waverley-loadtest";
  if (access(loadtest.c_str(), X_OK) != 0) {
    GTEST_SKIP() << "waverley-loadtest not built (a build without the benchmarks)";
  }
  WAVERLEY_FRESH_POSTGRES(uri);
  const std::string nginx = nginx_binary();
  if (nginx.empty()) {
    GTEST_SKIP() << "nginx is not installed (apt-get install nginx, which scripts/install-deps.sh "
                    "does): the replica kill test is skipped";
  }
  ProcessScratch scratch;
  const std::string dir = scratch.path("run");
  fs::create_directories(dir);
  // nginx started as root runs its workers as nobody, who must reach its temp directories.
  fs::permissions(fs::path(dir).parent_path(), fs::perms::owner_all | fs::perms::group_read |
                                                   fs::perms::group_exec | fs::perms::others_read |
                                                   fs::perms::others_exec);
  fs::permissions(dir, fs::perms::all);
  const std::string tokens = scratch.path("tokens.json");

  // Fixed ports, so that a restarted replica is where nginx expects it.
  std::map<std::string, int> ports = {{"a", free_port()}, {"b", free_port()}};
  std::map<std::string, std::unique_ptr<Replica>> replicas;
  for (const auto& [name, port] : ports) {
    replicas[name] = std::make_unique<Replica>(name, uri, port, dir, tokens);
    ASSERT_EQ(replicas[name]->port(), port) << slurp(dir + "/" + name + ".log");
  }
  const int listen = free_port();
  {
    std::string conf = slurp(std::string(WAVERLEY_SOURCE_DIR) + "/deploy/nginx/waverley.conf.in");
    std::string upstreams;
    for (const auto& [name, port] : ports) {
      upstreams += "server 127.0.0.1:" + std::to_string(port) + " max_fails=1 fail_timeout=2s;\n";
    }
    conf = std::regex_replace(conf, std::regex("@LISTEN@"), "127.0.0.1:" + std::to_string(listen));
    conf = std::regex_replace(conf, std::regex("@UPSTREAMS@"), upstreams);
    conf = std::regex_replace(conf, std::regex("@PREFIX@"), dir);
    std::ofstream(dir + "/nginx.conf") << conf;
  }
  Child proxy(nginx, {"-p", dir, "-c", dir + "/nginx.conf", "-g", "daemon off;"},
              dir + "/nginx.stderr");
  auto through_nginx = [&] {
    httplib::Client cli("127.0.0.1", listen);
    cli.set_bearer_token_auth(kOperatorToken.c_str());
    cli.set_read_timeout(60, 0);
    return cli;
  };
  for (int i = 0; i < 100; ++i) {
    auto r = through_nginx().Get("/healthz");
    if (r && r->status == 200) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }

  // The fleet, through nginx, for long enough to see the kill and the restart.
  const std::string acks = dir + "/acks.jsonl";
  Child load(loadtest,
             {"--server", "http://127.0.0.1:" + std::to_string(listen), "--token", kOperatorToken,
              "--vehicles", "4", "--duration", "24", "--acks", acks, "--plan-wait", "120",
              "--healthz-interval", "0"},
             dir + "/loadtest.log");
  ASSERT_FALSE(
      load.wait_for(std::regex(R"("kind":"replan")"), std::chrono::seconds(120), acks).empty())
      << slurp(dir + "/loadtest.log");

  // A slow mission, posted to one replica and claimed by one of them.
  nlohmann::json slow = medium_mission();
  slow["name"] = "slow";
  slow["planner"]["samples"] = 6000;
  slow["planner"]["scenarios"] = 1500;
  auto created = through_nginx().Post("/v1/missions", slow.dump(), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201) << created->body;
  const std::string slow_id = body_json(created)["id"];
  std::string holder;
  for (int i = 0; i < 200 && holder.empty(); ++i) {
    if (mission_column(uri, slow_id, "status") == "planning") {
      holder = mission_column(uri, slow_id, "claimed_by");
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  ASSERT_TRUE(holder == "a" || holder == "b") << "claimed by \"" << holder << "\"";
  const std::string survivor = holder == "a" ? "b" : "a";

  // SIGKILL the replica planning it, in the middle of the fleet's load.
  const double killed_at = unix_now();
  replicas[holder]->kill_hard();
  // Its job is taken over when the lease (3 s) runs out, and planned by the survivor.
  httplib::Client direct = operator_client(ports[survivor]);
  auto done = direct.Get("/v1/missions/" + slow_id + "?wait=60");
  ASSERT_TRUE(done);
  EXPECT_EQ(body_json(done)["status"], "ready") << done->body;
  EXPECT_EQ(mission_column(uri, slow_id, "claimed_by"), survivor);
  const double restarted_at = unix_now();
  // Back under its name, on its port: nginx brings it back into the rotation.
  replicas[holder] = std::make_unique<Replica>(holder, uri, ports[holder], dir, tokens);
  ASSERT_EQ(replicas[holder]->port(), ports[holder]);
  // 3: some requests failed (those in flight to the killed replica); 0: none did.
  const int load_exit = load.wait();
  EXPECT_TRUE(load_exit == 0 || load_exit == 3)
      << load_exit << ": " << slurp(dir + "/loadtest.log");
  const std::string summary = slurp(dir + "/loadtest.log");

  // Every acknowledged write is there, read back through the survivor.
  std::string mission;
  std::map<std::string, std::set<double>> acked_t;
  std::vector<nlohmann::json> acked_replans;
  std::ifstream in(acks);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j["kind"] == "mission") mission = j["id"];
    if (j["kind"] == "telemetry") acked_t[j["vehicle"]].insert(j["t"].get<double>());
    if (j["kind"] == "replan") acked_replans.push_back(j);
  }
  ASSERT_FALSE(mission.empty());
  std::size_t telemetry = 0;
  for (const auto& [vehicle, ts] : acked_t) {
    auto r =
        direct.Get("/v1/missions/" + mission + "/vehicles/" + vehicle + "/telemetry?limit=10000");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 200) << r->body;
    std::set<double> stored;
    const nlohmann::json page = body_json(r);
    for (const auto& sample : page["samples"]) stored.insert(sample["t"].get<double>());
    for (double t : ts) {
      EXPECT_TRUE(stored.count(t)) << vehicle << " t=" << std::setprecision(17) << t << " lost ("
                                   << stored.size() << " stored, " << ts.size() << " acknowledged)";
    }
    telemetry += ts.size();
  }
  std::size_t during_outage = 0;
  for (const auto& ack : acked_replans) {
    const std::string vehicle = ack["vehicle"];
    auto r = direct.Post("/v1/missions/" + mission + "/vehicles/" + vehicle + "/replan",
                         ack["request"].dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << r->body;
    EXPECT_EQ(r->get_header_value("Idempotent-Replay"), "true") << ack.dump() << " lost";
    if (r->status == 200) {
      EXPECT_EQ(body_json(r)["plan_version"], ack["plan_version"]);
    }
    const double at = ack["at"];
    if (at > killed_at + 0.5 && at < restarted_at) ++during_outage;
  }
  EXPECT_GT(telemetry, 20u) << summary;
  EXPECT_GT(acked_replans.size(), 20u) << summary;
  // The fleet kept replanning through the survivor while the other was down.
  EXPECT_GT(during_outage, 2u) << "killed at " << killed_at << ", back at " << restarted_at;
  std::cout << "acknowledged: " << telemetry << " samples, " << acked_replans.size() << " replans ("
            << during_outage << " while one replica was down); loadtest:\n"
            << summary << "\n";
  proxy.stop(SIGQUIT);
}

}  // namespace
}  // namespace waverley::server::testing
