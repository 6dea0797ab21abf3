// Routing: the registered endpoints compiled into patterns, and one dispatch that gives every
// request the draining check, 405/OPTIONS handling, the one error shape, CORS, the log line and
// the metrics, whichever handler (or none) answers it.
#include "context.hpp"
#include "http/static_files.hpp"
#include "waverley/server/error_json.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>

namespace waverley::server {
namespace {

// Per-request state for the log line and metrics: dispatch, the handler and the log line all
// run on the same worker thread.
thread_local std::chrono::steady_clock::time_point request_start;
thread_local std::string request_route;

const std::string kUnmatched = "unmatched";
const std::string kRejected = "rejected";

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

void ServerContext::route(const std::string& path, const std::string& method, Handler handler) {
  routes_.push_back({method, path});
  handlers_[path][method] = [this, path, handler = std::move(handler)](const httplib::Request& req,
                                                                       httplib::Response& res) {
    try {
      handler(req, res);
    } catch (const Error& e) {
      // The database away for a moment (a replica's connection being reopened): retry soon.
      if (e.code() == ErrorCode::kUnavailable) res.set_header("Retry-After", "1");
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
    // OPTIONS needs no token: browsers send preflights without credentials.
    compiled_.push_back({std::regex(path_regex(path)), path, methods,
                         options_handler(allow, config.cors_origin), allow});
  }
}

void ServerContext::dispatch(httplib::Request& req, httplib::Response& res,
                             std::chrono::steady_clock::time_point started) {
  request_start = std::chrono::steady_clock::now();
  request_route.clear();
  // While draining only the health check answers (with 503 too), so that load balancers and
  // vehicles see the state instead of a refused connection. Requests already arriving when the
  // drain began are served: their clients were there first.
  if (draining && started.time_since_epoch().count() >= drain_started && req.path != "/healthz") {
    res.set_header("Retry-After", "5");
    send_error(res, ErrorCode::kDraining, "the server is shutting down; retry shortly");
    finish(req, res);
    return;
  }
  for (const CompiledRoute& r : compiled_) {
    if (!std::regex_match(req.path, req.matches, r.pattern)) continue;
    request_route = r.path;
    if (req.method == "OPTIONS") {
      r.options(req, res);
    } else if (const auto it = r.methods.find(req.method == "HEAD" ? "GET" : req.method);
               it != r.methods.end()) {
      it->second(req, res);
    } else {
      res.set_header("Allow", r.allow);
      send_error(res, ErrorCode::kMethodNotAllowed,
                 req.method + " is not allowed here; use " + r.allow);
    }
    finish(req, res);
    return;
  }
  // The operator page's static files, public (the page itself asks for a token).
  const bool read = req.method == "GET" || req.method == "HEAD";
  if (!read || !http::serve_static_file(config.web_dir, req.path, res)) {
    send_error(res, ErrorCode::kNotFound, "no such endpoint");
  }
  finish(req, res);
}

void ServerContext::finish(const httplib::Request& req, httplib::Response& res) {
  add_cors_headers(config.cors_origin, res);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - request_start).count();
  metrics.record_request(req.method, current_route(), res.status, seconds);
  // Only method, path (no query string) and status: headers carry the tokens.
  std::ostringstream line;
  line << req.method << ' ' << req.path << ' ' << res.status << ' ' << std::fixed
       << std::setprecision(1) << seconds * 1000.0 << "ms\n";
  log(line.str());
}

void ServerContext::reject(const std::string& method, ErrorCode code, const std::string& message,
                           httplib::Response& res) {
  send_error(res, code, message);
  add_cors_headers(config.cors_origin, res);
  metrics.record_request(method.empty() ? "-" : method, kRejected, res.status, 0.0);
  log((method.empty() ? "-" : method) + " - " + std::to_string(res.status) + ' ' +
      std::string(error_code_name(code)) + ": " + message + '\n');
}

std::chrono::milliseconds long_poll_wait(const httplib::Request& req) {
  constexpr double kMaxWaitSeconds = 60.0;
  if (!req.has_param("wait")) return {};
  const std::string text = req.get_param_value("wait");
  double wait_s = 0.0;
  try {
    std::size_t used = 0;
    wait_s = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(wait_s) || wait_s < 0) throw std::exception();
  } catch (const std::exception&) {
    throw Error(ErrorCode::kInvalidField, "wait: expected a number of seconds >= 0", "?wait");
  }
  return std::chrono::milliseconds(static_cast<long>(std::min(wait_s, kMaxWaitSeconds) * 1000.0));
}

}  // namespace waverley::server
