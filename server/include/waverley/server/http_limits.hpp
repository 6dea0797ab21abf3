// What the HTTP layer allows one connection, one request, one client and all of them together.
// Vehicles reach the server over Wi-Fi that drops out and leaves half-open connections behind,
// so every wait has a whole-request deadline (not a per-byte one that 1 byte/s resets), no
// connection holds a thread while it waits, and every limit answers with the one error shape
// before the server spends more memory on the request.
#pragma once

#include <chrono>
#include <cstddef>

namespace waverley::server {

struct HttpLimits {
  // A connection with no request in progress (new, or between keep-alive requests) that sends
  // nothing for this long is closed without an answer.
  std::chrono::milliseconds idle_timeout{5000};
  // From a request's first byte to the end of its head (request line and headers): 408 after.
  std::chrono::milliseconds head_timeout{10000};
  // From the end of the head to the end of the body, whatever its size: 408 after. 4 MiB in
  // 60 s is 0.5 Mbit/s, below what the shore Wi-Fi gives at its range edge.
  std::chrono::milliseconds body_timeout{60000};
  // An answer the client does not take within this time (it stopped reading): closed.
  std::chrono::milliseconds write_timeout{30000};
  // Requests on one keep-alive connection; the last answer says Connection: close.
  std::size_t keepalive_max_requests = 1000;
  // The request target (path and query): 414 beyond.
  std::size_t max_url_bytes = 8192;
  // The whole head, request line included: 431 beyond, as beyond max_header_count lines.
  std::size_t max_head_bytes = 32768;
  std::size_t max_header_count = 100;
  // One body as received (chunked: decoded): 413 beyond, Content-Length checked before reading.
  std::size_t max_body_bytes = 4u << 20;
  // Every body being received or handled at once: a request that would take more gets 503 with
  // Retry-After, so that concurrent large bodies cannot exhaust memory. A parsed JSON body takes
  // up to about 26 times its size while its handler holds it (a 3.8 MB array of numbers: about
  // 100 MB), so the server's peak is about 11 MB + 26 x this; two largest bodies at once.
  std::size_t body_budget_bytes = 8u << 20;
  // Open connections in all, and from one client address: the connection past either cap gets
  // 503 (all) or 429 (one client), with Retry-After, and is closed.
  std::size_t max_connections = 2048;
  std::size_t max_connections_per_client = 512;
  // Open event streams (SSE). Each holds a thread of its own, apart from the request workers,
  // so that streams never take the threads that answer replans and health checks.
  std::size_t max_event_streams = 128;
  // Complete requests waiting for a worker: 503 with Retry-After beyond.
  std::size_t max_queued_requests = 256;

  // Throws Error(kInvalidField) naming the waverley-server option of the first bad field.
  void validate() const;
};

}  // namespace waverley::server
