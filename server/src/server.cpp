#include "waverley/server/server.hpp"

#include "waverley/protocol/error.hpp"
#include "waverley/server/error_json.hpp"
#include "waverley/server/missions.hpp"
#include "waverley/server/store.hpp"

#include <httplib.h>

#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <thread>

namespace waverley::server {
namespace {

constexpr const char* kJson = "application/json";
// Bounds ?wait so that a client cannot pin an HTTP thread indefinitely.
constexpr double kMaxWaitSeconds = 60.0;

// Request start time for the log line: pre-routing and logging run on the same HTTP thread.
thread_local std::chrono::steady_clock::time_point request_start;

void send_error(httplib::Response& res, ErrorCode code, const std::string& message,
                const std::string& field = {}) {
  res.status = http_status(code);
  res.set_content(error_json(code, message, field).dump(), kJson);
}

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), kJson);
}

}  // namespace

struct Server::Impl {
  explicit Impl(ServerConfig c)
      : config(std::move(c)),
        store(config.db),
        missions(store, config.job_workers, config.queue_capacity) {}

  ServerConfig config;
  Store store;
  MissionService missions;
  httplib::Server http;
  std::thread thread;
  int port = 0;

  void log(const std::string& line) {
    if (config.log) {
      config.log(line);
    } else {
      std::cerr << line << std::flush;
    }
  }

  // True when the caller may go on; otherwise the 401/403 is already written. Operators may
  // do everything; a vehicle token only what concerns its own vehicle (`vehicle`, when the
  // endpoint is about one).
  bool authorize(const httplib::Request& req, httplib::Response& res,
                 const std::string* vehicle = nullptr) {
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
  bool require_operator(const httplib::Request& req, httplib::Response& res) {
    return authorize(req, res);
  }

  void post_mission(const httplib::Request& req, httplib::Response& res) {
    if (!require_operator(req, res)) return;
    const std::string id = missions.create(req.body);
    res.set_header("Location", "/v1/missions/" + id);
    send_json(res, 201, {{"id", id}, {"status", "queued"}});
  }

  void get_mission(const httplib::Request& req, httplib::Response& res) {
    if (!require_operator(req, res)) return;
    const std::string id = req.matches[1];
    double wait_s = 0.0;
    if (req.has_param("wait")) {
      const std::string text = req.get_param_value("wait");
      try {
        std::size_t used = 0;
        wait_s = std::stod(text, &used);
        if (used != text.size() || !std::isfinite(wait_s) || wait_s < 0) throw std::exception();
      } catch (const std::exception&) {
        throw Error(ErrorCode::kInvalidField, "wait: expected a number of seconds >= 0", "?wait");
      }
      wait_s = std::min(wait_s, kMaxWaitSeconds);
    }
    const auto status =
        missions.status(id, std::chrono::milliseconds(static_cast<long>(wait_s * 1000.0)));
    if (!status) throw Error(ErrorCode::kNotFound, "no mission " + id);
    nlohmann::json body = {{"id", id},
                           {"status", status->record.status},
                           {"progress", status->progress},
                           {"created", status->record.created},
                           {"error", nullptr},
                           {"plan_version", nullptr}};
    if (!status->record.error.empty()) {
      body["error"] = nlohmann::json::parse(status->record.error)["error"];
    }
    if (status->plan_version) body["plan_version"] = *status->plan_version;
    send_json(res, 200, body);
  }

  void get_plan(const httplib::Request& req, httplib::Response& res) {
    if (!require_operator(req, res)) return;
    const std::string id = req.matches[1];
    const auto mission = store.mission(id);
    if (!mission) throw Error(ErrorCode::kNotFound, "no mission " + id);
    const auto plan = missions.latest_plan(id);
    if (!plan) {
      throw Error(ErrorCode::kNotFound,
                  "mission " + id + " has no plan yet (status " + mission->status + ")");
    }
    nlohmann::json body = nlohmann::json::parse(plan->json);
    body["plan_version"] = plan->version;
    send_json(res, 200, body);
  }

  void get_vehicle_plan(const httplib::Request& req, httplib::Response& res) {
    const std::string id = req.matches[1];
    const std::string vehicle = req.matches[2];
    // Checked before the lookup so that a vehicle learns nothing about other vehicles' missions.
    if (!authorize(req, res, &vehicle)) return;
    const auto plan = missions.latest_plan(id);
    if (!plan) throw Error(ErrorCode::kNotFound, "no plan for mission " + id);
    const nlohmann::json full = nlohmann::json::parse(plan->json);
    for (const auto& v : full["vehicles"]) {
      if (v["id"] == vehicle) {
        send_json(res, 200,
                  {{"mission", id},
                   {"plan_version", plan->version},
                   {"status", full["status"]},
                   {"method", full["method"]},
                   {"vehicle", v}});
        return;
      }
    }
    throw Error(ErrorCode::kNotFound, "mission " + id + " has no vehicle " + vehicle);
  }

  // Wraps a handler so that every waverley::Error becomes the one error shape.
  httplib::Server::Handler guarded(void (Impl::*handler)(const httplib::Request&,
                                                         httplib::Response&)) {
    return [this, handler](const httplib::Request& req, httplib::Response& res) {
      try {
        (this->*handler)(req, res);
      } catch (const Error& e) {
        send_error(res, e.code(), e.message(), e.field());
      } catch (const std::exception& e) {
        log("internal error on " + req.method + ' ' + req.path + ": " + e.what() + '\n');
        send_error(res, ErrorCode::kInternal, "internal error");
      }
    };
  }

  // Registers `handler` for `method` on `pattern` and 405 for every other method, so that a
  // wrong method is told apart from an unknown path.
  void route(const std::string& pattern, const std::string& method,
             httplib::Server::Handler handler) {
    const auto not_allowed = [method](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Allow", method);
      send_error(res, ErrorCode::kMethodNotAllowed,
                 req.method + " is not allowed here; use " + method);
    };
    const auto pick = [&](const std::string& m) {
      return m == method ? handler : httplib::Server::Handler(not_allowed);
    };
    http.Get(pattern, pick("GET"));
    http.Post(pattern, pick("POST"));
    http.Put(pattern, pick("PUT"));
    http.Patch(pattern, pick("PATCH"));
    http.Delete(pattern, pick("DELETE"));
  }

  void setup() {
    const std::size_t threads = config.http_threads;
    http.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
    http.set_payload_max_length(config.max_body_bytes);
    http.set_pre_routing_handler([](const httplib::Request&, httplib::Response&) {
      request_start = std::chrono::steady_clock::now();
      return httplib::Server::HandlerResponse::Unhandled;
    });
    // Only method, path (no query string) and status: headers carry the tokens.
    http.set_logger([this](const httplib::Request& req, const httplib::Response& res) {
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                                  request_start)
                            .count();
      std::ostringstream line;
      line << req.method << ' ' << req.path << ' ' << res.status << ' ' << std::fixed
           << std::setprecision(1) << ms << "ms\n";
      log(line.str());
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

    route("/healthz", "GET", [](const httplib::Request&, httplib::Response& res) {
      send_json(res, 200, {{"status", "ok"}});
    });
    route("/v1/missions", "POST", guarded(&Impl::post_mission));
    route(R"(/v1/missions/([^/]+))", "GET", guarded(&Impl::get_mission));
    route(R"(/v1/missions/([^/]+)/plan)", "GET", guarded(&Impl::get_plan));
    route(R"(/v1/missions/([^/]+)/vehicles/([^/]+)/plan)", "GET", guarded(&Impl::get_vehicle_plan));

    port = config.port == 0 ? http.bind_to_any_port(config.host)
                            : (http.bind_to_port(config.host, config.port) ? config.port : -1);
    if (port <= 0) {
      throw Error(ErrorCode::kInternal,
                  "cannot listen on " + config.host + ":" + std::to_string(config.port));
    }
  }
};

Server::Server(ServerConfig config) : impl_(std::make_unique<Impl>(std::move(config))) {
  impl_->setup();
  impl_->missions.resume_unfinished();
}

Server::~Server() { stop(); }

int Server::port() const { return impl_->port; }

void Server::start() {
  impl_->thread = std::thread([this] { impl_->http.listen_after_bind(); });
  // httplib's stop() is a no-op until the listen loop runs, so wait for it; otherwise a quick
  // start()/stop() pair would leave the thread listening forever.
  for (int i = 0; i < 5000 && !impl_->http.is_running(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void Server::run() { impl_->http.listen_after_bind(); }

void Server::stop() {
  impl_->http.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
  impl_->missions.stop();
}

}  // namespace waverley::server
