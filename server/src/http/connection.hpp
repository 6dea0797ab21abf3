// What the connection loop keeps per connection, and what workers and stream threads hand back
// to it (connection_loop.cpp).
#pragma once

#include "request_parser.hpp"
#include "socket.hpp"

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

namespace waverley::server::http {

enum class Phase { kReading, kHandling, kWriting, kStreaming, kLingering };

struct Connection {
  Connection(std::unique_ptr<Socket> s, std::string address, int port, const HttpLimits& limits)
      : sock(std::move(s)), client(std::move(address)), client_port(port), parser(limits) {}

  std::unique_ptr<Socket> sock;
  bool handshaken = false;  // TLS: the handshake is done (plain: at once)
  std::string client;
  int client_port;
  bool counted = false;  // in the per-client count
  RequestParser parser;
  std::string in;
  std::string out;
  std::size_t out_sent = 0;
  Phase phase = Phase::kReading;
  std::chrono::steady_clock::time_point since =
      std::chrono::steady_clock::now();  // start of the current wait (idle, head, body, write)
  std::chrono::steady_clock::time_point started;  // first byte of the request in progress
  bool active = false;                            // a request begun and not yet answered
  std::size_t served = 0;
  bool keep_alive = true;  // of the answer being written
  bool peer_done = false;  // the client closed its side
  bool read_more = false;  // reading stopped before the socket was drained
  bool continue_sent = false;
  std::size_t reserved = 0;  // body budget held by the request in progress
  std::string method;        // of the request in progress, for the log
};

// What a worker or stream thread hands back to the loop.
struct Completion {
  std::uint64_t id = 0;
  std::string bytes;
  bool keep_alive = false;
  std::shared_ptr<httplib::Response> stream;  // a streamed answer: `bytes` is its head
  bool stream_ended = false;
};

// How long a connection may stay in what it is waiting for (idle, head, body, its answer being
// read, lingering) before the loop ends it; unbounded while a worker or a stream has it.
std::chrono::steady_clock::duration wait_limit(const Connection& c, const HttpLimits& limits);

}  // namespace waverley::server::http
