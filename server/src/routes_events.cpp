// GET /v1/missions/{id}/events and /v1/campaigns/{id}/events: the bus's events of a mission or
// a campaign as server-sent events (text/event-stream) for the operator page. Each open stream
// holds a thread of its own (not an HTTP worker), so streams are capped (--max-event-streams).
#include "context.hpp"
#include "telemetry.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <atomic>
#include <memory>

namespace waverley::server {
namespace {

// A comment line at least this often, so that proxies keep the connection and a client that
// went away is noticed (its socket write fails) within this time.
constexpr std::chrono::milliseconds kHeartbeat{15000};
// How soon a stream notices that its client has gone.
constexpr std::chrono::milliseconds kLeftCheck{500};
// Reconnection delay suggested to EventSource clients.
constexpr int kRetryMs = 3000;

std::string format_events(const std::vector<std::shared_ptr<const Event>>& events) {
  std::string out;
  for (const auto& e : events) out += e->text;
  return out;
}

std::uint64_t parse_event_id(const std::string& text, const std::string& field) {
  try {
    std::size_t used = 0;
    if (!text.empty() && text[0] != '-') {
      const unsigned long long v = std::stoull(text, &used);
      if (used == text.size()) return v;
    }
  } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): answered below
  }
  throw Error(ErrorCode::kInvalidField, field + ": expected an event id (integer >= 0)", field);
}

// Where the stream starts: Last-Event-ID (set by a reconnecting EventSource) wins over ?since
// (the URL an EventSource was opened with never changes).
std::uint64_t resume_after(const httplib::Request& req) {
  if (req.has_header("Last-Event-ID")) {
    return parse_event_id(req.get_header_value("Last-Event-ID"), "Last-Event-ID");
  }
  if (req.has_param("since")) return parse_event_id(req.get_param_value("since"), "?since");
  return 0;
}

bool once_param(const httplib::Request& req) {
  if (!req.has_param("once")) return false;
  const std::string v = req.get_param_value("once");
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false") return false;
  throw Error(ErrorCode::kInvalidField, "once: expected 1 or 0", "?once");
}

struct StreamState {
  std::uint64_t last_id = 0;
  std::chrono::steady_clock::time_point last_write;
  bool opened = false;
};

// The stream of the bus's events under `id` (a mission's or a campaign's), once the caller has
// checked the token and that `id` exists. The cap counts the streams of both routes.
void serve_event_stream(ServerContext& ctx,
                        const std::shared_ptr<std::atomic<std::size_t>>& open_streams,
                        std::size_t cap, const std::string& id, const httplib::Request& req,
                        httplib::Response& res) {
  const std::uint64_t after = resume_after(req);
  res.set_header("Cache-Control", "no-cache");
  if (once_param(req)) {
    res.status = 200;
    res.set_content(format_events(ctx.events.since(id, after)), "text/event-stream");
    return;
  }
  if (open_streams->fetch_add(1) >= cap) {
    open_streams->fetch_sub(1);
    res.set_header("Retry-After", "5");
    throw Error(ErrorCode::kQueueFull,
                "too many open event streams (at most " + std::to_string(cap) + "); retry later");
  }
  auto state = std::make_shared<StreamState>();
  state->last_id = after;
  res.status = 200;
  res.set_chunked_content_provider(
      "text/event-stream",
      [&ctx, id, state](std::size_t, httplib::DataSink& sink) {
        const auto now = std::chrono::steady_clock::now();
        if (!state->opened) {
          // Something at once, so that the client knows the stream is open.
          state->opened = true;
          state->last_write = now;
          const std::string hello = "retry: " + std::to_string(kRetryMs) + "\n: open\n\n";
          return sink.write(hello.data(), hello.size());
        }
        const auto quiet =
            std::chrono::duration_cast<std::chrono::milliseconds>(now - state->last_write);
        // Waits in short slices, so that a client that left frees its stream (and its
        // thread) within kLeftCheck rather than at the next heartbeat.
        if (!sink.is_writable()) return false;
        const auto wait = std::clamp(kHeartbeat - quiet, std::chrono::milliseconds(0), kLeftCheck);
        const auto events = ctx.events.since(id, state->last_id, wait);
        if (events.empty()) {
          if (ctx.events.closed()) {  // server stopping or draining: end the stream
            sink.done();
            return true;
          }
          if (std::chrono::steady_clock::now() - state->last_write < kHeartbeat) return true;
          state->last_write = std::chrono::steady_clock::now();
          static const std::string heartbeat = ": keep-alive\n\n";
          return sink.write(heartbeat.data(), heartbeat.size());
        }
        state->last_id = events.back()->id;
        state->last_write = std::chrono::steady_clock::now();
        const std::string text = format_events(events);
        return sink.write(text.data(), text.size());
      },
      // Runs when the stream is done with the response (ended, failed or the client left).
      [open_streams](bool) { open_streams->fetch_sub(1); });
}

}  // namespace

void add_event_routes(ServerContext& ctx) {
  auto open_streams = std::make_shared<std::atomic<std::size_t>>(0);
  const std::size_t cap = ctx.config.http.max_event_streams;

  ctx.route("/v1/missions/{id}/events", "GET",
            [&ctx, open_streams, cap](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              if (!ctx.store.mission(id)) throw Error(ErrorCode::kNotFound, "no mission " + id);
              serve_event_stream(ctx, open_streams, cap, id, req, res);
            });
  // A campaign's status and progress events (campaigns.cpp publishes them under its id).
  ctx.route("/v1/campaigns/{id}/events", "GET",
            [&ctx, open_streams, cap](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              const std::string id = req.matches[1];
              if (!ctx.campaigns.exists(id)) throw Error(ErrorCode::kNotFound, "no campaign " + id);
              serve_event_stream(ctx, open_streams, cap, id, req, res);
            });
}

}  // namespace waverley::server
