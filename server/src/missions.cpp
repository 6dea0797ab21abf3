#include "waverley/server/missions.hpp"

#include "waverley/planner/plan.hpp"
#include "waverley/planner/replan.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/server/error_json.hpp"

#include "array_counts.hpp"
#include "random_id.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <iomanip>
#include <iostream>
#include <random>
#include <sstream>

namespace waverley::server {
namespace {

std::int64_t unix_now() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

bool is_finished(const std::string& status) { return status == "ready" || status == "failed"; }

}  // namespace

nlohmann::json parse_body_json(const std::string& body) {
  nlohmann::json j = protocol::parse_json_text(body, "request body");
  if (!j.is_object()) {
    throw Error(ErrorCode::kInvalidField,
                std::string("request body: expected a JSON object, got ") + j.type_name());
  }
  return j;
}

protocol::Mission parse_mission_document(const nlohmann::json& document,
                                         const VesselLookup& stored) {
  protocol::MissionParseOptions options;
  const auto presets = protocol::vessel_preset_names();
  const auto builtin = protocol::default_vessel_resolver(".");
  options.resolve_vessel = [presets, builtin, &stored](const std::string& ref) {
    if (std::find(presets.begin(), presets.end(), ref) != presets.end()) return builtin(ref);
    if (stored) {
      if (auto profile = stored(ref)) return *profile;
    }
    std::string names;
    for (const auto& p : presets) names += (names.empty() ? "" : ", ") + p;
    throw Error(ErrorCode::kNotFound,
                "unknown vessel \"" + ref + "\": the server accepts the presets (" + names +
                    "), stored vessel profiles (GET /v1/vessels) or an inline vessel object");
  };
  return protocol::parse_mission(document, options);
}

nlohmann::json inline_stored_vessels(nlohmann::json document, const VesselLookup& stored) {
  if (!stored || !document.is_object() || !document.contains("vehicles") ||
      !document["vehicles"].is_array()) {
    return document;
  }
  const auto presets = protocol::vessel_preset_names();
  for (nlohmann::json& vehicle : document["vehicles"]) {
    if (!vehicle.is_object() || !vehicle.contains("vessel") || !vehicle["vessel"].is_string()) {
      continue;
    }
    const std::string name = vehicle["vessel"];
    if (std::find(presets.begin(), presets.end(), name) != presets.end()) continue;
    if (auto profile = stored(name)) {
      vehicle["vessel"] = std::move(*profile);
      vehicle["vessel_ref"] = name;
    }
  }
  return document;
}

protocol::Mission parse_mission_body(const std::string& body) {
  return parse_mission_document(parse_body_json(body));
}

namespace {

[[noreturn]] void over(const std::string& field, const std::string& what, double limit) {
  std::ostringstream msg;
  msg << what << " over the server's limit of " << limit;
  throw Error(ErrorCode::kTooLarge, msg.str(), field);
}

}  // namespace

protocol::Mission parse_limited_mission(const std::string& body, const MissionLimits& limits,
                                        const VesselLookup& stored) {
  // Counted on the raw text first: 100,000 tasks are refused after reading 501 of them, not after
  // building a document of all of them. A GeoJSON mission's features are its tasks and the home.
  if (const auto key = first_array_over_limit(body, {{"tasks", limits.max_tasks},
                                                     {"features", limits.max_tasks + 1},
                                                     {"vehicles", limits.max_vehicles}})) {
    if (*key == "vehicles") {
      over("/vehicles", "vehicle count", static_cast<double>(limits.max_vehicles));
    }
    over("/" + *key, "task count", static_cast<double>(limits.max_tasks));
  }
  const nlohmann::json document = parse_body_json(body);
  protocol::Mission mission = parse_mission_document(document, stored);
  check_limits(mission, document.contains("features"), limits);
  return mission;
}

void check_limits(const protocol::Mission& m, bool geojson, const MissionLimits& limits) {
  if (m.tasks.size() > limits.max_tasks) {
    over(geojson ? "/features" : "/tasks", "task count", static_cast<double>(limits.max_tasks));
  }
  if (m.vehicles.size() > limits.max_vehicles) {
    over("/vehicles", "vehicle count", static_cast<double>(limits.max_vehicles));
  }
  if (m.planner.samples > limits.max_samples) {
    over("/planner/samples", "samples", limits.max_samples);
  }
  if (m.planner.scenarios > limits.max_scenarios) {
    over("/planner/scenarios", "scenarios", limits.max_scenarios);
  }
  if (m.planner.time_limit_s > limits.max_time_limit_s) {
    over("/planner/time_limit_s", "time_limit_s", limits.max_time_limit_s);
  }
}

MissionService::MissionService(Store& store, JobSettings jobs, std::size_t queue_capacity,
                               MissionLimits limits, EventBus* events, VesselLookup stored_vessels)
    : store_(store),
      replica_(jobs.replica),
      queue_capacity_(queue_capacity),
      limits_(limits),
      events_(events),
      stored_vessels_(std::move(stored_vessels)),
      jobs_(store, JobKind::kMission, std::move(jobs),
            [this](const std::string& id) { run_job(id); }) {}

void MissionService::announce(const std::string& id, const std::string& status,
                              const std::string& error) {
  publish_status(events_, id, status, error);
}

MissionService::~MissionService() { stop(); }

void MissionService::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  jobs_.stop();
}

std::string MissionService::create(const std::string& body) {
  // Throws the 400 (or 413) before anything is stored.
  const protocol::Mission mission = parse_limited_mission(body, limits_, stored_vessels_);
  // Counted in the store, so the bound holds across replicas (give or take missions posted at
  // the same moment).
  if (store_.queued_jobs(JobKind::kMission) >= queue_capacity_) {
    throw Error(ErrorCode::kQueueFull, "the planning queue is full; retry later");
  }
  // A stored vessel profile goes into the mission itself: planning, replans and restarts then
  // read one self-contained document.
  std::string stored = body;
  const bool names_profile =
      std::any_of(mission.vehicles.begin(), mission.vehicles.end(), [](const protocol::Vehicle& v) {
        const auto presets = protocol::vessel_preset_names();
        return !v.vessel_ref.empty() &&
               std::find(presets.begin(), presets.end(), v.vessel_ref) == presets.end();
      });
  if (names_profile) stored = inline_stored_vessels(parse_body_json(body), stored_vessels_).dump();
  MissionRecord m{random_id(), stored, "queued", "", unix_now()};
  store_.insert_mission(m);
  jobs_.wake();
  return m.id;
}

void MissionService::drain() {
  draining_ = true;
  jobs_.pause();
}

bool MissionService::draining() const {
  // Server::drain closes the event bus first thing: that is the drain's start for the jobs too.
  return draining_ || (events_ && events_->closed());
}

void MissionService::run_job(const std::string& id) {
  const auto record = store_.mission(id);
  if (!record) return;
  {
    std::lock_guard lock(mutex_);
    progress_[id] = 0.0;
  }
  announce(id, "planning");
  changed_.notify_all();
  try {
    auto mission = std::make_shared<const protocol::Mission>(parse_mission_body(record->body));
    // Replicas read each other's progress from the store: written at most twice a second.
    auto stored_at = std::chrono::steady_clock::now();
    // The matrix dominates the run time, so it gets most of the progress range.
    planner::PlannedMission planned = planner::plan_mission_with_state(
        *mission, [this, &id, &stored_at](std::size_t done, std::size_t total) {
          const double p =
              total ? 0.95 * static_cast<double>(done) / static_cast<double>(total) : 0.0;
          {
            std::lock_guard lock(mutex_);
            progress_[id] = p;
          }
          const auto now = std::chrono::steady_clock::now();
          if (store_.shared() && now - stored_at > std::chrono::milliseconds(500)) {
            stored_at = now;
            try {
              store_.set_progress(id, p);
            } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): only a figure
            }
          }
        });
    // Kept for replans (before "ready" is announced, so that the first replan finds it).
    plan_states_.put(id, {mission, std::move(planned.state)});
    const std::string plan = json_text(planner::to_json(planned.plan));
    finish(id, &plan, "ready", "");
  } catch (const Error& e) {
    finish(id, nullptr, "failed", error_json(e).dump());
  } catch (const std::exception& e) {
    finish(id, nullptr, "failed", error_json(ErrorCode::kInternal, e.what()).dump());
  }
}

void MissionService::finish(const std::string& id, const std::string* plan_json,
                            const std::string& status, const std::string& error) {
  std::optional<int> version;
  try {
    version = store_.finish_planning(id, replica_, plan_json, status, error);
  } catch (const std::exception& e) {
    // The database away: the job stays claimed and is planned again once its lease runs out.
    std::cerr << "mission " << id << ": cannot store the end of planning: " << e.what() << "\n";
  }
  if (version) {
    if (plan_json && events_)
      events_->publish(id, "plan", {{"id", id}, {"plan_version", *version}});
    announce(id, status, error);
  }
  {
    std::lock_guard lock(mutex_);
    progress_.erase(id);
  }
  changed_.notify_all();
}

std::optional<MissionStatus> MissionService::status(const std::string& id,
                                                    std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  std::unique_lock lock(mutex_);
  for (;;) {
    auto record = store_.mission(id);
    if (!record) return std::nullopt;
    const bool done = is_finished(record->status);
    if (done || stopping_ || draining() || std::chrono::steady_clock::now() >= deadline) {
      MissionStatus s;
      s.record = std::move(*record);
      if (s.record.status == "ready") {
        s.progress = 1.0;
      } else if (auto it = progress_.find(id); it != progress_.end()) {
        s.progress = it->second;
      } else if (s.record.status == "planning") {
        s.progress = s.record.progress;  // another replica plans it
      }
      lock.unlock();
      if (auto plan = store_.latest_plan(id)) s.plan_version = plan->version;
      return s;
    }
    // Woken on every status change; the timeout also bounds a missed notification.
    changed_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() +
                                                     std::chrono::milliseconds(200)));
  }
}

std::optional<PlanRecord> MissionService::latest_plan(const std::string& id) {
  return store_.latest_plan(id);
}

void MissionService::resume_unfinished() {
  // Every one goes back on the queue, whatever its bound: a stored mission may have been
  // acknowledged (201) before the previous process died, and acknowledged work is never failed
  // by a restart. The bound only governs admission of new missions (create()), which get 503
  // queue_full until the queue is below it again. A mission left "planning" was running when the
  // process died (SIGKILL, or a drain that abandoned it at its deadline): planned again from the
  // start. Rows the previous process stored but never acknowledged are planned too (nobody
  // waits for them; harmless), since the store cannot tell them apart.
  for (const std::string& id : store_.requeue_abandoned(JobKind::kMission, replica_)) {
    announce(id, "queued");
  }
  jobs_.start();
}

}  // namespace waverley::server
