#include "abuse.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <utility>
#include <vector>

namespace waverley::loadtest {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

enum class Kind { kIdle, kSlow, kSse };
enum class State { kClosed, kConnecting, kOpen, kDone };

struct Socket {
  Kind kind = Kind::kIdle;
  State state = State::kClosed;
  int fd = -1;
  Clock::time_point due{};  // kClosed: reopen; kConnecting: give up; kOpen slowloris: next byte
  Clock::time_point connected{};
  std::size_t head_sent = 0;  // slowloris: bytes of the endless head sent on this connection
  std::string head;           // SSE: the answer until its status line is complete
  bool answered = false;      // the server sent bytes on this connection
  bool classified = false;    // SSE: the attempt's outcome is counted
  int status = 0;             // SSE
};

// A request head that never ends: a request line, then header lines for ever, no blank line.
char slow_byte(std::size_t i) {
  static const std::string start = "GET /healthz HTTP/1.1\r\nHost: loadtest\r\n";
  static const std::string line = "X-Slowloris: 1\r\n";
  return i < start.size() ? start[i] : line[(i - start.size()) % line.size()];
}

nlohmann::json to_json(const SocketCounters& c) {
  return {{"requested", c.requested},
          {"opened", c.opened},
          {"connect_failures", c.connect_failures},
          {"closed_by_server", c.closed_by_server},
          {"answered", c.answered},
          {"bytes_sent", c.bytes_sent},
          {"open_at_end", c.open_at_end}};
}

}  // namespace

Abuse::Abuse(AbuseOptions options) : o_(std::move(options)) {
  idle_.requested = static_cast<std::uint64_t>(o_.idle_sockets);
  slow_.requested = static_cast<std::uint64_t>(o_.slowloris);
  sse_.requested = static_cast<std::uint64_t>(o_.sse);
  // Hundreds of sockets: the soft descriptor limit (often 1024) up to the hard one.
  rlimit r{};
  if (getrlimit(RLIMIT_NOFILE, &r) == 0 && r.rlim_cur < r.rlim_max) {
    r.rlim_cur = r.rlim_max;
    setrlimit(RLIMIT_NOFILE, &r);
  }
}

Abuse::~Abuse() { stop(); }

void Abuse::start() {
  if (o_.idle_sockets + o_.slowloris + o_.sse == 0) return;
  // Resolved here so that a bad host fails the run before the load starts.
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(o_.port);
  if (const int e = getaddrinfo(o_.host.c_str(), port.c_str(), &hints, &found); e != 0) {
    throw std::runtime_error("cannot resolve " + o_.host + ": " + gai_strerror(e));
  }
  freeaddrinfo(found);
  thread_ = std::thread([this] { run(); });
}

void Abuse::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

nlohmann::json Abuse::report() const {
  return {{"idle_sockets", to_json(idle_)},
          {"slowloris", to_json(slow_)},
          {"sse",
           {{"requested", sse_.requested},
            {"streams", sse_.streams},
            {"refused", sse_.refused},
            {"other_status", sse_.other_status},
            {"no_answer", sse_.no_answer},
            {"failed", sse_.failed},
            {"late_answers", sse_.late_answers},
            {"ended", sse_.ended},
            {"bytes_received", sse_.bytes_received},
            {"open_at_end", sse_.open_at_end},
            {"timeout_s", o_.sse_timeout_s}}},
          {"slowloris_interval_s", o_.slowloris_interval_s}};
}

void Abuse::run() {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(o_.port);
  if (getaddrinfo(o_.host.c_str(), port.c_str(), &hints, &found) != 0) return;
  sockaddr_storage addr{};
  std::memcpy(&addr, found->ai_addr, found->ai_addrlen);
  const socklen_t addr_len = found->ai_addrlen;
  const int family = found->ai_family;
  freeaddrinfo(found);

  const std::string sse_request =
      "GET /v1/missions/" + o_.mission_id + "/events HTTP/1.1\r\nHost: " + o_.host +
      "\r\nAuthorization: Bearer " + o_.token + "\r\nAccept: text/event-stream\r\n\r\n";
  std::vector<Socket> sockets;
  const auto add = [&](int n, Kind kind) {
    for (int i = 0; i < n; ++i) {
      sockets.emplace_back();
      sockets.back().kind = kind;
    }
  };
  add(o_.idle_sockets, Kind::kIdle);
  add(o_.slowloris, Kind::kSlow);
  add(o_.sse, Kind::kSse);
  const auto counters = [&](const Socket& s) -> SocketCounters& {
    return s.kind == Kind::kIdle ? idle_ : slow_;
  };
  // Connects in a burst would hit the server's accept backlog all at once; spread over 0.5 s.
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < sockets.size(); ++i) {
    sockets[i].due =
        t0 + seconds(0.5 * static_cast<double>(i) / static_cast<double>(sockets.size()));
  }
  // The server closed it (or it failed): idle and slowloris sockets are reopened.
  const auto closed = [&](Socket& s, bool by_server) {
    close(s.fd);
    s.fd = -1;
    if (s.kind == Kind::kSse) {
      if (!s.classified) {
        ++sse_.failed;
      } else if (s.status == 200 && by_server) {
        ++sse_.ended;
      }
      s.state = State::kDone;
      return;
    }
    if (by_server) ++counters(s).closed_by_server;
    s.state = State::kClosed;
    s.due = Clock::now() + std::chrono::milliseconds(100);  // do not spin on a refusing server
  };
  const auto connect_failed = [&](Socket& s) {
    close(s.fd);
    s.fd = -1;
    if (s.kind == Kind::kSse) {
      ++sse_.failed;
      s.classified = true;
      s.state = State::kDone;
      return;
    }
    ++counters(s).connect_failures;
    s.state = State::kClosed;
    s.due = Clock::now() + std::chrono::seconds(1);
  };
  const auto send_some = [&](Socket& s, const char* data, std::size_t n) {
    const ssize_t sent = send(s.fd, data, n, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (sent < 0 && errno != EAGAIN && errno != EWOULDBLOCK) {
      closed(s, true);
      return;
    }
    if (sent > 0 && s.kind != Kind::kSse)
      counters(s).bytes_sent += static_cast<std::uint64_t>(sent);
  };
  const auto opened = [&](Socket& s) {
    s.state = State::kOpen;
    s.connected = Clock::now();
    s.answered = false;
    s.head_sent = 0;
    if (s.kind == Kind::kSse) {
      // A small request: the send buffer of a fresh connection takes it whole.
      send_some(s, sse_request.data(), sse_request.size());
    } else {
      ++counters(s).opened;
      s.due = s.connected;  // the first slow byte at once
    }
  };

  std::vector<pollfd> fds;
  std::vector<std::size_t> owner;
  std::vector<char> buffer(16 * 1024);
  while (!stop_) {
    auto now = Clock::now();
    auto deadline = now + std::chrono::milliseconds(200);
    for (auto& s : sockets) {
      if (s.state == State::kClosed && now >= s.due) {
        s.fd = socket(family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
        if (s.fd < 0) {
          connect_failed(s);
          continue;
        }
        if (connect(s.fd, reinterpret_cast<const sockaddr*>(&addr), addr_len) == 0) {
          opened(s);
        } else if (errno == EINPROGRESS) {
          s.state = State::kConnecting;
          s.due = now + std::chrono::seconds(10);
        } else {
          connect_failed(s);
        }
      }
      if (s.state == State::kConnecting && now >= s.due) connect_failed(s);  // timed out
      if (s.state == State::kOpen && s.kind == Kind::kSlow && now >= s.due) {
        const char c = slow_byte(s.head_sent++);
        send_some(s, &c, 1);
        if (s.state == State::kOpen) s.due += seconds(o_.slowloris_interval_s);  // else: reopen
      }
      if (s.state == State::kOpen && s.kind == Kind::kSse && !s.classified &&
          now - s.connected > seconds(o_.sse_timeout_s)) {
        ++sse_.no_answer;  // counted now; the socket stays open in case the answer comes late
        s.classified = true;
      }
      if (s.state == State::kClosed || s.state == State::kConnecting ||
          (s.state == State::kOpen && s.kind == Kind::kSlow)) {
        deadline = std::min(deadline, s.due);
      }
    }
    fds.clear();
    owner.clear();
    for (std::size_t i = 0; i < sockets.size(); ++i) {
      const Socket& s = sockets[i];
      if (s.state == State::kConnecting) {
        fds.push_back({s.fd, POLLOUT, 0});
      } else if (s.state == State::kOpen) {
        fds.push_back({s.fd, POLLIN, 0});
      } else {
        continue;
      }
      owner.push_back(i);
    }
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    const int timeout = static_cast<int>(std::max<std::int64_t>(0, wait.count()) + 1);
    if (poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) break;
    for (std::size_t k = 0; k < fds.size(); ++k) {
      Socket& s = sockets[owner[k]];
      if (fds[k].revents == 0) continue;
      if (s.state == State::kConnecting) {
        int error = 0;
        socklen_t len = sizeof error;
        getsockopt(s.fd, SOL_SOCKET, SO_ERROR, &error, &len);
        if (error == 0) {
          opened(s);
        } else {
          connect_failed(s);
        }
        continue;
      }
      if (s.state != State::kOpen) continue;
      const ssize_t n = recv(s.fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      if (n <= 0) {
        closed(s, true);
        continue;
      }
      if (!s.answered && s.kind != Kind::kSse) ++counters(s).answered;
      s.answered = true;
      if (s.kind != Kind::kSse) continue;  // whatever the server says (a 408), it is read
      sse_.bytes_received += static_cast<std::uint64_t>(n);
      if (s.status != 0) continue;
      s.head.append(buffer.data(), static_cast<std::size_t>(n));
      const auto eol = s.head.find("\r\n");
      if (eol == std::string::npos) {
        if (s.head.size() > 4096) closed(s, true);  // not HTTP
        continue;
      }
      // "HTTP/1.1 200 OK"
      const auto sp = s.head.find(' ');
      s.status = sp == std::string::npos ? -1 : std::atoi(s.head.c_str() + sp + 1);
      if (s.classified) {
        ++sse_.late_answers;
      } else {
        s.classified = true;
        if (s.status == 200) {
          ++sse_.streams;
        } else if (s.status == 503 || s.status == 429) {
          ++sse_.refused;
        } else {
          ++sse_.other_status;
        }
      }
      s.head.clear();
    }
  }
  for (auto& s : sockets) {
    // An attempt the run ended before it was answered (or made) had no answer in time.
    if (s.kind == Kind::kSse && !s.classified) ++sse_.no_answer;
    if (s.state == State::kOpen) {
      if (s.kind == Kind::kSse) {
        ++sse_.open_at_end;
      } else {
        ++counters(s).open_at_end;
      }
    }
    if (s.fd >= 0) close(s.fd);
  }
}

}  // namespace waverley::loadtest
