// Streamed answers (server-sent events) on threads of their own, apart from the request
// workers: a stream's content provider blocks waiting for events, and it must never hold a
// thread that replans and health checks need. The caller caps how many streams open.
#pragma once

#include "socket.hpp"

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace waverley::server::http {

class StreamRunner {
 public:
  explicit StreamRunner(std::chrono::milliseconds write_timeout) : write_timeout_(write_timeout) {}
  ~StreamRunner();  // joins every stream: the providers must end (the event bus closes)
  StreamRunner(const StreamRunner&) = delete;
  StreamRunner& operator=(const StreamRunner&) = delete;

  // Writes `head`, then runs `res`'s chunked content provider on a new thread, each write
  // bounded by the write timeout. `finished` runs on that thread when the stream ends, for
  // whatever reason; the caller then closes the socket (which it keeps owning).
  void start(Socket* socket, std::shared_ptr<httplib::Response> res, std::string head,
             std::function<void()> finished);

 private:
  void run(Socket& socket, const httplib::Response& res, const std::string& head) const;
  void reap();

  std::chrono::milliseconds write_timeout_;
  std::mutex mutex_;
  std::uint64_t next_id_ = 0;
  std::map<std::uint64_t, std::thread> threads_;
  std::vector<std::uint64_t> ended_;
};

// Writes all of `data` to the non-blocking socket, waiting at most `timeout` in all.
bool write_fully(Socket& socket, std::string_view data, std::chrono::milliseconds timeout);
// False once the peer has closed or reset the connection (checked without blocking).
bool peer_still_there(int fd);

}  // namespace waverley::server::http
