#include "waverley/server/server.hpp"

#include "context.hpp"
#include "waverley/server/error_json.hpp"
#include "waverley/server/json_text.hpp"

#include <sys/socket.h>

#include <chrono>
#include <iomanip>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>

namespace waverley::server {
namespace {

// Per-request state for the log line and metrics: pre-routing, the handler and the logger all
// run on the same HTTP thread.
thread_local std::chrono::steady_clock::time_point request_start;
thread_local std::string request_route;

const std::string kUnmatched = "unmatched";

// "/v1/missions/{id}/plan.geojson" -> "/v1/missions/([^/]+)/plan\.geojson"
std::string path_regex(const std::string& path) {
  static const std::regex param(R"(\{[^}/]+\})");
  std::string out;
  std::size_t last = 0;
  const auto escape = [&out](const std::string& literal) {
    for (char c : literal) {
      if (std::string_view(".^$|()[]*+?\\").find(c) != std::string_view::npos) out += '\\';
      out += c;
    }
  };
  for (auto it = std::sregex_iterator(path.begin(), path.end(), param);
       it != std::sregex_iterator(); ++it) {
    escape(path.substr(last, static_cast<std::size_t>(it->position()) - last));
    out += "([^/]+)";
    last = static_cast<std::size_t>(it->position() + it->length());
  }
  escape(path.substr(last));
  return out;
}

}  // namespace

void send_error(httplib::Response& res, ErrorCode code, const std::string& message,
                const std::string& field) {
  res.status = http_status(code);
  // Messages may quote what the client sent, invalid UTF-8 included: replace, never throw.
  res.set_content(json_text(error_json(code, message, field)), kJsonType);
}

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(json_text(body), kJsonType);
}

const std::string& current_route() { return request_route.empty() ? kUnmatched : request_route; }

namespace {

ServerConfig validated(ServerConfig c) {
  c.validate();
  return c;
}

std::unique_ptr<httplib::Server> make_http_server(const ServerConfig& c) {
  if (c.tls_cert.empty()) return std::make_unique<httplib::Server>();
  auto server = std::make_unique<httplib::SSLServer>(c.tls_cert.c_str(), c.tls_key.c_str());
  // httplib reports a bad certificate or key only through is_valid().
  if (!server->is_valid()) {
    throw Error(ErrorCode::kInvalidField,
                "cannot load the TLS certificate " + c.tls_cert + " with the key " + c.tls_key,
                "--tls-cert");
  }
  return server;
}

}  // namespace

ServerContext::ServerContext(ServerConfig c)
    : config(validated(std::move(c))),
      store(config.db),
      vessels(store.database()),
      missions(store, config.job_workers, config.queue_capacity, config.limits, &events,
               [this](const std::string& name) { return vessels.document(name); }),
      http_owner_(make_http_server(config)),
      http(*http_owner_) {}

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
  if (vehicle && *vehicle == who->vehicle) return true;
  send_error(
      res, ErrorCode::kForbidden,
      vehicle ? "this token is for another vehicle" : "this endpoint needs an operator token");
  return false;
}

void ServerContext::route(const std::string& path, const std::string& method, Handler handler) {
  routes_.push_back({method, path});
  handlers_[path][method] = [this, path, handler = std::move(handler)](const httplib::Request& req,
                                                                       httplib::Response& res) {
    request_route = path;
    try {
      handler(req, res);
    } catch (const Error& e) {
      send_error(res, e.code(), e.message(), e.field());
    } catch (const std::exception& e) {
      log("internal error on " + req.method + ' ' + path + ": " + e.what() + '\n');
      send_error(res, ErrorCode::kInternal, "internal error");
    }
  };
}

void ServerContext::install_routes() {
  for (const auto& [path, methods] : handlers_) {
    std::string allow;
    for (const auto& [method, handler] : methods) allow += (allow.empty() ? "" : ", ") + method;
    const auto not_allowed = [allow, path](const httplib::Request& req, httplib::Response& res) {
      request_route = path;
      res.set_header("Allow", allow);
      send_error(res, ErrorCode::kMethodNotAllowed,
                 req.method + " is not allowed here; use " + allow);
    };
    const auto pick = [&](const std::string& m) {
      const auto it = methods.find(m);
      return it != methods.end() ? it->second : Handler(not_allowed);
    };
    const std::string pattern = path_regex(path);
    // OPTIONS needs no token: browsers send preflights without credentials.
    const Handler options = options_handler(allow, config.cors_origin);
    http.Options(pattern, [path, options](const httplib::Request& req, httplib::Response& res) {
      request_route = path;
      options(req, res);
    });
    http.Get(pattern, pick("GET"));
    http.Post(pattern, pick("POST"));
    http.Put(pattern, pick("PUT"));
    http.Patch(pattern, pick("PATCH"));
    http.Delete(pattern, pick("DELETE"));
  }
}

struct Server::Impl {
  explicit Impl(ServerConfig c) : ctx(std::move(c)) {}

  ServerContext ctx;
  std::thread thread;
  int port = 0;
  std::atomic<int> in_flight{0};
  socket_t listening = INVALID_SOCKET;

  void setup() {
    httplib::Server& http = ctx.http;
    const std::size_t threads = ctx.config.http_threads;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    http.set_payload_max_length(ctx.config.max_body_bytes);
    http.set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
      request_start = std::chrono::steady_clock::now();
      request_route.clear();
      ++in_flight;
      // While draining only the health check answers (with 503 too), so that load balancers
      // and vehicles see the state instead of a refused connection.
      if (ctx.draining && req.path != "/healthz") {
        res.set_header("Retry-After", "5");
        send_error(res, ErrorCode::kDraining, "the server is shutting down; retry shortly");
        return httplib::Server::HandlerResponse::Handled;
      }
      return httplib::Server::HandlerResponse::Unhandled;
    });
    // Only method, path (no query string) and status: headers carry the tokens.
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - request_start).count();
      ctx.metrics.record_request(req.method, current_route(), res.status, seconds);
      std::ostringstream line;
      line << req.method << ' ' << req.path << ' ' << res.status << ' ' << std::fixed
           << std::setprecision(1) << seconds * 1000.0 << "ms\n";
      ctx.log(line.str());
      --in_flight;
    });
    // Every answer, the errors and 503s above included (httplib runs this before writing any).
    http.set_post_routing_handler([this](const httplib::Request&, httplib::Response& res) {
      add_cors_headers(ctx.config.cors_origin, res);
    });
    // httplib's own errors (no route, body too large) get the one error shape too.
    http.set_error_handler([](const httplib::Request&, httplib::Response& res) {
      if (!res.body.empty()) return;
      if (res.status == 404) {
        send_error(res, ErrorCode::kNotFound, "no such endpoint");
      } else if (res.status == 413) {
        send_error(res, ErrorCode::kTooLarge, "request body too large");
      } else if (res.status == 400) {
        send_error(res, ErrorCode::kParseError, "malformed HTTP request");
      }
    });

    add_ops_routes(ctx);
    add_mission_routes(ctx);
    add_replan_routes(ctx);
    add_telemetry_routes(ctx);
    add_command_routes(ctx);
    add_tool_routes(ctx);
    add_vessel_routes(ctx);
    add_export_routes(ctx);
    ctx.install_routes();
    // The operator page's static files, public (the page itself asks for a token). httplib
    // looks for a file before the routes, so the directory should hold only the page.
    if (!ctx.config.web_dir.empty() && !http.set_mount_point("/", ctx.config.web_dir)) {
      throw Error(ErrorCode::kNotFound, "no web directory " + ctx.config.web_dir, "--web");
    }

    // httplib's listen backlog is compiled into Debian's library at 5: 16 vehicles and an
    // operator page reconnecting at once overflow it, and every dropped SYN costs the client
    // a 1 s retransmit. The listening socket is captured here and its backlog raised below.
    http.set_socket_options([this](socket_t sock) {
      int yes = 1;
      setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
      listening = sock;
    });
    const ServerConfig& c = ctx.config;
    port = c.port == 0 ? http.bind_to_any_port(c.host)
                       : (http.bind_to_port(c.host, c.port) ? c.port : -1);
    // A second listen() on a listening socket only changes its backlog (POSIX, Linux).
    if (port > 0 && listening != INVALID_SOCKET) ::listen(listening, SOMAXCONN);
    if (port <= 0) {
      throw Error(ErrorCode::kInternal,
                  "cannot listen on " + c.host + ":" + std::to_string(c.port));
    }
  }
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  impl_->setup();
  impl_->ctx.missions.resume_unfinished();
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }

std::vector<RouteInfo> Server::routes() const { return impl_->ctx.routes(); }

void Server::start() {
  impl_->thread = std::thread([this] { impl_->ctx.http.listen_after_bind(); });
  // httplib's stop() is a no-op until the listen loop runs, so wait for it; otherwise a quick
  // start()/stop() pair would leave the thread listening forever.
  for (int i = 0; i < 5000 && !impl_->ctx.http.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void Server::run() { impl_->ctx.http.listen_after_bind(); }

void Server::drain(std::chrono::milliseconds grace) {
  impl_->ctx.draining = true;
  impl_->ctx.events.close();  // ends event streams so that their threads come free
  const auto deadline = std::chrono::steady_clock::now() + grace;
  while (impl_->in_flight > 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  stop();
}

void Server::stop() {
  impl_->ctx.events.close();
  impl_->ctx.http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->ctx.missions.stop();
}

}  // namespace waverley::server
