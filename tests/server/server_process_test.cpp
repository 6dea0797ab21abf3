// The waverley-server binary itself: options from a config file, no start without tokens, HTTPS
// with a certificate, and SIGTERM draining to a clean exit. Each test runs the real executable.
#include "server_process.hpp"
#include "test_server.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <regex>
#include <vector>

namespace waverley::server::testing {
namespace {

namespace fs = std::filesystem;
// The helpers of server_process.hpp, by the names these tests were written with.
using Scratch = ProcessScratch;
using ServerProcess = BinaryServer;

// The options every test gives: any free port, a database and the tokens in `scratch`.
std::vector<std::string> base_args(const Scratch& scratch, std::vector<std::string> more = {}) {
  std::vector<std::string> args{
      "--port", "0", "--db", scratch.path("w.db"), "--tokens", scratch.path("tokens.json")};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(ServerProcess, RefusesToStartWithoutTokens) {
  Scratch scratch;
  ServerProcess server({"--port", "0", "--db", scratch.path("w.db")});
  EXPECT_EQ(server.port(), 0);
  EXPECT_EQ(server.wait_exit(), 2);
  EXPECT_NE(server.stderr_text().find("refusing to start without --tokens"), std::string::npos)
      << server.stderr_text();
}

TEST(ServerProcess, ABadConfigurationExits2NamingTheOption) {
  Scratch scratch;
  ServerProcess server(base_args(scratch, {"--cors-origin", "ops.example.org"}));
  EXPECT_EQ(server.port(), 0);
  EXPECT_EQ(server.wait_exit(), 2);
  EXPECT_NE(server.stderr_text().find("--cors-origin"), std::string::npos) << server.stderr_text();
  EXPECT_FALSE(fs::exists(scratch.path("w.db")));  // refused before the store was opened
}

TEST(ServerProcess, ServesCorsWhenGivenAnOrigin) {
  Scratch scratch;
  ServerProcess server(base_args(scratch, {"--cors-origin", "https://ops.example.org"}));
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  auto r = operator_client(server.port()).Get("/healthz");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->get_header_value("Access-Control-Allow-Origin"), "https://ops.example.org");
  EXPECT_EQ(server.wait_exit(SIGTERM), 0) << server.stderr_text();
}

TEST(ServerProcess, ReadsItsOptionsFromAConfigFile) {
  Scratch scratch;
  std::ofstream(scratch.path("server.toml"))
      << "port = 0\ndb = \"" << scratch.path("w.db") << "\"\ntokens = \""
      << scratch.path("tokens.json") << "\"\nmax-tasks = 3\n";
  ServerProcess server({"--config", scratch.path("server.toml")});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client cli("127.0.0.1", server.port());
  validate_answers(cli, server.port());
  cli.set_bearer_token_auth(kOperatorToken.c_str());
  // The limit from the file applies: the 30-task example is over 3 tasks.
  auto r = cli.Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 413) << r->body;
  EXPECT_EQ(body_json(r)["error"]["field"], "/features");
  EXPECT_EQ(server.wait_exit(SIGTERM), 0) << server.stderr_text();
}

TEST(ServerProcess, SigtermDrainsAndExitsCleanly) {
  Scratch scratch;
  ServerProcess server(base_args(scratch, {"--drain", "5"}));
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client cli = operator_client(server.port());
  auto created = cli.Post("/v1/missions", medium_mission().dump(), "application/json");
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201);
  EXPECT_EQ(server.wait_exit(SIGTERM), 0) << server.stderr_text();
  EXPECT_NE(server.stderr_text().find("draining"), std::string::npos);

  // Whatever state the job was in, the mission is there after a restart and gets planned.
  ServerProcess again(base_args(scratch));
  ASSERT_GT(again.port(), 0) << again.stderr_text();
  httplib::Client cli2 = operator_client(again.port());
  auto status =
      cli2.Get("/v1/missions/" + body_json(created)["id"].get<std::string>() + "?wait=30");
  ASSERT_TRUE(status);
  EXPECT_EQ(body_json(status)["status"], "ready") << status->body;
}

TEST(ServerProcess, ServesHttpsWithACertificate) {
  Scratch scratch;
  const std::string cert = scratch.path("cert.pem"), key = scratch.path("key.pem");
  const std::string openssl =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost"
      " -addext subjectAltName=IP:127.0.0.1 -keyout " +
      key + " -out " + cert + " 2>/dev/null";
  ASSERT_EQ(std::system(openssl.c_str()), 0)
      << "needs the openssl command (scripts/install-deps.sh)";
  ServerProcess server({"--port", "0", "--db", scratch.path("w.db"), "--tokens",
                        scratch.path("tokens.json"), "--tls-cert", cert, "--tls-key", key});
  ASSERT_GT(server.port(), 0) << server.stderr_text();

  httplib::SSLClient tls("127.0.0.1", server.port());
  tls.set_ca_cert_path(cert.c_str());
  tls.enable_server_certificate_verification(true);
  tls.set_bearer_token_auth(kOperatorToken.c_str());
  auto r = tls.Get("/v1/missions/none");
  ASSERT_TRUE(r) << httplib::to_string(r.error());
  EXPECT_EQ(r->status, 404);  // authenticated over TLS, then a clean not-found
  // Plain HTTP on the TLS port gets no HTTP answer.
  httplib::Client plain("127.0.0.1", server.port());
  plain.set_read_timeout(2, 0);
  auto p = plain.Get("/healthz");
  EXPECT_TRUE(!p || p->status != 200);
  EXPECT_EQ(server.wait_exit(SIGTERM), 0);
}

TEST(ServerProcess, ServesTheOperatorPageFromWeb) {
  Scratch scratch;
  fs::create_directories(scratch.path("web"));
  std::ofstream(scratch.path("web/index.html")) << "<title>waverley</title>";
  ServerProcess server({"--port", "0", "--db", scratch.path("w.db"), "--tokens",
                        scratch.path("tokens.json"), "--web", scratch.path("web")});
  ASSERT_GT(server.port(), 0) << server.stderr_text();
  httplib::Client cli("127.0.0.1", server.port());
  validate_answers(cli, server.port());
  auto page = cli.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_EQ(page->body, "<title>waverley</title>");
  // Its own scripts and API only.
  EXPECT_NE(page->get_header_value("Content-Security-Policy").find("default-src 'self'"),
            std::string::npos);
  // The API is still behind its tokens.
  auto api = cli.Get("/v1/missions/x");
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 401);
  EXPECT_EQ(server.wait_exit(SIGTERM), 0);
}

TEST(ServerProcess, BadTlsFilesAreAClearError) {
  Scratch scratch;
  std::ofstream(scratch.path("junk.pem")) << "not a certificate\n";
  ServerProcess server({"--port", "0", "--db", scratch.path("w.db"), "--tokens",
                        scratch.path("tokens.json"), "--tls-cert", scratch.path("junk.pem"),
                        "--tls-key", scratch.path("junk.pem")});
  EXPECT_EQ(server.wait_exit(), 2);
  EXPECT_NE(server.stderr_text().find("cannot load the TLS certificate"), std::string::npos)
      << server.stderr_text();
}

}  // namespace
}  // namespace waverley::server::testing
