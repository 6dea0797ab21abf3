// The load tool's abusive clients (issue 11): raw TCP connections that hold server connections
// the way a bad network or a bad client does, all on one poll() thread (hundreds of sockets need
// no thread each), while the fleet replans:
//  - idle: connect and send nothing; reopened when the server closes them;
//  - slowloris: send a request head one byte per interval and never finish it; reopened;
//  - SSE: GET /v1/missions/{id}/events with the operator token, one attempt each, the stream
//    read and discarded; each attempt classified by its answer: a stream (200), refused (503 or
//    429), another status, no answer within the timeout, or failed (connect refused, closed or
//    reset before an answer).
// Plain http only (the raw sockets speak no TLS).
#pragma once

#include <nlohmann/json.hpp>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <string>
#include <thread>

namespace waverley::loadtest {

struct AbuseOptions {
  std::string host = "127.0.0.1";
  int port = 8080;
  std::string token;       // for the SSE subscribers
  std::string mission_id;  // whose events they subscribe to
  int idle_sockets = 0;
  int slowloris = 0;
  double slowloris_interval_s = 1.0;  // between two bytes of a slow request head
  int sse = 0;
  double sse_timeout_s = 5.0;  // no status line this long after connecting: "no answer"
};

// Counters of one kind of connection. opened == closed_by_server + open_at_end for idle and
// slowloris (a socket the server closed is reopened, and counted again when the reopen connects).
struct SocketCounters {
  std::uint64_t requested = 0;
  std::uint64_t opened = 0;            // connects that succeeded, reopens included
  std::uint64_t connect_failures = 0;  // refused or timed out (then retried after 1 s)
  std::uint64_t closed_by_server = 0;  // FIN or RST from the server
  std::uint64_t answered = 0;          // connections the server sent bytes on (e.g. a 408)
  std::uint64_t bytes_sent = 0;
  std::uint64_t open_at_end = 0;
};

struct SseCounters {
  std::uint64_t requested = 0;
  std::uint64_t streams = 0;       // 200
  std::uint64_t refused = 0;       // 503 or 429
  std::uint64_t other_status = 0;  // any other status
  std::uint64_t no_answer = 0;     // no status line within the timeout
  std::uint64_t failed = 0;        // refused connect, or closed before an answer
  std::uint64_t late_answers = 0;  // of no_answer: answered after the timeout
  std::uint64_t ended = 0;         // of streams: closed by the server during the run
  std::uint64_t bytes_received = 0;
  std::uint64_t open_at_end = 0;
};

// Throws std::runtime_error when the host does not resolve.
class Abuse {
 public:
  explicit Abuse(AbuseOptions options);
  ~Abuse();  // stops the thread, closes every socket
  Abuse(const Abuse&) = delete;
  Abuse& operator=(const Abuse&) = delete;

  void start();
  // Stops and counts what is open at the end; idempotent.
  void stop();
  // {"idle_sockets": {...}, "slowloris": {...}, "sse": {...}}, after stop().
  nlohmann::json report() const;

 private:
  void run();

  AbuseOptions o_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  SocketCounters idle_, slow_;
  SseCounters sse_;
};

}  // namespace waverley::loadtest
