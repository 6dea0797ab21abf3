#include "connection_loop.hpp"

#include "connection.hpp"
#include "listen_socket.hpp"
#include "request_parser.hpp"
#include "request_target.hpp"
#include "response_writer.hpp"
#include "socket.hpp"
#include "stream_runner.hpp"
#include "waverley/server/job_pool.hpp"

#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <mutex>
#include <unordered_map>
#include <utility>
#include <vector>

namespace waverley::server::http {
namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint64_t kListenerId = 0;
constexpr std::uint64_t kWakeId = 1;
constexpr std::size_t kReadChunk = 64u << 10;
// Connections beyond max_connections that still get an answer (503) before being closed; past
// this many more, they are closed at once, so that a connect flood cannot use up descriptors.
constexpr std::size_t kRejectSlack = 64;
constexpr auto kSweepEvery = std::chrono::milliseconds(100);

}  // namespace

struct ConnectionLoop::Impl {
  Impl(const HttpLimits& l, const std::vector<std::size_t>& lanes, LoopHooks h,
       const ListenOptions& where)
      : limits(l),
        hooks(std::move(h)),
        tls(where.tls_cert.empty() ? nullptr
                                   : std::make_unique<TlsContext>(where.tls_cert, where.tls_key)),
        listener(where.host, where.port),
        streams(std::make_unique<StreamRunner>(limits.write_timeout)) {
    for (const std::size_t workers : lanes) {
      pools.push_back(std::make_unique<JobPool>(workers, limits.max_queued_requests));
    }
    if (pools.empty()) pools.push_back(std::make_unique<JobPool>(1, limits.max_queued_requests));
    // Descriptors beyond the connections: the store, the log, the stream runner's sockets.
    const std::size_t descriptors = raise_descriptor_limit();
    const std::size_t reserve = kRejectSlack + 64;
    if (descriptors > reserve) {
      limits.max_connections = std::min(limits.max_connections, descriptors - reserve);
    }
    // OpenSSL writes with write(2), without MSG_NOSIGNAL: a client gone mid-answer must not
    // kill the server with SIGPIPE (plain sockets are written with MSG_NOSIGNAL).
    if (tls) std::signal(SIGPIPE, SIG_IGN);
    epoll = ::epoll_create1(EPOLL_CLOEXEC);
    wake = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    watch(listener.fd(), kListenerId, EPOLLIN);
    watch(wake, kWakeId, EPOLLIN);
  }

  ~Impl() {
    // Running handlers finish; their answers are dropped with the connections.
    for (auto& pool : pools) pool->stop();
    streams.reset();  // joins the streams (the event bus is closed by now), then their sockets
    conns.clear();
    ::close(wake);
    ::close(epoll);
  }

  HttpLimits limits;
  LoopHooks hooks;
  std::unique_ptr<TlsContext> tls;
  ListenSocket listener;
  std::vector<std::unique_ptr<JobPool>> pools;  // one per lane
  std::unique_ptr<StreamRunner> streams;
  int epoll = -1;
  int wake = -1;
  std::atomic<bool> stopping{false};
  std::atomic<std::size_t> active{0};  // requests begun and not yet answered
  std::uint64_t next_id = 2;
  std::unordered_map<std::uint64_t, Connection> conns;
  std::unordered_map<std::string, std::size_t> per_client;
  std::size_t body_in_use = 0;
  std::mutex done_mutex;
  std::vector<Completion> done;

  void watch(int fd, std::uint64_t id, std::uint32_t events) const {
    epoll_event e{};
    e.events = events;
    e.data.u64 = id;
    ::epoll_ctl(epoll, EPOLL_CTL_ADD, fd, &e);
  }

  void post(Completion c) {
    {
      std::lock_guard lock(done_mutex);
      done.push_back(std::move(c));
    }
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake, &one, sizeof one);
  }

  void run() {
    std::array<epoll_event, 256> events{};
    auto next_sweep = Clock::now() + kSweepEvery;
    while (!stopping) {
      const int n = ::epoll_wait(epoll, events.data(), static_cast<int>(events.size()),
                                 static_cast<int>(kSweepEvery.count()));
      for (int i = 0; i < n; ++i) {
        const std::uint64_t id = events[i].data.u64;
        if (id == kListenerId) {
          accept_all();
        } else if (id == kWakeId) {
          std::uint64_t count;
          [[maybe_unused]] const ssize_t r = ::read(wake, &count, sizeof count);
        } else {
          on_event(id, events[i].events);
        }
      }
      take_completions();
      if (Clock::now() >= next_sweep) {
        sweep(Clock::now());
        next_sweep = Clock::now() + kSweepEvery;
      }
    }
  }

  void accept_all() {
    while (true) {
      sockaddr_storage addr{};
      socklen_t len = sizeof addr;
      const int fd = ::accept4(listener.fd(), reinterpret_cast<sockaddr*>(&addr), &len,
                               SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) {
        if (errno == EINTR || errno == ECONNABORTED) continue;
        return;  // EAGAIN; or out of descriptors, which the connection cap is there to prevent
      }
      const auto [address, port] = peer_address(addr);
      if (conns.size() >= limits.max_connections + kRejectSlack) {
        ::close(fd);
        continue;
      }
      int yes = 1;
      ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
      const std::uint64_t id = next_id++;
      Connection& c =
          conns.try_emplace(id, std::make_unique<Socket>(fd, tls.get()), address, port, limits)
              .first->second;
      watch(fd, id, EPOLLIN | EPOLLOUT | EPOLLRDHUP | EPOLLET);
      if (conns.size() > limits.max_connections) {
        answer_error(id, c, ErrorCode::kQueueFull,
                     "the server has " + std::to_string(limits.max_connections) +
                         " connections open, its most; retry shortly");
      } else if (per_client[address] >= limits.max_connections_per_client) {
        answer_error(id, c, ErrorCode::kRateLimited,
                     "this client has " + std::to_string(limits.max_connections_per_client) +
                         " connections open, the most one client may; close some or retry");
      } else {
        ++per_client[address];
        c.counted = true;
      }
    }
  }

  void on_event(std::uint64_t id, std::uint32_t events) {
    Connection* c = find(id);
    if (c == nullptr || !handshake(id, *c)) return;
    if ((events & (EPOLLIN | EPOLLRDHUP | EPOLLHUP | EPOLLERR)) != 0) on_readable(id);
    // Either event may unblock a write: TLS may need to read before it can write.
    on_writable(id);
  }

  // TLS: drives the handshake; false while it is not done (or the connection was closed).
  bool handshake(std::uint64_t id, Connection& c) {
    if (c.handshaken) return true;
    const Io r = c.sock->handshake();
    if (r == Io::kDone) {
      c.handshaken = true;
      return true;
    }
    if (r != Io::kWouldBlock) close(id);  // not TLS (plain HTTP on the TLS port), or refused
    return false;
  }

  Connection* find(std::uint64_t id) {
    const auto it = conns.find(id);
    return it == conns.end() ? nullptr : &it->second;
  }

  void on_readable(std::uint64_t id) {
    Connection* c = find(id);
    if (c == nullptr || c->phase == Phase::kStreaming) return;
    char buf[kReadChunk];
    while (true) {
      // While an answer is pending, a pipelining client's next request waits here, bounded.
      if (c->phase != Phase::kReading && c->phase != Phase::kLingering &&
          c->in.size() >= limits.max_head_bytes) {
        c->read_more = true;
        return;
      }
      std::size_t n = 0;
      const Io r = c->sock->recv(buf, sizeof buf, n);
      if (r == Io::kDone) {
        if (c->phase == Phase::kLingering) continue;
        c->in.append(buf, n);
        if (c->phase == Phase::kReading && !process_input(id, *c)) {
          // Answered or handed to a worker before the socket was drained: read the rest later.
          if (Connection* still = find(id)) still->read_more = true;
          return;
        }
        continue;
      }
      if (r == Io::kClosed) {
        c->peer_done = true;
        break;
      }
      if (r == Io::kWouldBlock) break;
      close(id);  // reset by the peer
      return;
    }
    c->read_more = false;
    if (!c->peer_done) return;
    if (c->phase == Phase::kLingering) {
      close(id);
    } else if (c->phase == Phase::kReading) {
      const auto state = c->parser.end_of_input();
      if (state == RequestParser::State::kError) {
        answer_error(id, *c, c->parser.error().code, c->parser.error().message);
      } else {
        close(id);  // closed between requests: the normal end of a connection
      }
    }
  }

  // Feeds what has arrived to the parser; false when the connection was closed or answered.
  bool process_input(std::uint64_t id, Connection& c) {
    using State = RequestParser::State;
    const State before = c.parser.state();
    const State state = c.parser.feed(c.in);
    if (before == State::kIdle && state != State::kIdle) {
      c.since = c.started = Clock::now();
      begin_request(c);
    }
    const bool head_done = state == State::kBody || state == State::kComplete;
    if (head_done && (before == State::kIdle || before == State::kHead)) {
      c.since = Clock::now();
      c.method = c.parser.head().method;
      if (const auto refusal = body_type_refusal(c.parser)) {
        answer_error(id, c, refusal->code, refusal->message);
        return false;
      }
    }
    if (state == State::kError) {
      answer_error(id, c, c.parser.error().code, c.parser.error().message);
      return false;
    }
    if (head_done && !reserve_body(id, c)) return false;
    if (c.parser.wants_continue() && !c.continue_sent) {
      c.continue_sent = true;
      static const std::string kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
      std::size_t sent = 0;  // a fresh socket takes 25 bytes; if not, the client sends anyway
      c.sock->send(kContinue.data(), kContinue.size(), sent);
    }
    if (state == State::kComplete) {
      dispatch(id, c);
      return false;
    }
    return true;
  }

  bool reserve_body(std::uint64_t id, Connection& c) {
    const std::size_t want = c.parser.body_bytes_expected();
    if (want <= c.reserved) return true;
    if (body_in_use + (want - c.reserved) > limits.body_budget_bytes) {
      answer_error(id, c, ErrorCode::kQueueFull,
                   "the server is receiving as many request bodies as it holds at once; retry "
                   "shortly");
      return false;
    }
    body_in_use += want - c.reserved;
    c.reserved = want;
    return true;
  }

  void dispatch(std::uint64_t id, Connection& c) {
    ParsedRequest parsed = c.parser.take();
    c.phase = Phase::kHandling;
    c.continue_sent = false;
    const bool keep_alive =
        parsed.keep_alive && !c.peer_done && c.served + 1 < limits.keepalive_max_requests;
    const bool head_only = parsed.method == "HEAD";
    auto req = std::make_shared<httplib::Request>(to_handler_request(std::move(parsed)));
    req->remote_addr = c.client;
    req->remote_port = c.client_port;
    const std::size_t lane = hooks.lane ? hooks.lane(*req) : 0;
    const bool queued =
        pools.at(lane < pools.size() ? lane : 0)
            ->try_submit([this, id, req, keep_alive, head_only, started = c.started] {
              auto res = std::make_shared<httplib::Response>();
              try {
                hooks.handle(*req, *res, started);
              } catch (const std::exception&) {
                *res = httplib::Response();
                res->status = 500;
              }
              Completion answer{id, {}, keep_alive, nullptr, false};
              if (res->content_provider_ && res->is_chunked_content_provider_) {
                answer.bytes = response_head(*res, false);
                answer.stream = std::move(res);
              } else {
                answer.bytes = response_bytes(*res, keep_alive, head_only);
              }
              post(std::move(answer));
            });
    if (!queued) {
      answer_error(id, c, ErrorCode::kQueueFull,
                   "the server has as many requests waiting as it queues; retry shortly");
    }
  }

  void take_completions() {
    std::vector<Completion> batch;
    {
      std::lock_guard lock(done_mutex);
      batch.swap(done);
    }
    for (Completion& d : batch) {
      Connection* c = find(d.id);
      if (d.stream_ended) {
        if (c != nullptr) close(d.id);
        continue;
      }
      if (c == nullptr) continue;
      body_in_use -= c->reserved;
      c->reserved = 0;
      if (d.stream) {
        start_stream(d.id, *c, std::move(d));
      } else {
        write_answer(d.id, *c, std::move(d.bytes), d.keep_alive);
      }
    }
  }

  void start_stream(std::uint64_t id, Connection& c, Completion d) {
    end_request(c);  // answered: the stream that follows is not a request in flight
    c.phase = Phase::kStreaming;
    ::epoll_ctl(epoll, EPOLL_CTL_DEL, c.sock->fd(), nullptr);
    streams->start(c.sock.get(), std::move(d.stream), std::move(d.bytes), [this, id] {
      post(Completion{id, {}, false, nullptr, true});
    });
  }

  void write_answer(std::uint64_t id, Connection& c, std::string bytes, bool keep_alive) {
    c.out = std::move(bytes);
    c.out_sent = 0;
    c.keep_alive = keep_alive;
    c.phase = Phase::kWriting;
    c.since = Clock::now();
    on_writable(id);
  }

  void answer_error(std::uint64_t id, Connection& c, ErrorCode code, const std::string& message) {
    httplib::Response res;
    hooks.reject(c.method, code, message, res);
    body_in_use -= c.reserved;
    c.reserved = 0;
    write_answer(id, c, response_bytes(res, false, false), false);
  }

  void on_writable(std::uint64_t id) {
    Connection* c = find(id);
    if (c == nullptr || c->phase != Phase::kWriting || !c->handshaken) return;
    while (c->out_sent < c->out.size()) {
      std::size_t n = 0;
      const Io r = c->sock->send(c->out.data() + c->out_sent, c->out.size() - c->out_sent, n);
      if (r == Io::kWouldBlock) return;  // the next socket event continues it
      if (r != Io::kDone) {
        close(id);
        return;
      }
      c->out_sent += n;
    }
    std::string().swap(c->out);
    end_request(*c);
    ++c->served;
    c->since = Clock::now();
    c->method.clear();
    if (!c->keep_alive) {
      c->phase = Phase::kLingering;
      c->sock->shutdown_write();
      on_readable(id);  // discard what is there; closes at once if the client has gone
      return;
    }
    c->phase = Phase::kReading;
    if (!c->in.empty() && !process_input(id, *c)) return;
    if (c->read_more || c->peer_done) on_readable(id);
  }

  void sweep(Clock::time_point now) {
    std::vector<std::uint64_t> expired;
    for (const auto& [id, c] : conns) {
      if (now - c.since > wait_limit(c, limits)) expired.push_back(id);
    }
    for (std::uint64_t id : expired) {
      Connection& c = conns.at(id);
      const auto state = c.parser.state();
      if (c.phase == Phase::kReading && state == RequestParser::State::kHead) {
        answer_error(id, c, ErrorCode::kTimeout,
                     "the request head did not arrive within " +
                         std::to_string(limits.head_timeout.count()) + " ms");
      } else if (c.phase == Phase::kReading && state == RequestParser::State::kBody) {
        answer_error(id, c, ErrorCode::kTimeout,
                     "the request body did not arrive within " +
                         std::to_string(limits.body_timeout.count()) + " ms");
      } else {
        close(id);  // idle, not reading its answer, or done lingering
      }
    }
  }

  // A request is in flight from its first byte until its answer is written (for drain).
  void begin_request(Connection& c) {
    if (!c.active) ++active;
    c.active = true;
  }
  void end_request(Connection& c) {
    if (c.active) --active;
    c.active = false;
  }

  void close(std::uint64_t id) {
    const auto it = conns.find(id);
    if (it == conns.end()) return;
    Connection& c = it->second;  // its socket closes with it, and leaves the epoll set
    end_request(c);
    body_in_use -= c.reserved;
    if (c.counted) {
      const auto pc = per_client.find(c.client);
      if (--pc->second == 0) per_client.erase(pc);
    }
    conns.erase(it);
  }
};

ConnectionLoop::ConnectionLoop(const HttpLimits& limits, const std::vector<std::size_t>& lanes,
                               LoopHooks hooks, const ListenOptions& where)
    : impl_(std::make_unique<Impl>(limits, lanes, std::move(hooks), where)) {}

ConnectionLoop::~ConnectionLoop() = default;

int ConnectionLoop::port() const { return impl_->listener.port(); }

void ConnectionLoop::run() { impl_->run(); }

void ConnectionLoop::stop() {
  impl_->stopping = true;
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(impl_->wake, &one, sizeof one);
}

std::size_t ConnectionLoop::in_flight() const { return impl_->active; }

}  // namespace waverley::server::http
