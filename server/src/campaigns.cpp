#include "campaigns.hpp"

#include "waverley/campaign/campaign.hpp"
#include "waverley/campaign/plots.hpp"
#include "waverley/campaign/report.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/json_reader.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/server/error_json.hpp"
#include "waverley/server/json_text.hpp"

#include "database.hpp"
#include "random_id.hpp"

#include <cctype>
#include <iomanip>
#include <optional>
#include <random>
#include <set>
#include <sstream>

namespace waverley::server {
namespace {

using nlohmann::json;
using protocol::JsonReader;
using protocol::ObjectReader;

bool campaign_finished(const std::string& status) { return status == "done" || status == "failed"; }

// The name a mission has in the outputs (and so in the plots' URLs): its own name reduced to
// letters, digits, '.', '_' and '-', else mission-N; made unique with -2, -3, ...
std::string report_name(const std::string& raw, std::size_t index, std::set<std::string>& taken) {
  std::string name;
  for (char c : raw) {
    const bool plain =
        std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-';
    name += plain ? c : '-';
  }
  if (name.size() > 64) name.resize(64);
  if (name.find_first_not_of(".-_") == std::string::npos) {
    name = "mission-" + std::to_string(index + 1);
  }
  std::string unique = name;
  for (int k = 2; taken.count(unique); ++k) unique = name + "-" + std::to_string(k);
  taken.insert(unique);
  return unique;
}

// "forecast", "drift" or an environment block (as a mission's "environment").
campaign::WeatherCase weather_case(const JsonReader& w) {
  campaign::WeatherCase out;
  if (w.json().is_string()) {
    out.kind = w.choice<campaign::WeatherKind>(
        {{"forecast", campaign::WeatherKind::kForecast}, {"drift", campaign::WeatherKind::kDrift}});
    return out;
  }
  if (!w.json().is_object()) {
    w.fail("expected \"forecast\", \"drift\" or an environment object (as a mission's)");
  }
  out.kind = campaign::WeatherKind::kFile;
  out.environment = protocol::parse_environment(w.json(), w.path());
  out.file = "request";  // what summary.json reports as the weather's source
  return out;
}

struct ParsedCampaign {
  std::vector<campaign::NamedMission> missions;
  campaign::CampaignOptions options;
};

// The stored request (written by create(), so trusted) as campaign/ takes it.
ParsedCampaign from_stored(const json& request) {
  ParsedCampaign p;
  for (const json& m : request.at("missions")) {
    p.missions.push_back(
        {m.at("name").get<std::string>(), parse_mission_document(m.at("mission"))});
  }
  p.options.runs = request.at("runs").get<int>();
  p.options.policies.clear();
  for (const json& name : request.at("policies")) {
    p.options.policies.push_back(*core::parse<campaign::Policy>(name.get<std::string>()));
  }
  p.options.seed = request.at("seed").get<std::uint64_t>();
  p.options.max_duration_s = request.at("max_duration_s").get<double>();
  p.options.battery_margin = request.value("battery_margin", -1.0);
  if (request.contains("forecaster")) {
    p.options.forecaster.emplace(request.at("forecaster").get<std::string>());
  }
  p.options.weather = weather_case(JsonReader(request.at("weather"), "/weather"));
  return p;
}

[[noreturn]] void over_limit(const std::string& field, const std::string& what, double limit) {
  std::ostringstream msg;
  msg << what << " over the server's limit of " << limit;
  throw Error(ErrorCode::kTooLarge, msg.str(), field);
}

}  // namespace

CampaignService::CampaignService(Store& store, CampaignSettings settings, EventBus* events,
                                 VesselLookup stored_vessels)
    : missions_(store),
      store_(store.database()),
      settings_(settings),
      events_(events),
      stored_vessels_(std::move(stored_vessels)),
      jobs_(store, JobKind::kCampaign, settings.jobs,
            [this](const std::string& id) { run_job(id); }) {}

CampaignService::~CampaignService() { stop(); }

nlohmann::json CampaignService::create(const std::string& body) {
  const json doc = parse_body_json(body);
  ObjectReader r = JsonReader(doc, "").object();

  // Missions: documents (validated as POST /v1/missions validates them) or stored missions.
  const JsonReader missions = r.required("missions");
  const std::size_t count = missions.array_size();
  if (count == 0) missions.fail("expected at least one mission");
  if (count > settings_.max_missions) {
    over_limit("/missions", "mission count", static_cast<double>(settings_.max_missions));
  }
  json stored_missions = json::array();
  std::vector<protocol::Mission> parsed_missions;  // for the checks of the options below
  json names = json::array();
  std::set<std::string> taken;
  for (std::size_t i = 0; i < count; ++i) {
    const JsonReader m = missions.element(i);
    json entry;
    std::string raw_name;
    if (m.json().is_object() && m.json().contains("mission_id")) {
      ObjectReader ref = m.object();
      const std::string id = ref.required("mission_id").non_empty_string();
      ref.finish();
      const auto record = missions_.mission(id);
      if (!record)
        throw Error(ErrorCode::kNotFound, "no mission " + id, ref.field_path("mission_id"));
      // The stored body already has its vessel profiles inlined (MissionService::create).
      json document = parse_body_json(record->body);
      protocol::Mission parsed = parse_mission_document(document, stored_vessels_);
      raw_name = parsed.name.empty() ? id : parsed.name;
      parsed_missions.push_back(std::move(parsed));
      entry = {{"mission_id", id}, {"mission", std::move(document)}};
    } else {
      try {
        protocol::Mission parsed =
            parse_limited_mission(m.json().dump(), settings_.mission_limits, stored_vessels_);
        raw_name = parsed.name;
        parsed_missions.push_back(std::move(parsed));
      } catch (const Error& e) {
        // The mission's own pointer, under this element's.
        throw Error(e.code(), e.message(), m.path() + e.field());
      }
      entry = {{"mission", inline_stored_vessels(m.json(), stored_vessels_)}};
    }
    entry["name"] = report_name(raw_name, i, taken);
    names.push_back(entry["name"]);
    stored_missions.push_back(std::move(entry));
  }

  // The CLI's options (waverley campaign --runs --weather --policies --seed --max-duration).
  const JsonReader runs_reader = r.required("runs");
  const std::int64_t max_runs = settings_.max_runs;
  if (runs_reader.json().is_number_unsigned() &&
      runs_reader.json().get<std::uint64_t>() > static_cast<std::uint64_t>(max_runs)) {
    over_limit("/runs", "runs per mission", static_cast<double>(max_runs));
  }
  const int runs = static_cast<int>(runs_reader.integer(1, max_runs));

  json weather = "forecast";
  if (auto w = r.optional("weather")) {
    weather_case(*w);  // validated here, parsed again by the job
    weather = w->json();
  }

  json policies = json::array();
  if (auto list = r.optional("policies")) {
    const std::size_t n = list->array_size();
    if (n == 0) list->fail("expected at least one policy");
    std::set<campaign::Policy> seen;
    for (std::size_t i = 0; i < n; ++i) {
      const JsonReader p = list->element(i);
      const auto policy = p.named<campaign::Policy>();
      if (!seen.insert(policy).second) p.fail("names " + p.json().get<std::string>() + " twice");
      policies.push_back(std::string(campaign::to_string(policy)));
    }
  } else {
    for (const auto& entry : campaign::kPolicyNames) policies.push_back(std::string(entry.name));
  }

  std::uint64_t seed = 1;
  if (auto s = r.optional("seed")) seed = s->unsigned_integer();
  const double max_duration_s =
      r.number_or("max_duration_s", 7200.0, protocol::Bound::open_closed(0.0, 86400.0));
  const double battery_margin =
      r.number_or("battery_margin", -1.0, protocol::Bound::non_negative());
  // The waverley policy's onboard forecaster (the CLI's --forecaster): the built-in ones only, a
  // model file being the vehicle's, not the server's.
  std::optional<std::string> forecaster;
  if (auto f = r.optional("forecaster")) {
    const std::string name = f->string();
    if (name != "physics" && name != "persistence") {
      f->fail("expected \"physics\" or \"persistence\" (model files are not taken over the API)");
    }
    forecaster = name;
  }
  r.finish();
  campaign::CampaignOptions launch;
  launch.battery_margin = battery_margin;
  for (const protocol::Mission& m : parsed_missions) campaign::launched_mission(m, launch);

  json request = {{"missions", std::move(stored_missions)},
                  {"runs", runs},
                  {"weather", weather},
                  {"policies", policies},
                  {"seed", seed},
                  {"max_duration_s", max_duration_s},
                  {"battery_margin", battery_margin}};
  if (forecaster) request["forecaster"] = *forecaster;
  CampaignRecord record;
  record.id = random_id();
  record.info = json_text(json{{"missions", names}, {"policies", policies}, {"runs", runs}});
  record.status = "queued";
  record.runs_total = static_cast<std::int64_t>(count) * runs;
  record.created = unix_seconds_now();
  // Counted in the store (so across replicas) and before anything is stored, as missions are.
  if (missions_.queued_jobs(JobKind::kCampaign) >= settings_.queue) {
    throw Error(ErrorCode::kQueueFull, "the campaign queue is full; retry later");
  }
  store_.insert(record, json_text(request));
  jobs_.wake();
  return status_document(record);
}

void CampaignService::set_status(const std::string& id, const std::string& status,
                                 const std::string& error) {
  std::optional<std::int64_t> finished;
  if (status == "failed") finished = unix_seconds_now();
  store_.set_status(id, status, error, finished);
  announce(id, status, error);
}

void CampaignService::announce(const std::string& id, const std::string& status,
                               const std::string& error) {
  publish_status(events_, id, status, error);
}

json CampaignService::status_document(const CampaignRecord& record) {
  const json info = json::parse(record.info);
  std::size_t done = 0;
  if (record.status == "done") {
    done = static_cast<std::size_t>(record.runs_total);
  } else if (record.status == "running") {
    std::lock_guard lock(mutex_);
    if (auto it = runs_done_.find(record.id); it != runs_done_.end()) done = it->second;
  }
  json plots = json::array();
  if (record.status == "done") {
    for (const std::string& name : store_.output_names(record.id)) {
      if (name.ends_with(".svg")) plots.push_back(name.substr(0, name.size() - 4));
    }
  }
  const double total = static_cast<double>(record.runs_total);
  json out = {{"id", record.id},
              {"status", record.status},
              {"progress", total > 0 ? static_cast<double>(done) / total : 0.0},
              {"runs_done", done},
              {"runs_total", record.runs_total},
              {"created", record.created},
              {"finished", nullptr},
              {"error", nullptr},
              {"missions", info.at("missions")},
              {"policies", info.at("policies")},
              {"runs", info.at("runs")},
              {"plots", std::move(plots)}};
  if (record.finished) out["finished"] = *record.finished;
  if (!record.error.empty()) out["error"] = json::parse(record.error)["error"];
  return out;
}

std::optional<json> CampaignService::status(const std::string& id, std::chrono::milliseconds wait) {
  const auto deadline = std::chrono::steady_clock::now() + wait;
  for (;;) {
    auto record = store_.record(id);
    if (!record) return std::nullopt;
    if (campaign_finished(record->status) || cancel_ ||
        std::chrono::steady_clock::now() >= deadline) {
      return status_document(*record);
    }
    std::unique_lock lock(mutex_);
    // Woken after every run and status change; the timeout bounds a missed notification.
    changed_.wait_until(lock, std::min(deadline, std::chrono::steady_clock::now() +
                                                     std::chrono::milliseconds(200)));
  }
}

json CampaignService::list() {
  json out = json::array();
  for (const CampaignRecord& r : store_.all()) out.push_back(status_document(r));
  return {{"campaigns", std::move(out)}};
}

bool CampaignService::exists(const std::string& id) { return store_.record(id).has_value(); }

std::string CampaignService::output(const std::string& id, const std::string& name) {
  const auto record = store_.record(id);
  if (!record) throw Error(ErrorCode::kNotFound, "no campaign " + id);
  if (record->status != "done") {
    throw Error(ErrorCode::kNotFound,
                "campaign " + id + " is " + record->status + "; its outputs exist once it is done");
  }
  auto body = store_.output(id, name);
  if (!body) throw Error(ErrorCode::kNotFound, "campaign " + id + " has no output " + name);
  return std::move(*body);
}

void CampaignService::run_job(const std::string& id) {
  const auto request = store_.request(id);
  if (!request) return;
  {
    std::lock_guard lock(mutex_);
    runs_done_[id] = 0;
  }
  announce(id, "running");
  changed_.notify_all();
  try {
    ParsedCampaign p = from_stored(json::parse(*request));
    p.options.threads = static_cast<int>(settings_.threads);
    p.options.cancel = &cancel_;
    int percent_published = -1;
    // run_campaign calls this after each run, one call at a time.
    const auto progress = [&](std::size_t done, std::size_t total) {
      {
        std::lock_guard lock(mutex_);
        runs_done_[id] = done;
      }
      changed_.notify_all();
      // At most ~100 events per campaign, however many runs it has.
      const int percent = total ? static_cast<int>(100 * done / total) : 100;
      if (events_ && percent != percent_published) {
        percent_published = percent;
        events_->publish(id, "progress", {{"id", id}, {"runs_done", done}, {"runs_total", total}});
      }
    };
    const std::vector<campaign::MissionCampaign> result =
        campaign::run_campaign(p.missions, p.options, progress);
    if (result.empty()) {
      // Stopped at a run boundary by drain/stop: flown again from the start on the next start.
      missions_.requeue(JobKind::kCampaign, id, settings_.jobs.replica);
      announce(id, "queued");
    } else {
      std::map<std::string, std::string> outputs;
      std::ostringstream csv;
      campaign::write_runs_csv(csv, result);
      outputs["runs.csv"] = csv.str();
      outputs["summary.json"] = json_text(campaign::summary_json(result, p.options));
      for (const campaign::MissionCampaign& m : result) {
        outputs[m.name + "-reward.svg"] = campaign::reward_distribution_svg(m);
        outputs[m.name + "-stranded.svg"] = campaign::stranded_vs_reward_svg(m);
      }
      if (store_.finish_done(id, settings_.jobs.replica, outputs, unix_seconds_now())) {
        announce(id, "done");
      }
    }
  } catch (const Error& e) {
    set_status(id, "failed", error_json(e).dump());
  } catch (const std::exception& e) {
    set_status(id, "failed", error_json(ErrorCode::kInternal, e.what()).dump());
  }
  {
    std::lock_guard lock(mutex_);
    runs_done_.erase(id);
  }
  changed_.notify_all();
}

void CampaignService::resume_unfinished() {
  // As MissionService::resume_unfinished: every one goes back on the queue whatever its bound,
  // since a stored campaign may have been acknowledged (202) before the earlier process died.
  for (const std::string& id :
       missions_.requeue_abandoned(JobKind::kCampaign, settings_.jobs.replica)) {
    announce(id, "queued");
  }
  jobs_.start();
}

void CampaignService::drain() {
  cancel_ = true;
  jobs_.pause();
  changed_.notify_all();
}

void CampaignService::stop() {
  drain();
  jobs_.stop();
}

}  // namespace waverley::server
