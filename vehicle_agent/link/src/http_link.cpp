#include "waverley/agent/http_link.hpp"

#include <httplib.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <utility>

namespace waverley::agent {
namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Ids go into the path: everything but RFC 3986 unreserved characters is percent-encoded.
std::string segment(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

LinkReply to_reply(const httplib::Result& result) {
  LinkReply reply;
  if (!result) {
    reply.status = LinkStatus::kUnreachable;
    reply.error = httplib::to_string(result.error());
    return reply;
  }
  reply.http_status = result->status;
  const int s = result->status;
  // 408 and 429 say "not now" (a deadline missed, a rate limit), not "never": retried as 5xx.
  const bool retry_later = s >= 500 || s == 408 || s == 429;
  reply.status = s >= 200 && s < 300 ? LinkStatus::kOk
                 : retry_later       ? LinkStatus::kServerError
                                     : LinkStatus::kRejected;  // 4xx (and redirects, not followed)
  if (!result->body.empty()) {
    try {
      reply.body = nlohmann::json::parse(result->body);
    } catch (const nlohmann::json::exception& e) {
      reply.error = std::string("the answer is not JSON: ") + e.what();
    }
  }
  if (reply.status != LinkStatus::kOk && reply.error.empty()) {
    reply.error = "HTTP " + std::to_string(s);
    if (reply.body.is_object() && reply.body.contains("error")) {
      const nlohmann::json& e = reply.body["error"];
      const std::string field = e.is_object() ? e.value("field", std::string()) : std::string();
      if (!field.empty()) reply.error += " " + field;
      if (e.is_object()) reply.error += ": " + e.value("message", std::string());
    }
  }
  return reply;
}

}  // namespace

// Only the worker thread uses the client, except stop() (cuts a request in flight; httplib
// makes that safe from another thread).
struct HttpShoreLink::Worker {
  explicit Worker(const HttpLinkOptions& o) : client(o.server_url) {
    // A connect in progress is the one step stop() cannot cut, so it gets at most
    // kMaxConnectSeconds: a TCP handshake slower than that on a local radio link is a dead link.
    set_timeout(std::min(o.request_timeout_s, kMaxConnectSeconds),
                &httplib::Client::set_connection_timeout);
    set_timeout(o.request_timeout_s, &httplib::Client::set_read_timeout);
    set_timeout(o.request_timeout_s, &httplib::Client::set_write_timeout);
    client.set_bearer_token_auth(o.token.c_str());
    if (!o.ca_file.empty()) client.set_ca_cert_path(o.ca_file.c_str());
    base = "/v1/missions/" + segment(o.mission) + "/vehicles/" + segment(o.vehicle);
  }
  static constexpr double kMaxConnectSeconds = 2.0;
  void set_timeout(double s, void (httplib::Client::*setter)(time_t, time_t)) {
    const auto whole = static_cast<time_t>(s);
    (client.*setter)(whole, static_cast<time_t>((s - static_cast<double>(whole)) * 1e6));
  }
  httplib::Client client;
  std::string base;
};

HttpShoreLink::HttpShoreLink(HttpLinkOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw std::invalid_argument("HttpLinkOptions: " + why);
  worker_ = std::make_unique<Worker>(options_);
  thread_ = std::thread([this] { run(); });
}

HttpShoreLink::~HttpShoreLink() {
  std::unique_lock lock(mutex_);
  stop_ = true;
  wake_.notify_all();
  // stop() only cuts a request that is open when it is called, so it is repeated until the
  // worker has seen the flag (a request starting just after one call is cut by the next).
  while (!worker_done_) {
    lock.unlock();
    worker_->client.stop();
    lock.lock();
    drained_.wait_for(lock, std::chrono::milliseconds(20), [this] { return worker_done_; });
  }
  lock.unlock();
  thread_.join();
}

void HttpShoreLink::log(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    std::cerr << "waverley link: " << line << '\n';
  }
}

void HttpShoreLink::start_plan_fetch() {
  std::lock_guard lock(mutex_);
  plan_requested_ = true;
  plan_reply_.reset();
  wake_.notify_all();
}

std::optional<LinkReply> HttpShoreLink::take(std::optional<LinkReply>& reply) {
  std::lock_guard lock(mutex_);
  return std::exchange(reply, std::nullopt);
}

std::optional<LinkReply> HttpShoreLink::poll_plan() { return take(plan_reply_); }

void HttpShoreLink::start_replan(const nlohmann::json& request) {
  std::lock_guard lock(mutex_);
  // At most one attempt is in flight: a start while one is pending replaces its request
  // (the agent only does this for a retry, which carries the same request_id).
  replan_request_ = request;
  replan_reply_.reset();
  wake_.notify_all();
}

std::optional<LinkReply> HttpShoreLink::poll_replan() { return take(replan_reply_); }

void HttpShoreLink::queue_telemetry(nlohmann::json sample) {
  std::lock_guard lock(mutex_);
  telemetry_.push_back(std::move(sample));
  if (telemetry_.size() == 1) wake_.notify_all();  // the worker may be asleep till the next poll
}

std::size_t HttpShoreLink::telemetry_backlog() const {
  std::lock_guard lock(mutex_);
  return telemetry_.size();
}

std::size_t HttpShoreLink::rejected_samples() const {
  std::lock_guard lock(mutex_);
  return rejected_samples_;
}

std::vector<nlohmann::json> HttpShoreLink::take_commands() {
  std::lock_guard lock(mutex_);
  std::vector<nlohmann::json> out(std::make_move_iterator(commands_.begin()),
                                  std::make_move_iterator(commands_.end()));
  commands_.clear();
  return out;
}

bool HttpShoreLink::flush(double timeout_s) {
  std::unique_lock lock(mutex_);
  flush_requested_ = true;  // post now rather than at the next period
  wake_.notify_all();
  return drained_.wait_for(lock, seconds(std::max(0.0, timeout_s)),
                           [this] { return telemetry_.empty(); });
}

void HttpShoreLink::run() {
  Clock::time_point next_telemetry = Clock::now();
  Clock::time_point next_poll = Clock::now();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    // One request per round, most urgent first; each helper unlocks around its request.
    if (fetch_plan(lock) || send_replan(lock)) continue;
    const auto now = Clock::now();
    if (post_telemetry(lock, now, next_telemetry) || poll_commands(lock, now, next_poll)) continue;
    const bool had_telemetry = !telemetry_.empty();
    const auto until = had_telemetry ? std::min(next_poll, next_telemetry) : next_poll;
    wake_.wait_until(lock, until, [&] {
      // A first sample arriving changes the deadline: go round to recompute it.
      return stop_ || plan_requested_ || replan_request_ ||
             (flush_requested_ && !telemetry_.empty()) || (!had_telemetry && !telemetry_.empty());
    });
  }
  worker_done_ = true;
  drained_.notify_all();
}

bool HttpShoreLink::fetch_plan(std::unique_lock<std::mutex>& lock) {
  if (!plan_requested_) return false;
  plan_requested_ = false;
  lock.unlock();
  LinkReply reply = to_reply(worker_->client.Get(worker_->base + "/plan"));
  lock.lock();
  if (!plan_requested_) plan_reply_ = std::move(reply);  // else superseded by a new fetch
  return true;
}

bool HttpShoreLink::send_replan(std::unique_lock<std::mutex>& lock) {
  if (!replan_request_) return false;
  const std::string body = replan_request_->dump();
  replan_request_.reset();
  lock.unlock();
  LinkReply reply =
      to_reply(worker_->client.Post(worker_->base + "/replan", body, "application/json"));
  lock.lock();
  if (!replan_request_) replan_reply_ = std::move(reply);  // else superseded by a retry
  return true;
}

bool HttpShoreLink::post_telemetry(std::unique_lock<std::mutex>& lock, Clock::time_point now,
                                   Clock::time_point& next_telemetry) {
  if (telemetry_.empty() || (now < next_telemetry && !flush_requested_)) return false;
  const std::size_t n = std::min(telemetry_.size(), options_.max_batch);
  nlohmann::json body = {{"samples", nlohmann::json::array()}};
  // Only this thread removes samples, so the first n stay the same while unlocked.
  for (std::size_t i = 0; i < n; ++i) body["samples"].push_back(telemetry_[i]);
  lock.unlock();
  const LinkReply reply = to_reply(worker_->client.Post(
      worker_->base + "/telemetry",
      body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json"));
  lock.lock();
  if (reply.status == LinkStatus::kOk || reply.status == LinkStatus::kRejected) {
    if (reply.status == LinkStatus::kRejected) {
      // The server validates a batch as a whole and will refuse it again: keeping it would
      // block every later sample for ever, so one bad sample costs its batch, not the
      // mission's telemetry.
      rejected_samples_ += n;
      lock.unlock();
      log("telemetry batch of " + std::to_string(n) + " samples refused, dropped: " + reply.error);
      lock.lock();
    }
    telemetry_.erase(telemetry_.begin(), telemetry_.begin() + static_cast<std::ptrdiff_t>(n));
    drained_.notify_all();
    // A backlog (after a dropout) drains back to back; otherwise wait for the period.
    next_telemetry =
        telemetry_.empty() ? Clock::now() + seconds(options_.telemetry_period_s) : Clock::now();
  } else {
    // Unreachable, 5xx, 408 or 429: keep the samples, try again at the next period.
    next_telemetry = Clock::now() + seconds(options_.telemetry_period_s);
    flush_requested_ = false;
  }
  if (telemetry_.empty()) flush_requested_ = false;
  return true;
}

bool HttpShoreLink::poll_commands(std::unique_lock<std::mutex>& lock, Clock::time_point now,
                                  Clock::time_point& next_poll) {
  if (now < next_poll) return false;
  const std::string path = worker_->base + "/commands?after=" + std::to_string(last_seq_);
  lock.unlock();
  const LinkReply reply = to_reply(worker_->client.Get(path));
  lock.lock();
  bool more = false;
  if (reply.status == LinkStatus::kOk && reply.body.is_object() &&
      reply.body.contains("commands") && reply.body["commands"].is_array()) {
    for (const auto& c : reply.body["commands"]) {
      const std::int64_t seq = c.value("seq", std::int64_t{0});
      if (seq <= last_seq_) continue;  // each command once
      last_seq_ = seq;
      commands_.push_back(c);
    }
    more = reply.body.value("more", false);
  }
  next_poll = more ? Clock::now() : Clock::now() + seconds(options_.command_poll_period_s);
  return true;
}

}  // namespace waverley::agent
