// The agent's ShoreLink over HTTP(S) to waverley-server: one worker thread does every request,
// so the agent's loop never waits on the network. The worker
//  - carries out a requested plan fetch (GET .../vehicles/{v}/plan) or replan attempt
//    (POST .../replan, exactly one attempt per start_replan: retries and back-off are the
//    agent's, in its own time, with the same request_id);
//  - every telemetry_period_s posts up to max_batch queued samples (POST .../telemetry) and
//    forgets them only once the server acknowledged them (2xx);
//  - every command_poll_period_s asks for the operator commands after the last seq it has seen
//    (GET .../commands?after=N) and queues the new ones for take_commands().
// Replies: no answer -> kUnreachable, 4xx -> kRejected, 5xx -> kServerError, 2xx -> kOk; a body
// that is not JSON leaves `body` null and says so in `error`, the status is kept.
#pragma once

#include "waverley/agent/shore_link.hpp"
#include "waverley/protocol/telemetry.hpp"

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace waverley::agent {

// All times are wall-clock seconds.
struct HttpLinkOptions {
  std::string server_url;  // "http://host:port" or "https://host:port", no path
  std::string token;       // the vehicle's bearer token
  std::string mission;     // mission id, as POST /v1/missions returned it
  std::string vehicle;     // this vehicle's id in the mission
  // Per request (connect, send, receive each): short, so that an unreachable server costs the
  // worker little and the destructor returns promptly.
  double request_timeout_s = 5.0;
  double telemetry_period_s = 1.0;     // between telemetry posts (a backlog drains back to back)
  double command_poll_period_s = 1.0;  // between command polls
  std::size_t max_batch = protocol::kMaxTelemetryBatch;  // samples per POST, [1, server limit]
  std::string ca_file;  // https: PEM bundle to verify the server with (empty: system store)
  // Where the link's notes go (a dropped batch, ...); empty: stderr.
  std::function<void(const std::string&)> log;

  // False (and the offending field in *why) when an option is unusable.
  bool IsValid(std::string* why = nullptr) const;
};

class HttpShoreLink : public ShoreLink {
 public:
  // Starts the worker. Throws std::invalid_argument when !options.IsValid().
  explicit HttpShoreLink(HttpLinkOptions options);
  // Stops the worker, cutting a request in flight: returns promptly even with the server down.
  // Samples not yet acknowledged are lost with the link (flush() first).
  ~HttpShoreLink() override;
  HttpShoreLink(const HttpShoreLink&) = delete;
  HttpShoreLink& operator=(const HttpShoreLink&) = delete;

  void start_plan_fetch() override;
  std::optional<LinkReply> poll_plan() override;
  void start_replan(const nlohmann::json& request) override;
  std::optional<LinkReply> poll_replan() override;
  void queue_telemetry(nlohmann::json sample) override;
  std::size_t telemetry_backlog() const override;
  std::vector<nlohmann::json> take_commands() override;
  bool flush(double timeout_s) override;

  // Samples dropped because the server refused their batch (4xx), since the start.
  std::size_t rejected_samples() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Worker;  // the HTTP client and what only the worker thread touches
  void run();
  // The worker's requests, each with the lock held on entry and exit (released around the
  // request); false when there is nothing to do.
  bool fetch_plan(std::unique_lock<std::mutex>& lock);
  bool send_replan(std::unique_lock<std::mutex>& lock);
  bool post_telemetry(std::unique_lock<std::mutex>& lock, Clock::time_point now,
                      Clock::time_point& next_telemetry);
  bool poll_commands(std::unique_lock<std::mutex>& lock, Clock::time_point now,
                     Clock::time_point& next_poll);
  std::optional<LinkReply> take(std::optional<LinkReply>& reply);  // a reply, once
  void log(const std::string& line) const;

  const HttpLinkOptions options_;
  std::unique_ptr<Worker> worker_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;     // the worker: a request, a flush or stop
  std::condition_variable drained_;  // flush(): the backlog shrank
  bool stop_ = false;
  bool worker_done_ = false;
  bool plan_requested_ = false;
  std::optional<LinkReply> plan_reply_;
  std::optional<nlohmann::json> replan_request_;
  std::optional<LinkReply> replan_reply_;
  std::deque<nlohmann::json> telemetry_;  // oldest first; the front ones may be in flight
  bool flush_requested_ = false;
  std::size_t rejected_samples_ = 0;
  std::deque<nlohmann::json> commands_;
  std::int64_t last_seq_ = 0;

  std::thread thread_;  // last: started once everything it uses exists
};

}  // namespace waverley::agent
