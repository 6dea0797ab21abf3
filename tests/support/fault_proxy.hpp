// A fault-injecting TCP proxy on loopback for the link tests (issue 11 part 7): this machine's
// kernel has no netem qdisc ("Error: Specified qdisc kind is unknown." from
// `tc qdisc add dev lo root netem ...`, also inside `unshare -rn`), so the faults a Wi-Fi link
// puts on TCP are made here, between a real client and a real server. One poll() thread forwards
// bytes both ways and, per direction:
//  - latency: every chunk read is forwarded D ms later, in order;
//  - loss: TCP does not lose bytes silently, it retransmits; what the application sees of a
//    lost segment is a stall. So with probability p a chunk is held back for a retransmission
//    timeout (rto_initial_ms, doubling on consecutive losses up to rto_max_ms), and everything
//    after it waits behind it (head-of-line blocking); with probability reset_probability the
//    connection is reset instead (RST both ways, as a middlebox giving up does);
//  - blackout: for T seconds nothing is forwarded either way and new connections are accepted
//    but not connected upstream (a dead link: no RST, no FIN, the client waits); what was sent
//    meanwhile is delivered, in order, when the link comes back (TCP's retransmissions), so a
//    request a client gave up on may still reach the server.
// Settings can change while it runs; the RNG is seeded (reproducible fault sequences for one
// sequence of reads). Test support only: unbounded buffers, loopback only.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>
#include <thread>

namespace waverley::testing {

enum class Direction { kToServer, kToClient, kBoth };

struct LossOptions {
  double probability = 0.0;        // of a chunk being held back for a retransmission timeout
  double reset_probability = 0.0;  // of a chunk resetting its connection instead
  double rto_initial_ms = 200.0;
  double rto_max_ms = 1000.0;
};

struct FaultCounters {
  std::uint64_t connections = 0;           // accepted
  std::uint64_t blackout_connections = 0;  // of those, accepted during a blackout
  std::uint64_t upstream_failures = 0;     // connects to the server refused
  std::uint64_t bytes_to_server = 0;       // forwarded
  std::uint64_t bytes_to_client = 0;
  std::uint64_t chunks = 0;          // reads forwarded (or held), both ways
  std::uint64_t chunks_delayed = 0;  // held back by loss
  std::uint64_t resets = 0;          // connections reset by loss
  std::uint64_t blackouts = 0;
};

class FaultProxy {
 public:
  // Listens on 127.0.0.1 (an ephemeral port) and forwards to 127.0.0.1:upstream_port. Throws
  // std::system_error when it cannot listen.
  explicit FaultProxy(int upstream_port, std::uint64_t seed = 1);
  // Stops the thread and closes every connection.
  ~FaultProxy();
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;

  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }

  // Throw std::invalid_argument for a negative or non-finite value, or a probability outside
  // [0, 1] (loss + reset at most 1).
  void set_latency(double ms, Direction d = Direction::kBoth);
  void set_loss(const LossOptions& loss, Direction d = Direction::kBoth);
  // Nothing goes through for `seconds` from now (a later call replaces the end).
  void blackout(double seconds);
  bool in_blackout() const;

  FaultCounters counters() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Settings {
    double latency_ms[2] = {0.0, 0.0};  // [kToServer, kToClient]
    LossOptions loss[2];
    Clock::time_point blackout_until{};
  };
  void run();
  void wake();

  int upstream_port_;
  int listener_ = -1;
  int port_ = 0;
  int wake_[2] = {-1, -1};  // a pipe: settings changed, or stop
  std::uint64_t seed_;
  mutable std::mutex mutex_;  // settings_ and counters_
  Settings settings_;
  FaultCounters counters_;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: started once everything it uses exists
};

}  // namespace waverley::testing
