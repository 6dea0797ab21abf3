// waverley-loadtest: load on a running waverley-server as a fleet would put it (issue 4's
// benchmark). Creates a mission with V vehicles (default: the medium example with V copies of
// its vehicle, asv-1..asv-V), waits for the initial plan and records its time, then runs V
// simulated vehicles for S seconds: each posts telemetry at 1 Hz and sends replan requests in a
// loop, advancing through its route (complete the next task, report from there with the planned
// energy so far; at the end of the route start over from home). Prints latency percentiles per
// endpoint, errors by endpoint and status, requests/s, the initial planning time and the ratio
// replan p50 / initial planning. Progress goes to stderr; the summary to stdout.
// Issue 11: meanwhile, optionally, idle sockets, slowloris connections and SSE subscribers hold
// server connections (abuse.hpp), and /healthz is probed periodically throughout (the
// availability figure): the summary gets their counters and the probes' latencies.
#include "abuse.hpp"
#include "waverley/protocol/command_line.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/mission_io.hpp"

#include <httplib.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using Clock = std::chrono::steady_clock;
using json = nlohmann::json;

constexpr const char* kTelemetry = "POST /v1/missions/{id}/vehicles/{vid}/telemetry";
constexpr const char* kReplan = "POST /v1/missions/{id}/vehicles/{vid}/replan";
constexpr const char* kVehiclePlan = "GET /v1/missions/{id}/vehicles/{vid}/plan";
constexpr double kPi = 3.14159265358979323846;

struct Options {
  std::string server = "http://127.0.0.1:8080";
  std::string token;
  int vehicles = 16;
  double duration_s = 60.0;
  std::string mission = WAVERLEY_DEFAULT_MISSION;
  std::string planner_mode;  // empty: the mission's own (flight unless it says otherwise)
  bool json_out = false;
  double replan_interval_s = 0.0;
  double plan_wait_s = 600.0;
  int idle_sockets = 0;
  int slowloris = 0;
  double slowloris_interval_s = 1.0;
  int sse = 0;
  double sse_timeout_s = 5.0;
  double healthz_interval_s = 0.5;  // 0: no probes
  double healthz_timeout_s = 5.0;
  std::string acks;  // file of the acknowledged writes (--acks); empty: none
};

// host and port of an http:// or https:// URL ("http://h" is port 80); nullopt if not one.
std::optional<std::pair<std::string, int>> host_port(const std::string& url, bool* https) {
  const auto scheme = url.find("://");
  if (scheme == std::string::npos) return std::nullopt;
  const std::string proto = url.substr(0, scheme);
  if (proto != "http" && proto != "https") return std::nullopt;
  if (https) *https = proto == "https";
  std::string rest = url.substr(scheme + 3);
  rest = rest.substr(0, rest.find('/'));
  int port = proto == "https" ? 443 : 80;
  if (const auto colon = rest.rfind(':'); colon != std::string::npos && rest.back() != ']') {
    try {
      std::size_t used = 0;
      port = std::stoi(rest.substr(colon + 1), &used);
      if (used != rest.size() - colon - 1 || port < 1 || port > 65535) return std::nullopt;
    } catch (const std::exception&) {
      return std::nullopt;
    }
    rest = rest.substr(0, colon);
  }
  if (rest.size() > 2 && rest.front() == '[' && rest.back() == ']')
    rest = rest.substr(1, rest.size() - 2);
  if (rest.empty()) return std::nullopt;
  return std::make_pair(rest, port);
}

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double unix_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// Every request's outcome, by endpoint: latencies of answered requests, and the failures
// (status 0 stands for a transport failure, with httplib's error name).
class Recorder {
 public:
  void record(const std::string& endpoint, const httplib::Result& r, double ms) {
    std::lock_guard lock(mutex_);
    auto& e = endpoints_[endpoint];
    ++e.requests;
    if (!r) {
      ++e.errors;
      ++failures_[{endpoint, "transport: " + httplib::to_string(r.error())}];
      return;
    }
    e.latencies_ms.push_back(ms);
    if (r->status < 200 || r->status >= 300) {
      ++e.errors;
      std::string code;
      try {
        code = json::parse(r->body).at("error").at("code").get<std::string>();
      } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): not our error shape
      }
      ++failures_[{endpoint, std::to_string(r->status) + (code.empty() ? "" : " " + code)}];
    }
  }
  std::size_t total_requests() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [name, e] : endpoints_) n += e.requests;
    return n;
  }
  std::size_t total_errors() const {
    std::lock_guard lock(mutex_);
    std::size_t n = 0;
    for (const auto& [name, e] : endpoints_) n += e.errors;
    return n;
  }

  struct Endpoint {
    std::size_t requests = 0;
    std::size_t errors = 0;
    std::vector<double> latencies_ms;
  };
  std::map<std::string, Endpoint> endpoints() const {
    std::lock_guard lock(mutex_);
    return endpoints_;
  }
  std::map<std::pair<std::string, std::string>, std::size_t> failures() const {
    std::lock_guard lock(mutex_);
    return failures_;
  }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Endpoint> endpoints_;
  std::map<std::pair<std::string, std::string>, std::size_t> failures_;
};

// Nearest-rank percentile of a sorted sample; NaN when empty.
double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const auto rank =
      static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

json number_or_null(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

httplib::Client make_client(const Options& o, int read_timeout_s = 60) {
  httplib::Client cli(o.server);
  cli.set_bearer_token_auth(o.token.c_str());
  cli.set_connection_timeout(10, 0);
  cli.set_read_timeout(read_timeout_s, 0);
  cli.set_write_timeout(10, 0);
  // No keep-alive: each server connection holds an HTTP thread while it is open, and a fleet
  // of vehicles on Wi-Fi reconnects per request anyway.
  return cli;
}

[[noreturn]] void fail(const std::string& what) { throw std::runtime_error(what); }

std::string describe(const httplib::Result& r) {
  if (!r) return "transport failure: " + httplib::to_string(r.error());
  return "HTTP " + std::to_string(r->status) + ": " + r->body;
}

// The mission file with its vehicles replaced by V copies of its first vehicle, ids asv-1..
json fleet_mission(const json& doc, int vehicles) {
  json base = {{"id", "asv-1"}, {"vessel", "waverley-asv"}, {"budget_j", 47200}};
  if (doc.contains("vehicles") && doc["vehicles"].is_array() && !doc["vehicles"].empty()) {
    base = doc["vehicles"][0];
  }
  json out = doc;
  out["vehicles"] = json::array();
  for (int i = 1; i <= vehicles; ++i) {
    json v = base;
    v["id"] = "asv-" + std::to_string(i);
    out["vehicles"].push_back(v);
  }
  return out;
}

struct Place {
  waverley::protocol::LatLon geo;
  waverley::protocol::LocalPoint local;
};

// What a simulated vehicle knows: its latest plan and how far along it is.
struct VehicleState {
  std::string id;
  int plan_version = 0;
  std::vector<std::string> route;          // remaining tasks, in order
  std::map<std::string, double> leg_to_j;  // planned mean energy of the leg into each task
  std::vector<std::string> completed;      // cumulative since the (simulated) mission start
  Place location;
  double energy_j = 0.0;
  double budget_j = 1.0;
  Clock::time_point moved_at = Clock::now();
};

void take_plan(VehicleState& v, const json& vehicle_plan) {
  v.route.clear();
  v.leg_to_j.clear();
  for (const auto& t : vehicle_plan.at("tasks")) {
    v.route.push_back(t.is_object() ? t.at("id").get<std::string>() : t.get<std::string>());
  }
  if (vehicle_plan.contains("legs")) {
    for (const auto& leg : vehicle_plan["legs"]) {
      v.leg_to_j[leg.at("to").get<std::string>()] = leg.at("mean_j").get<double>();
    }
  }
  // Tasks already done are not in a replan's route, but guard against a server that repeats
  // them: a simulated vehicle never completes a task twice in one pass.
  std::erase_if(v.route, [&](const std::string& t) {
    return std::find(v.completed.begin(), v.completed.end(), t) != v.completed.end();
  });
}

// --acks: one JSON line per write the server acknowledged (a 2xx), for a test or an operator to
// check afterwards that none was lost: {"kind": "telemetry", "vehicle", "t", "at", "ms"} and
// {"kind": "replan", "vehicle", "request", "plan_version", "at", "ms"} (the request body as sent,
// so that it can be replayed), after a first line {"kind": "mission", "id"}. `at`: unix seconds
// of the answer; `ms`: its latency (for figures by phase, e.g. while a replica is down).
class AckLog {
 public:
  AckLog(const std::string& path, const std::string& mission_id) {
    if (path.empty()) return;
    out_.open(path);
    if (!out_) throw std::runtime_error("--acks " + path + ": cannot write");
    write({{"kind", "mission"}, {"id", mission_id}});
  }
  void write(json line) {
    if (!out_.is_open()) return;
    line["at"] = unix_now();
    std::lock_guard lock(mutex_);
    out_ << line.dump() << '\n' << std::flush;
  }

 private:
  std::mutex mutex_;
  std::ofstream out_;
};

class Simulation {
 public:
  Simulation(const Options& o, std::string mission_id, const waverley::protocol::Mission& m,
             Recorder& rec)
      : o_(o), mission_id_(std::move(mission_id)), rec_(rec), acks_(o.acks, mission_id_) {
    home_ = {m.home_geo, {0.0, 0.0}};
    for (const auto& t : m.tasks) places_[t.id] = {t.position.geo, t.position.local};
    for (const auto& v : m.vehicles) budgets_[v.id] = v.budget_j;
  }

  void run(const json& plan, double duration_s) {
    std::vector<std::unique_ptr<Vehicle>> fleet;
    for (const auto& vp : plan.at("vehicles")) {
      auto v = std::make_unique<Vehicle>();
      v->state.id = vp.at("id").get<std::string>();
      v->state.plan_version = plan.at("plan_version").get<int>();
      v->state.location = home_;
      v->state.budget_j = budgets_.count(v->state.id) ? budgets_[v->state.id] : 1.0;
      take_plan(v->state, vp);
      fleet.push_back(std::move(v));
    }
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(duration_s));
    std::vector<std::thread> threads;
    for (auto& v : fleet) {
      threads.emplace_back([this, &v, end] { telemetry_loop(*v, end); });
      threads.emplace_back([this, &v, end] { replan_loop(*v, end); });
    }
    for (auto& t : threads) t.join();
  }

 private:
  struct Vehicle {
    std::mutex mutex;
    VehicleState state;
  };

  std::string path(const VehicleState& v, const char* what) const {
    return "/v1/missions/" + mission_id_ + "/vehicles/" + v.id + "/" + what;
  }

  json sample(const VehicleState& v, std::mt19937_64& gen) const {
    std::normal_distribution<double> noise(0.0, 1.0);
    Place at = v.location;
    double heading_deg = 0.0;
    std::string task;
    double speed = 0.0;
    if (!v.route.empty()) {
      task = v.route.front();
      const Place& next = places_.at(task);
      const double de = next.local.east_m - v.location.local.east_m;
      const double dn = next.local.north_m - v.location.local.north_m;
      const double dist = std::hypot(de, dn);
      // Moving at 0.7 m/s from the last reported place towards the next task.
      const double f = dist > 0 ? std::min(1.0, 0.7 * seconds_since(v.moved_at) / dist) : 1.0;
      at.local = {v.location.local.east_m + f * de, v.location.local.north_m + f * dn};
      at.geo = {v.location.geo.lat_deg + f * (next.geo.lat_deg - v.location.geo.lat_deg),
                v.location.geo.lon_deg + f * (next.geo.lon_deg - v.location.geo.lon_deg)};
      heading_deg = std::fmod(std::atan2(de, dn) * 180.0 / kPi + 360.0, 360.0);
      speed = f < 1.0 ? 0.7 + 0.02 * noise(gen) : 0.0;
    }
    const double power = 115.0 + 3.0 * noise(gen);
    return {
        {"t", unix_now()},
        {"lat", at.geo.lat_deg},
        {"lon", at.geo.lon_deg},
        {"x", at.local.east_m},
        {"y", at.local.north_m},
        {"heading_deg", heading_deg},
        {"speed_mps", std::max(0.0, speed)},
        {"power_w", power},
        {"energy_j", v.energy_j},
        {"survival",
         {{"b", std::clamp(1.0 - v.energy_j / v.budget_j, 0.0, 1.0)}, {"p", 0.95}, {"t", nullptr}}},
        {"mode", v.route.empty() ? "idle" : "transit"},
        {"task", task.empty() ? json(nullptr) : json(task)}};
  }

  void telemetry_loop(Vehicle& v, Clock::time_point end) {
    auto cli = make_client(o_);
    std::mt19937_64 gen(std::hash<std::string>{}(v.state.id));
    auto next = Clock::now();
    // Both bounds: a stalled server (a request waiting out its timeout) puts `next` behind the
    // clock, and the run must still end on time rather than after every period was posted.
    while (next < end && Clock::now() < end) {
      json body;
      std::string p;
      {
        std::lock_guard lock(v.mutex);
        body = {{"samples", json::array({sample(v.state, gen)})}};
        p = path(v.state, "telemetry");
      }
      const auto t0 = Clock::now();
      auto r = cli.Post(p, body.dump(), "application/json");
      const double ms = seconds_since(t0) * 1000.0;
      rec_.record(kTelemetry, r, ms);
      if (r && r->status >= 200 && r->status < 300) {
        acks_.write({{"kind", "telemetry"},
                     {"vehicle", v.state.id},
                     {"t", body["samples"][0]["t"]},
                     {"ms", ms}});
      }
      next += std::chrono::seconds(1);
      std::this_thread::sleep_until(next);
    }
  }

  void replan_loop(Vehicle& v, Clock::time_point end) {
    auto cli = make_client(o_);
    std::uint64_t n = 0;
    while (Clock::now() < end) {
      json body;
      std::string p;
      {
        std::lock_guard lock(v.mutex);
        VehicleState& s = v.state;
        if (s.route.empty()) {
          // Route done (or none): start over from home with nothing done.
          s.completed.clear();
          s.location = home_;
          s.energy_j = 0.0;
        } else {
          const std::string task = s.route.front();
          s.route.erase(s.route.begin());
          s.completed.push_back(task);
          s.location = places_.at(task);
          if (auto it = s.leg_to_j.find(task); it != s.leg_to_j.end()) s.energy_j += it->second;
        }
        s.moved_at = Clock::now();
        body = {{"request_id", "loadtest-" + run_id_ + "-" + s.id + "-" + std::to_string(++n)},
                {"plan_version", s.plan_version},
                {"completed", s.completed},
                {"skipped", json::array()},
                {"location", {{"lat", s.location.geo.lat_deg}, {"lon", s.location.geo.lon_deg}}},
                {"energy_consumed_j", s.energy_j}};
        p = path(s, "replan");
      }
      const auto t0 = Clock::now();
      auto r = cli.Post(p, body.dump(), "application/json");
      const double ms = seconds_since(t0) * 1000.0;
      rec_.record(kReplan, r, ms);
      if (r && r->status >= 200 && r->status < 300) {
        try {
          const json answer = json::parse(r->body);
          acks_.write({{"kind", "replan"},
                       {"vehicle", v.state.id},
                       {"request", body},
                       {"plan_version", answer.at("plan_version")},
                       {"ms", ms}});
          std::lock_guard lock(v.mutex);
          v.state.plan_version = answer.at("plan_version").get<int>();
          take_plan(v.state, answer.at("vehicle"));
        } catch (const std::exception& e) {
          std::cerr << "loadtest: unexpected replan answer for " << v.state.id << ": " << e.what()
                    << "\n";
        }
      } else if (r && r->status == 409) {
        refresh(cli, v);  // stale plan version: fetch the current one, as a vehicle would
      } else if (!r || r->status >= 500) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));  // do not spin on failures
      } else if (r->status == 404 || r->status == 405) {
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // no replan endpoint yet
      }
      if (o_.replan_interval_s > 0) {
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.replan_interval_s));
      }
    }
  }

  void refresh(httplib::Client& cli, Vehicle& v) {
    std::string p;
    {
      std::lock_guard lock(v.mutex);
      p = path(v.state, "plan");
    }
    const auto t0 = Clock::now();
    auto r = cli.Get(p);
    rec_.record(kVehiclePlan, r, seconds_since(t0) * 1000.0);
    if (!r || r->status != 200) return;
    try {
      const json answer = json::parse(r->body);
      std::lock_guard lock(v.mutex);
      v.state.plan_version = answer.at("plan_version").get<int>();
      take_plan(v.state, answer.at("vehicle"));
    } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): counted as answered
    }
  }

  const Options& o_;
  std::string mission_id_;
  Recorder& rec_;
  AckLog acks_;
  Place home_;
  std::map<std::string, Place> places_;
  std::map<std::string, double> budgets_;
  std::string run_id_ = std::to_string(std::random_device{}());
};

// GET /healthz every interval on a fresh connection (as a load balancer's check would), for the
// whole run: whether the server still answers while the fleet and the abusive clients load it.
class HealthProbe {
 public:
  explicit HealthProbe(const Options& o) : o_(o) {}
  ~HealthProbe() { stop(); }
  void start() {
    if (o_.healthz_interval_s <= 0) return;
    thread_ = std::thread([this] { run(); });
  }
  void stop() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    if (thread_.joinable()) thread_.join();
  }
  json report() const {
    std::lock_guard lock(mutex_);
    std::vector<double> sorted = latencies_ms_;
    std::sort(sorted.begin(), sorted.end());
    json failures = json::object();
    for (const auto& [what, n] : failures_) failures[what] = n;
    return {{"interval_s", o_.healthz_interval_s},
            {"timeout_s", o_.healthz_timeout_s},
            {"probes", probes_},
            {"ok", sorted.size()},
            {"failed", probes_ - sorted.size()},
            {"failures", failures},
            {"p50_ms", number_or_null(percentile(sorted, 50))},
            {"p99_ms", number_or_null(percentile(sorted, 99))},
            {"max_ms", number_or_null(sorted.empty() ? std::nan("") : sorted.back())}};
  }

 private:
  void run() {
    httplib::Client cli(o_.server);
    const auto whole = static_cast<time_t>(o_.healthz_timeout_s);
    const auto usec =
        static_cast<time_t>((o_.healthz_timeout_s - static_cast<double>(whole)) * 1e6);
    cli.set_connection_timeout(whole, usec);
    cli.set_read_timeout(whole, usec);
    cli.set_write_timeout(whole, usec);
    auto next = Clock::now();
    std::unique_lock lock(mutex_);
    while (!stop_) {
      lock.unlock();
      const auto t0 = Clock::now();
      auto r = cli.Get("/healthz");
      const double ms = seconds_since(t0) * 1000.0;
      lock.lock();
      ++probes_;
      if (r && r->status == 200) {
        latencies_ms_.push_back(ms);
      } else {
        ++failures_[r ? "HTTP " + std::to_string(r->status)
                      : "transport: " + httplib::to_string(r.error())];
      }
      next += std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(o_.healthz_interval_s));
      if (next < Clock::now()) next = Clock::now();  // a slow probe: no burst to catch up
      cv_.wait_until(lock, next, [this] { return stop_; });
    }
  }

  const Options& o_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::size_t probes_ = 0;
  std::vector<double> latencies_ms_;
  std::map<std::string, std::size_t> failures_;
  std::thread thread_;
};

struct InitialPlan {
  std::string mission_id;
  double wall_s = 0.0;    // POST /v1/missions until GET says ready
  double matrix_s = 0.0;  // the plan's own timings
  double solve_s = 0.0;
  json plan;
};

InitialPlan create_and_plan(const Options& o, const json& mission) {
  auto cli = make_client(o, 90);
  InitialPlan out;
  const auto t0 = Clock::now();
  auto created = cli.Post("/v1/missions", mission.dump(), "application/json");
  if (!created || created->status != 201) fail("POST /v1/missions: " + describe(created));
  out.mission_id = json::parse(created->body).at("id").get<std::string>();
  std::cerr << "loadtest: mission " << out.mission_id << " created; waiting for its plan\n";
  for (;;) {
    auto s = cli.Get("/v1/missions/" + out.mission_id + "?wait=30");
    if (!s || s->status != 200) fail("GET /v1/missions/{id}: " + describe(s));
    const json status = json::parse(s->body);
    const std::string st = status.at("status").get<std::string>();
    if (st == "ready") break;
    if (st == "failed") fail("planning failed: " + status.at("error").dump());
    if (seconds_since(t0) > o.plan_wait_s)
      fail("no plan after " + std::to_string(o.plan_wait_s) + " s");
    std::cerr << "loadtest: " << st << " " << std::fixed << std::setprecision(0)
              << 100.0 * status.value("progress", 0.0) << " %\n";
  }
  out.wall_s = seconds_since(t0);
  auto plan = cli.Get("/v1/missions/" + out.mission_id + "/plan");
  if (!plan || plan->status != 200) fail("GET /v1/missions/{id}/plan: " + describe(plan));
  out.plan = json::parse(plan->body);
  out.matrix_s = out.plan.at("timings").at("matrix_s").get<double>();
  out.solve_s = out.plan.at("timings").at("solve_s").get<double>();
  return out;
}

json summary(const Options& o, const InitialPlan& ip, const Recorder& rec, double elapsed_s,
             std::size_t tasks, const json& healthz, const json& abuse) {
  json endpoints = json::object();
  double replan_p50 = std::nan("");
  for (auto [name, e] : rec.endpoints()) {
    std::sort(e.latencies_ms.begin(), e.latencies_ms.end());
    const double p50 = percentile(e.latencies_ms, 50);
    if (name == kReplan) replan_p50 = p50;
    endpoints[name] = {
        {"requests", e.requests},
        {"errors", e.errors},
        {"p50_ms", number_or_null(p50)},
        {"p95_ms", number_or_null(percentile(e.latencies_ms, 95))},
        {"p99_ms", number_or_null(percentile(e.latencies_ms, 99))},
        {"max_ms", number_or_null(e.latencies_ms.empty() ? std::nan("") : e.latencies_ms.back())}};
  }
  json failures = json::array();
  for (const auto& [key, count] : rec.failures()) {
    failures.push_back({{"endpoint", key.first}, {"status", key.second}, {"count", count}});
  }
  const double initial_s = ip.matrix_s + ip.solve_s;
  return {{"server", o.server},
          {"mission", ip.mission_id},
          {"tasks", tasks},
          {"vehicles", o.vehicles},
          {"duration_s", elapsed_s},
          {"replan_interval_s", o.replan_interval_s},
          {"planner_mode", o.planner_mode.empty() ? json(nullptr) : json(o.planner_mode)},
          {"initial_planning",
           {{"wall_s", ip.wall_s},
            {"matrix_s", ip.matrix_s},
            {"solve_s", ip.solve_s},
            {"total_s", initial_s}}},
          {"endpoints", endpoints},
          {"requests", rec.total_requests()},
          {"errors", rec.total_errors()},
          {"failures", failures},
          {"requests_per_s", static_cast<double>(rec.total_requests()) / elapsed_s},
          {"replan_p50_over_initial",
           number_or_null(replan_p50 / 1000.0 / (initial_s > 0 ? initial_s : std::nan("")))},
          {"healthz", healthz},
          {"abuse", abuse}};
}

std::string fixed(const json& x, int digits = 1) {
  if (!x.is_number()) return "-";
  std::ostringstream out;
  out << std::fixed << std::setprecision(digits) << x.get<double>();
  return out.str();
}

void print_text(const json& s) {
  std::cout << "waverley-loadtest: " << s["vehicles"] << " vehicles for " << fixed(s["duration_s"])
            << " s against " << s["server"].get<std::string>() << ", mission "
            << s["mission"].get<std::string>() << " (" << s["tasks"] << " tasks"
            << (s["planner_mode"].is_string()
                    ? ", " + s["planner_mode"].get<std::string>() + " mode"
                    : std::string())
            << ")\n";
  const auto& ip = s["initial_planning"];
  std::cout << "initial planning: " << fixed(ip["total_s"], 3) << " s (matrix "
            << fixed(ip["matrix_s"], 3) << " s + solve " << fixed(ip["solve_s"], 3)
            << " s); POST to ready " << fixed(ip["wall_s"], 3) << " s\n\n";
  std::cout << std::left << std::setw(50) << "endpoint" << std::right << std::setw(9) << "requests"
            << std::setw(8) << "errors" << std::setw(10) << "p50 ms" << std::setw(10) << "p95 ms"
            << std::setw(10) << "p99 ms" << std::setw(10) << "max ms"
            << "\n";
  for (const auto& [name, e] : s["endpoints"].items()) {
    std::cout << std::left << std::setw(50) << name << std::right << std::setw(9)
              << e["requests"].get<std::size_t>() << std::setw(8) << e["errors"].get<std::size_t>()
              << std::setw(10) << fixed(e["p50_ms"]) << std::setw(10) << fixed(e["p95_ms"])
              << std::setw(10) << fixed(e["p99_ms"]) << std::setw(10) << fixed(e["max_ms"]) << "\n";
  }
  std::cout << "\nrequests/s: " << fixed(s["requests_per_s"]) << ", errors: " << s["errors"]
            << "\n";
  std::cout << "replan p50 / initial planning: "
            << (s["replan_p50_over_initial"].is_number()
                    ? fixed(100.0 * s["replan_p50_over_initial"].get<double>(), 2) + " %"
                    : std::string("-"))
            << "\n";
  const auto& h = s["healthz"];
  if (h["probes"].get<std::size_t>() > 0) {
    std::cout << "\n/healthz every " << fixed(h["interval_s"], 2) << " s: " << h["probes"]
              << " probes, " << h["failed"] << " failed; p50 " << fixed(h["p50_ms"]) << " ms, p99 "
              << fixed(h["p99_ms"]) << " ms, max " << fixed(h["max_ms"]) << " ms\n";
    for (const auto& [what, n] : h["failures"].items()) {
      std::cout << "  " << what << ": " << n << "\n";
    }
  }
  const auto& a = s["abuse"];
  for (const char* kind : {"idle_sockets", "slowloris"}) {
    const auto& c = a[kind];
    if (c["requested"].get<std::size_t>() == 0) continue;
    std::cout << (std::string(kind) == "slowloris" ? "slowloris: " : "idle sockets: ")
              << c["requested"] << " requested, " << c["opened"] << " opened, "
              << c["closed_by_server"] << " closed by the server, " << c["connect_failures"]
              << " connect failures, " << c["answered"] << " answered, " << c["open_at_end"]
              << " open at the end\n";
  }
  if (const auto& e = a["sse"]; e["requested"].get<std::size_t>() > 0) {
    std::cout << "SSE subscribers: " << e["requested"] << " requested, " << e["streams"]
              << " streams (200), " << e["refused"] << " refused (503/429), " << e["other_status"]
              << " other status, " << e["no_answer"] << " no answer within "
              << fixed(e["timeout_s"]) << " s (" << e["late_answers"] << " answered later), "
              << e["failed"] << " failed; " << e["ended"] << " streams ended, " << e["open_at_end"]
              << " open at the end\n";
  }
  if (!s["failures"].empty()) {
    std::cout << "\nerrors by endpoint and status:\n";
    for (const auto& f : s["failures"]) {
      std::cout << "  " << f["endpoint"].get<std::string>() << "  "
                << f["status"].get<std::string>() << ": " << f["count"] << "\n";
    }
  }
}

int run(const Options& o) {
  std::ifstream in(o.mission);
  if (!in) fail("cannot read mission file " + o.mission);
  const json doc = json::parse(in);
  json mission = fleet_mission(doc, o.vehicles);
  if (!o.planner_mode.empty()) mission["planner"]["mode"] = o.planner_mode;
  waverley::protocol::MissionParseOptions parse_options;
  parse_options.resolve_vessel = waverley::protocol::default_vessel_resolver(
      std::filesystem::path(o.mission).parent_path().string());
  const waverley::protocol::Mission m = waverley::protocol::parse_mission(mission, parse_options);

  const InitialPlan ip = create_and_plan(o, mission);
  std::cerr << "loadtest: planned in " << std::fixed << std::setprecision(3)
            << ip.matrix_s + ip.solve_s << " s (wall " << ip.wall_s << " s); running " << o.vehicles
            << " vehicles for " << o.duration_s << " s\n";

  Recorder rec;
  Simulation sim(o, ip.mission_id, m, rec);
  waverley::loadtest::AbuseOptions ao;
  const auto hp = host_port(o.server, nullptr);
  ao.host = hp->first;
  ao.port = hp->second;
  ao.token = o.token;
  ao.mission_id = ip.mission_id;
  ao.idle_sockets = o.idle_sockets;
  ao.slowloris = o.slowloris;
  ao.slowloris_interval_s = o.slowloris_interval_s;
  ao.sse = o.sse;
  ao.sse_timeout_s = o.sse_timeout_s;
  waverley::loadtest::Abuse abuse(ao);
  HealthProbe probe(o);
  abuse.start();
  probe.start();
  std::atomic<bool> done{false};
  std::mutex progress_mutex;
  std::condition_variable progress_cv;
  const auto start = Clock::now();
  std::thread progress([&] {
    std::unique_lock lock(progress_mutex);
    while (!progress_cv.wait_for(lock, std::chrono::seconds(5), [&] { return done.load(); })) {
      std::cerr << "loadtest: " << std::fixed << std::setprecision(0) << seconds_since(start)
                << " s, " << rec.total_requests() << " requests, " << rec.total_errors()
                << " errors\n";
    }
  });
  sim.run(ip.plan, o.duration_s);
  const double elapsed = seconds_since(start);
  probe.stop();
  abuse.stop();
  {
    std::lock_guard lock(progress_mutex);
    done = true;
  }
  progress_cv.notify_all();
  progress.join();

  const json s = summary(o, ip, rec, elapsed, m.tasks.size(), probe.report(), abuse.report());
  if (o.json_out) {
    std::cout << s.dump(2) << "\n";
  } else {
    print_text(s);
  }
  const bool failed =
      s["errors"].get<std::size_t>() > 0 || s["healthz"]["failed"].get<std::size_t>() > 0;
  return failed ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "waverley-loadtest: a simulated fleet against a running waverley-server (issue 4's "
      "benchmark; issue 11's: with idle, slowloris and SSE connections attached and /healthz "
      "probed). Exit status 0 without errors, 3 when any request or /healthz probe failed, 1 "
      "when the run could not start."};
  Options o;
  app.add_option("--server", o.server, "server URL (http://host:port or https://host:port)")
      ->check(CLI::Validator(
          [](std::string& url) {
            return host_port(url, nullptr) ? std::string()
                                           : "not an http:// or https:// URL with a valid port";
          },
          "URL"))
      ->capture_default_str();
  app.add_option("--token", o.token, "operator token (acts for every vehicle)")->required();
  app.add_option("--vehicles", o.vehicles, "simulated vehicles (copies of the mission's first)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--duration", o.duration_s, "seconds of load after the initial plan")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--mission", o.mission, "mission file (GeoJSON or native JSON)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  app.add_option("--planner-mode", o.planner_mode,
                 "the mission's leg-energy model for this run (paper, realistic or flight; "
                 "default: the mission's own); paper mode's replans cost about 2 ms, flight "
                 "mode's fly the new route in every route world")
      ->check(CLI::IsMember({"paper", "realistic", "flight"}));
  app.add_option("--replan-interval", o.replan_interval_s,
                 "pause in seconds between one vehicle's replans (0: back to back)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--plan-wait", o.plan_wait_s, "give up on the initial plan after this many s")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--idle-sockets", o.idle_sockets,
                 "TCP connections that send nothing, held for the run (reopened when closed)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--slowloris", o.slowloris,
                 "connections sending a request head 1 byte per --slowloris-interval, never "
                 "finished (reopened when closed)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--slowloris-interval", o.slowloris_interval_s,
                 "seconds between two bytes of a slowloris head")
      ->check(CLI::Range(0.01, 3600.0))
      ->capture_default_str();
  app.add_option("--sse", o.sse,
                 "subscribers to GET /v1/missions/{id}/events (operator token), one attempt each")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  app.add_option("--sse-timeout", o.sse_timeout_s,
                 "seconds an SSE subscriber waits for a status line before it counts as no answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--healthz-interval", o.healthz_interval_s,
                 "seconds between /healthz probes during the run (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--healthz-timeout", o.healthz_timeout_s,
                 "seconds a /healthz probe waits (connect, send, answer each)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--acks", o.acks,
                 "write one JSON line per acknowledged telemetry sample and replan to this file "
                 "(to check afterwards that none was lost)");
  app.add_flag("--json", o.json_out, "machine-readable summary on stdout");
  waverley::add_version_flag(app, "waverley-loadtest");
  if (const auto code = waverley::parse_command_line(app, argc, argv)) return *code;
  bool https = false;
  host_port(o.server, &https);
  if (https && o.idle_sockets + o.slowloris + o.sse > 0) {
    std::cerr << "loadtest: --server " << o.server
              << ": --idle-sockets, --slowloris and --sse speak plain http only\n"
              << "Run with --help for more information.\n";
    return waverley::kUsageExitCode;
  }
  try {
    return run(o);
  } catch (const waverley::Error& e) {
    std::cerr << "loadtest: " << e.what() << "\n";
  } catch (const std::exception& e) {
    std::cerr << "loadtest: " << e.what() << "\n";
  }
  return 1;
}
