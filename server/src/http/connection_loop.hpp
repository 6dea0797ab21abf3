// The server's HTTP/1.1 connection layer. One thread waits on every socket with epoll, reads
// requests as they arrive, enforces the deadlines and limits of HttpLimits, and writes answers;
// only complete requests reach the worker threads, and event streams run on threads of their
// own. So idle, slow (slowloris) and half-open connections cost a socket and a small buffer,
// never a worker, and health checks, replans and telemetry keep being answered.
//
// cpp-httplib 0.11's server gives each connection a pool thread for as long as it is open and
// times reads out per byte, which is what let 8 idle sockets stall it. Its Request and Response
// types stay the handlers' interface; its client stays the product's client.
#pragma once

#include "waverley/protocol/error.hpp"
#include "waverley/server/http_limits.hpp"

#include <httplib.h>

#include <atomic>
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace waverley::server::http {

struct LoopHooks {
  // Answers one complete request, on a worker thread; `started` is when its first byte came.
  std::function<void(httplib::Request&, httplib::Response&,
                     std::chrono::steady_clock::time_point started)>
      handle;
  // Fills the answer the layer itself gives (a limit, a deadline, a full queue), on the loop
  // thread: the one error shape, CORS, the log line and metrics. `method` may be empty.
  std::function<void(const std::string& method, ErrorCode code, const std::string& message,
                     httplib::Response& res)>
      reject;
  // Which worker lane answers a request (an index into the constructor's `lanes`; none: 0).
  // Requests that may wait long on a lock get a lane of their own (replans queue behind their
  // mission's), so that they never hold the threads health checks and telemetry need.
  std::function<std::size_t(const httplib::Request&)> lane;
};

struct ListenOptions {
  std::string host;
  int port = 0;  // 0: any free port
  // TLS when both are given (PEM files); plain HTTP otherwise.
  std::string tls_cert, tls_key;
};

class ConnectionLoop {
 public:
  // Loads the certificate, binds and listens (throws Error naming the option when it cannot).
  // `lanes`: the worker threads of each lane (at least one lane).
  ConnectionLoop(const HttpLimits& limits, const std::vector<std::size_t>& lanes, LoopHooks hooks,
                 const ListenOptions& where);
  ~ConnectionLoop();
  ConnectionLoop(const ConnectionLoop&) = delete;
  ConnectionLoop& operator=(const ConnectionLoop&) = delete;

  int port() const;
  // Serves until stop() (the destructor then closes the connections and joins the workers
  // and streams).
  void run();
  // From any thread, signal handlers excepted.
  void stop();
  // Requests begun (a first byte came) and not yet answered, for drain.
  std::size_t in_flight() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace waverley::server::http
