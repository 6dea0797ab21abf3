// Raw HTTP/1.1 request bytes through the server in process (Server::answer_raw): the request
// parser and its limits, the routing, and every handler a request can reach, on a real SQLite
// store. Authentication is off, so that the fuzzer reaches the handlers behind it; the limits are
// small, so that no input plans for long. Every answer must be HTTP with a status.
#include "waverley/server/server.hpp"

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

waverley::server::Server& server() {
  static const std::string db = (std::filesystem::temp_directory_path() /
                                 ("waverley-fuzz-" + std::to_string(getpid()) + ".db"))
                                    .string();
  static waverley::server::Server s([] {
    waverley::server::ServerConfig c;
    c.port = 0;
    c.db = db;
    c.queue_capacity = 0;  // missions are validated, then refused: no planning jobs pile up
    c.limits.max_tasks = 40;
    c.limits.max_samples = 200;
    c.limits.max_scenarios = 100;
    c.limits.max_time_limit_s = 0.05;
    c.http.max_body_bytes = 256u << 10;
    c.http.max_url_bytes = 1024;
    c.http.max_head_bytes = 4096;
    c.log = [](const std::string&) {};
    return c;
  }());
  static const bool removed_at_exit = [] {
    std::atexit([] {
      for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(db + suffix);
    });
    return true;
  }();
  (void)removed_at_exit;
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string answers = server().answer_raw({reinterpret_cast<const char*>(data), size});
  // Every answer starts with a status line; an input with a request gets at least one.
  if (!answers.empty() && answers.rfind("HTTP/1.1 ", 0) != 0) std::abort();
  return 0;
}
