#include "fault_proxy.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <deque>
#include <list>
#include <random>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace waverley::testing {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration ms(double x) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(x));
}

void set_nonblocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK); }

// Closes with an RST rather than a FIN (SO_LINGER 0).
void reset_close(int fd) {
  if (fd < 0) return;
  linger l{1, 0};
  setsockopt(fd, SOL_SOCKET, SO_LINGER, &l, sizeof l);
  close(fd);
}

struct Chunk {
  std::string data;
  std::size_t sent = 0;
  Clock::time_point release;
  bool eof = false;  // the source shut its side: shut the destination's after the data
};

// One direction of a connection: what was read from the source and waits for its release.
struct Flow {
  std::deque<Chunk> queue;
  bool source_done = false;  // EOF read
  bool shut = false;         // EOF passed on
  Clock::time_point last_release{};
  double rto_ms = 0.0;  // of the next loss in a row; 0: none in a row
};

struct Connection {
  int client = -1;
  int server = -1;  // -1 until connected upstream (deferred during a blackout)
  Flow flows[2];    // [0] client -> server, [1] server -> client
  bool dead = false;
  bool want_write[2] = {false, false};
  int source(int d) const { return d == 0 ? client : server; }
  int sink(int d) const { return d == 0 ? server : client; }
};

}  // namespace

FaultProxy::FaultProxy(int upstream_port, std::uint64_t seed)
    : upstream_port_(upstream_port), seed_(seed) {
  listener_ = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (listener_ < 0) throw std::system_error(errno, std::generic_category(), "socket");
  const int one = 1;
  setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  if (bind(listener_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 ||
      listen(listener_, 512) != 0 ||
      getsockname(listener_, reinterpret_cast<sockaddr*>(&addr), &len) != 0 ||
      pipe2(wake_, O_NONBLOCK | O_CLOEXEC) != 0) {
    const int e = errno;
    close(listener_);
    throw std::system_error(e, std::generic_category(), "fault proxy listen");
  }
  set_nonblocking(listener_);
  port_ = ntohs(addr.sin_port);
  thread_ = std::thread([this] { run(); });
}

FaultProxy::~FaultProxy() {
  stop_ = true;
  wake();
  thread_.join();
  close(listener_);
  close(wake_[0]);
  close(wake_[1]);
}

void FaultProxy::wake() {
  const char c = 1;
  [[maybe_unused]] const auto n = write(wake_[1], &c, 1);  // full pipe: already woken
}

void FaultProxy::set_latency(double latency_ms, Direction d) {
  if (!(std::isfinite(latency_ms) && latency_ms >= 0.0)) {
    throw std::invalid_argument("latency must be >= 0 ms");
  }
  {
    std::lock_guard lock(mutex_);
    if (d != Direction::kToClient) settings_.latency_ms[0] = latency_ms;
    if (d != Direction::kToServer) settings_.latency_ms[1] = latency_ms;
  }
  wake();
}

void FaultProxy::set_loss(const LossOptions& loss, Direction d) {
  const auto probability = [](double p) { return std::isfinite(p) && p >= 0.0 && p <= 1.0; };
  if (!probability(loss.probability) || !probability(loss.reset_probability) ||
      loss.probability + loss.reset_probability > 1.0) {
    throw std::invalid_argument("loss probabilities must be in [0, 1], together at most 1");
  }
  if (!(std::isfinite(loss.rto_initial_ms) && loss.rto_initial_ms >= 0.0 &&
        std::isfinite(loss.rto_max_ms) && loss.rto_max_ms >= loss.rto_initial_ms)) {
    throw std::invalid_argument("retransmission timeouts must be 0 <= initial <= max");
  }
  {
    std::lock_guard lock(mutex_);
    if (d != Direction::kToClient) settings_.loss[0] = loss;
    if (d != Direction::kToServer) settings_.loss[1] = loss;
  }
  wake();
}

void FaultProxy::blackout(double seconds) {
  if (!(std::isfinite(seconds) && seconds >= 0.0)) {
    throw std::invalid_argument("blackout must be >= 0 s");
  }
  {
    std::lock_guard lock(mutex_);
    settings_.blackout_until = Clock::now() + ms(seconds * 1000.0);
    ++counters_.blackouts;
  }
  wake();
}

bool FaultProxy::in_blackout() const {
  std::lock_guard lock(mutex_);
  return Clock::now() < settings_.blackout_until;
}

FaultCounters FaultProxy::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}

void FaultProxy::run() {
  std::mt19937_64 rng(seed_);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::list<Connection> connections;
  std::vector<char> buffer(64 * 1024);
  std::vector<pollfd> fds;
  std::vector<std::pair<Connection*, int>> owners;  // fds[i] -> (connection, 0 client / 1 server)

  while (!stop_) {
    Settings s;
    {
      std::lock_guard lock(mutex_);
      s = settings_;
    }
    const auto now = Clock::now();
    const bool dark = now < s.blackout_until;

    // Connect upstream what was accepted during a blackout, now that it is over. Loopback
    // connects complete (or are refused) at once, so a blocking connect does not stall the rest.
    if (!dark) {
      for (auto& c : connections) {
        if (c.dead || c.server >= 0) continue;
        const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
        sockaddr_in addr{};
        addr.sin_family = AF_INET;
        addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
        addr.sin_port = htons(static_cast<std::uint16_t>(upstream_port_));
        if (fd < 0 || connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
          if (fd >= 0) close(fd);
          std::lock_guard lock(mutex_);
          ++counters_.upstream_failures;
          reset_close(c.client);  // as the server's refusal would reach the client
          c.client = -1;
          c.dead = true;
          continue;
        }
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        set_nonblocking(fd);
        c.server = fd;
      }
    }

    // Pass on what is due, in order; a write that would block waits for POLLOUT.
    for (auto& c : connections) c.want_write[0] = c.want_write[1] = false;
    if (!dark) {
      for (auto& c : connections) {
        for (int d = 0; d < 2 && !c.dead; ++d) {
          Flow& f = c.flows[d];
          if (c.sink(d) < 0) continue;
          while (!f.queue.empty() && f.queue.front().release <= now) {
            Chunk& k = f.queue.front();
            if (k.eof) {
              shutdown(c.sink(d), SHUT_WR);
              f.shut = true;
              f.queue.pop_front();
              continue;
            }
            const ssize_t n = send(c.sink(d), k.data.data() + k.sent, k.data.size() - k.sent,
                                   MSG_NOSIGNAL | MSG_DONTWAIT);
            if (n < 0) {
              if (errno == EAGAIN || errno == EWOULDBLOCK) {
                c.want_write[d] = true;
              } else {
                c.dead = true;  // the destination is gone: so is the connection
              }
              break;
            }
            k.sent += static_cast<std::size_t>(n);
            {
              std::lock_guard lock(mutex_);
              (d == 0 ? counters_.bytes_to_server : counters_.bytes_to_client) +=
                  static_cast<std::uint64_t>(n);
            }
            if (k.sent < k.data.size()) {
              c.want_write[d] = true;
              break;
            }
            f.queue.pop_front();
          }
        }
        if (c.flows[0].shut && c.flows[1].shut) c.dead = true;  // closed both ways
      }
    }
    for (auto it = connections.begin(); it != connections.end();) {
      if (it->dead) {
        if (it->client >= 0) close(it->client);
        if (it->server >= 0) close(it->server);
        it = connections.erase(it);
      } else {
        ++it;
      }
    }

    // Sleep until a socket is ready, the next release, the end of the blackout or a wake-up.
    auto deadline = now + std::chrono::milliseconds(100);
    if (dark) {
      deadline = std::min(deadline, s.blackout_until);
    } else {
      for (const auto& c : connections) {
        for (int d = 0; d < 2; ++d) {
          // A blocked write is woken by POLLOUT, not by the clock.
          const Flow& f = c.flows[d];
          if (!f.queue.empty() && !c.want_write[d]) {
            deadline = std::min(deadline, f.queue.front().release);
          }
        }
      }
    }
    fds.clear();
    owners.clear();
    fds.push_back({wake_[0], POLLIN, 0});
    fds.push_back({listener_, POLLIN, 0});
    owners.emplace_back(nullptr, 0);
    owners.emplace_back(nullptr, 0);
    for (auto& c : connections) {
      // Reads go on during a blackout: the sender's TCP would keep the bytes for retransmission.
      for (int side = 0; side < 2; ++side) {
        const int fd = side == 0 ? c.client : c.server;
        if (fd < 0) continue;
        short events = 0;
        if (!c.flows[side].source_done) events |= POLLIN;
        if (c.want_write[1 - side]) events |= POLLOUT;  // this fd is the sink of the other flow
        if (events == 0) continue;
        fds.push_back({fd, events, 0});
        owners.emplace_back(&c, side);
      }
    }
    const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - now);
    const int timeout = static_cast<int>(std::max<std::int64_t>(0, wait.count()) + 1);
    if (poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) break;

    if (fds[0].revents & POLLIN) {
      while (read(wake_[0], buffer.data(), buffer.size()) > 0) {
      }
    }
    if (fds[1].revents & POLLIN) {
      for (;;) {
        const int fd = accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        const int one = 1;
        setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        connections.emplace_back();
        connections.back().client = fd;
        std::lock_guard lock(mutex_);
        ++counters_.connections;
        if (Clock::now() < settings_.blackout_until) ++counters_.blackout_connections;
      }
    }
    const auto read_at = Clock::now();
    for (std::size_t i = 2; i < fds.size(); ++i) {
      auto [c, side] = owners[i];
      if (c->dead || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      if (c->flows[side].source_done) continue;
      const int fd = side == 0 ? c->client : c->server;
      const ssize_t n = recv(fd, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      Flow& f = c->flows[side];
      if (n < 0) {
        // A reset on one side is passed on as a reset on the other.
        if (side == 0) {
          reset_close(c->server);
          c->server = -1;
        } else {
          reset_close(c->client);
          c->client = -1;
        }
        c->dead = true;
        continue;
      }
      Chunk k;
      k.release = read_at + ms(s.latency_ms[side]);
      if (n == 0) {
        k.eof = true;
        f.source_done = true;
      } else {
        k.data.assign(buffer.data(), static_cast<std::size_t>(n));
        const LossOptions& loss = s.loss[side];
        const double u = uniform(rng);
        std::lock_guard lock(mutex_);
        ++counters_.chunks;
        if (u < loss.reset_probability) {
          ++counters_.resets;
          reset_close(c->client);
          reset_close(c->server);
          c->client = c->server = -1;
          c->dead = true;
          continue;
        }
        if (u < loss.reset_probability + loss.probability) {
          f.rto_ms =
              f.rto_ms > 0.0 ? std::min(2.0 * f.rto_ms, loss.rto_max_ms) : loss.rto_initial_ms;
          k.release += ms(f.rto_ms);
          ++counters_.chunks_delayed;
        } else {
          f.rto_ms = 0.0;
        }
      }
      // Never before what was read earlier: TCP delivers in order.
      k.release = std::max(k.release, f.last_release);
      f.last_release = k.release;
      f.queue.push_back(std::move(k));
    }
  }
  for (auto& c : connections) {
    if (c.client >= 0) close(c.client);
    if (c.server >= 0) close(c.server);
  }
}

}  // namespace waverley::testing
