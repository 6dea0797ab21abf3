#include "waverley/server/server.hpp"

#include "context.hpp"
#include "http/connection_loop.hpp"
#include "http/request_parser.hpp"
#include "http/request_target.hpp"
#include "http/response_writer.hpp"
#include "random_id.hpp"

#include <chrono>
#include <iostream>
#include <optional>
#include <thread>

namespace waverley::server {
namespace {

ServerConfig validated(ServerConfig c) {
  c.validate();
  return c;
}

// Replicas look for each other's jobs often; a SQLite file has no other writer, and its own
// posts wake the workers at once, so its poll is only a safety net.
std::chrono::milliseconds job_poll(const Store& store) {
  return store.shared() ? std::chrono::milliseconds(250) : std::chrono::milliseconds(2000);
}

}  // namespace

ServerContext::ServerContext(ServerConfig c)
    : config(validated(std::move(c))),
      store(config.db),
      replica(config.replica_id.empty() ? "replica-" + random_id() : config.replica_id),
      vessels(store.database()),
      event_feed(store.shared()
                     ? std::make_unique<PostgresEventFeed>(config.db, store.database(), events)
                     : nullptr),
      missions(store, {config.job_workers, replica, config.job_lease_s, job_poll(store)},
               config.queue_capacity, config.limits, &events,
               [this](const std::string& name) { return vessels.document(name); }),
      campaigns(store,
                {config.campaign_workers,
                 config.campaign_queue,
                 config.campaign_threads,
                 config.max_campaign_runs,
                 config.max_campaign_missions,
                 config.limits,
                 {config.campaign_workers, replica, config.job_lease_s, job_poll(store)}},
                &events, [this](const std::string& name) { return vessels.document(name); }) {}

void ServerContext::log(const std::string& line) {
  if (config.log) {
    config.log(line);
  } else {
    std::cerr << line << std::flush;
  }
}

bool ServerContext::authorize(const httplib::Request& req, httplib::Response& res,
                              const std::string* vehicle) {
  if (!config.tokens) return true;  // --insecure-no-auth
  const auto who = config.tokens->authenticate(req.get_header_value("Authorization"));
  if (!who) {
    res.set_header("WWW-Authenticate", "Bearer");
    send_error(res, ErrorCode::kUnauthorized, "a valid Bearer token is required");
    return false;
  }
  if (who->role == Role::kOperator) return true;
  if (who->role == Role::kViewer) {
    if (req.method == "GET" || req.method == "HEAD") return true;
    send_error(res, ErrorCode::kForbidden, "a viewer token reads, it does not change anything");
    return false;
  }
  if (vehicle && *vehicle == who->vehicle) return true;
  send_error(
      res, ErrorCode::kForbidden,
      vehicle ? "this token is for another vehicle" : "this endpoint needs an operator token");
  return false;
}

struct Server::Impl {
  explicit Impl(ServerConfig c) : ctx(std::move(c)) {
    add_ops_routes(ctx);
    add_mission_routes(ctx);
    add_replan_routes(ctx);
    add_telemetry_routes(ctx);
    add_command_routes(ctx);
    add_tool_routes(ctx);
    add_vessel_routes(ctx);
    add_export_routes(ctx);
    add_campaign_routes(ctx);
    ctx.install_routes();
    http::LoopHooks hooks{
        [this](httplib::Request& req, httplib::Response& res,
               std::chrono::steady_clock::time_point started) { ctx.dispatch(req, res, started); },
        [this](const std::string& method, ErrorCode code, const std::string& message,
               httplib::Response& res) { ctx.reject(method, code, message, res); },
        [](const httplib::Request& req) -> std::size_t {
          return req.method == "POST" && req.path.ends_with("/replan") ? 1 : 0;
        }};
    const ServerConfig& cfg = ctx.config;
    loop = std::make_unique<http::ConnectionLoop>(
        cfg.http, std::vector<std::size_t>{cfg.http_threads, cfg.replan_threads}, std::move(hooks),
        http::ListenOptions{cfg.host, cfg.port, cfg.tls_cert, cfg.tls_key});
  }

  ServerContext ctx;
  std::unique_ptr<http::ConnectionLoop> loop;
  std::thread thread;
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  impl_->ctx.missions.resume_unfinished();
  impl_->ctx.campaigns.resume_unfinished();
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->loop->port(); }

std::vector<RouteInfo> Server::routes() const { return impl_->ctx.routes(); }

void Server::start() {
  impl_->thread = std::thread([this] { impl_->loop->run(); });
}

void Server::run() { impl_->loop->run(); }

void Server::drain(std::chrono::milliseconds grace) {
  impl_->ctx.drain_started = std::chrono::steady_clock::now().time_since_epoch().count();
  impl_->ctx.draining = true;
  impl_->ctx.missions.drain();  // queued jobs stay queued for the next start
  // A running campaign stops at its next run boundary (queued again for the next start).
  impl_->ctx.campaigns.drain();
  impl_->ctx.events.close();  // ends event streams
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (impl_->loop->in_flight() > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  stop();
}

void Server::stop() {
  impl_->ctx.events.close();
  impl_->loop->stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->ctx.campaigns.stop();
  impl_->ctx.missions.stop();
}

std::string Server::answer_raw(std::string_view request_bytes) {
  using State = http::RequestParser::State;
  ServerContext& ctx = impl_->ctx;
  http::RequestParser parser(ctx.config.http);
  std::string input(request_bytes);
  std::string out;
  while (true) {
    State state = parser.feed(input);
    if (state != State::kComplete && state != State::kError) state = parser.end_of_input();
    std::optional<http::ParseError> refusal;
    if (state == State::kError) refusal = parser.error();
    if (state == State::kComplete) refusal = http::body_type_refusal(parser);
    if (refusal) {
      httplib::Response res;
      ctx.reject(parser.head().method, refusal->code, refusal->message, res);
      return out + http::response_bytes(res, false, false);
    }
    if (state != State::kComplete) return out;  // nothing more: the input ended between requests
    httplib::Request req = http::to_handler_request(parser.take());
    httplib::Response res;
    ctx.dispatch(req, res, std::chrono::steady_clock::now());
    const bool streamed = res.content_provider_ && res.is_chunked_content_provider_;
    out += streamed ? http::response_head(res, false) : http::response_bytes(res, true, false);
  }
}

}  // namespace waverley::server
