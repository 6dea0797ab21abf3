// Stateless tools: POST /v1/energy (mission -> scenario matrix) and POST /v1/solve (matrix
// instance -> routes), the same documents as `waverley energy` and `waverley solve` print.
// Nothing is stored. They run on the HTTP thread but at most kToolConcurrency at a time per
// server: a second caller gets 503 queue_full at once instead of queueing behind a long Monte
// Carlo run, so HTTP threads stay free for status reads, replans and health checks.
#include "context.hpp"
#include "waverley/energy_model/energy_document.hpp"
#include "waverley/energy_model/mission_matrix.hpp"
#include "waverley/flight_model/mode_matrix.hpp"
#include "waverley/planner/solve_json.hpp"
#include "waverley/server/json_text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <memory>
#include <semaphore>
#include <thread>

namespace waverley::server {
namespace {

// Tool computations at a time per server.
constexpr std::ptrdiff_t kToolConcurrency = 1;
// ?scenarios=1 answers carry nodes² × scenarios numbers; past this the answer would be tens of
// megabytes, so it is refused (413) rather than built.
constexpr double kMaxScenarioValues = 2e6;
// Monte Carlo work (legs x samples) one /v1/energy request may ask for: about a minute on two
// cores in realistic mode. Bigger matrices belong on the planning job pool (POST /v1/missions).
constexpr double kMaxLegSamples = 5e8;
// /v1/solve defaults, as `waverley solve`.
constexpr double kDefaultSolveTimeLimitS = 2.0;

using ToolSlots = std::counting_semaphore<kToolConcurrency>;

// Holds one tool slot for the scope, or throws 503 queue_full when every slot is busy.
class ToolSlot {
 public:
  ToolSlot(ToolSlots& slots, httplib::Response& res) : slots_(slots) {
    if (!slots_.try_acquire()) {
      res.set_header("Retry-After", "1");
      throw Error(ErrorCode::kQueueFull,
                  "a stateless tool computation is already running; retry shortly");
    }
  }
  ~ToolSlot() { slots_.release(); }
  ToolSlot(const ToolSlot&) = delete;
  ToolSlot& operator=(const ToolSlot&) = delete;

 private:
  ToolSlots& slots_;
};

bool flag_param(const httplib::Request& req, const char* name) {
  if (!req.has_param(name)) return false;
  const std::string v = req.get_param_value(name);
  if (v == "1" || v == "true") return true;
  if (v == "0" || v == "false") return false;
  throw Error(ErrorCode::kInvalidField, std::string(name) + ": expected 1, 0, true or false",
              std::string("?") + name);
}

// ?vehicle=ID or ?vehicle=INDEX (0-based); an id match wins over an index.
std::size_t vehicle_param(const httplib::Request& req, const protocol::Mission& mission) {
  if (!req.has_param("vehicle")) return 0;
  const std::string v = req.get_param_value("vehicle");
  for (std::size_t i = 0; i < mission.vehicles.size(); ++i) {
    if (mission.vehicles[i].id == v) return i;
  }
  std::size_t index = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), index);
  if (r.ec == std::errc() && r.ptr == v.data() + v.size() && index < mission.vehicles.size()) {
    return index;
  }
  throw Error(ErrorCode::kNotFound,
              "no vehicle \"" + v + "\" in the mission (an id or a 0-based index)", "?vehicle");
}

double time_limit_param(const httplib::Request& req, double cap) {
  if (!req.has_param("time_limit")) return std::min(kDefaultSolveTimeLimitS, cap);
  const std::string text = req.get_param_value("time_limit");
  double t = 0.0;
  try {
    std::size_t used = 0;
    t = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(t) || t <= 0.0) throw std::exception();
  } catch (const std::exception&) {
    throw Error(ErrorCode::kInvalidField, "time_limit: expected a number of seconds > 0",
                "?time_limit");
  }
  if (t > cap) {
    throw Error(ErrorCode::kTooLarge,
                "time_limit over the server's limit of " + std::to_string(cap) + " s",
                "?time_limit");
  }
  return t;
}

std::uint64_t seed_param(const httplib::Request& req) {
  if (!req.has_param("seed")) return 1;
  const std::string v = req.get_param_value("seed");
  std::uint64_t seed = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), seed);
  if (r.ec != std::errc() || r.ptr != v.data() + v.size()) {
    throw Error(ErrorCode::kInvalidField, "seed: expected an unsigned integer", "?seed");
  }
  return seed;
}

void check_instance_limits(const solver::Problem& p, const MissionLimits& limits) {
  if (static_cast<std::size_t>(p.num_nodes) > limits.max_tasks + 1) {
    throw Error(ErrorCode::kTooLarge,
                "node count over the server's limit of " + std::to_string(limits.max_tasks + 1),
                "/cost");
  }
  if (p.vehicles.size() > limits.max_vehicles) {
    throw Error(ErrorCode::kTooLarge,
                "vehicle count over the server's limit of " + std::to_string(limits.max_vehicles),
                "/budgets");
  }
}

}  // namespace

void add_tool_routes(ServerContext& ctx) {
  auto slots = std::make_shared<ToolSlots>(kToolConcurrency);

  ctx.route("/v1/energy", "POST",
            [&ctx, slots](const httplib::Request& req, httplib::Response& res) {
              if (!ctx.require_operator(req, res)) return;
              // Everything is validated before a slot is taken.
              protocol::Mission mission =
                  parse_limited_mission(req.body, ctx.config.limits, ctx.vessel_lookup());
              if (mission.vehicles.empty()) {
                throw Error(ErrorCode::kInvalidField, "expected at least one vehicle", "/vehicles");
              }
              const std::size_t vehicle = vehicle_param(req, mission);
              const bool scenarios = flag_param(req, "scenarios");
              const double nodes = static_cast<double>(mission.tasks.size() + 1);
              if (scenarios && nodes * nodes * mission.planner.scenarios > kMaxScenarioValues) {
                throw Error(ErrorCode::kTooLarge,
                            "scenario vectors of this mission are too large to return; lower "
                            "/planner/scenarios or leave out ?scenarios",
                            "?scenarios");
              }
              if (nodes * nodes * mission.planner.samples > kMaxLegSamples) {
                throw Error(ErrorCode::kTooLarge,
                            "legs x samples over the limit of a stateless request (" +
                                std::to_string(static_cast<long long>(kMaxLegSamples)) +
                                "); lower /planner/samples or plan it with POST /v1/missions",
                            "/planner/samples");
              }
              // The matrix is deterministic whatever the thread count; bound it to the cores.
              const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
              int& threads = mission.planner.threads;
              threads = threads <= 0 ? cores : std::min(threads, cores);

              ToolSlot slot(*slots, res);
              const energy::ScenarioMatrix matrix = flight::build_mission_matrix(mission, vehicle);
              send_json(res, 200, energy::energy_document(mission, vehicle, matrix, scenarios));
            });

  ctx.route(
      "/v1/solve", "POST", [&ctx, slots](const httplib::Request& req, httplib::Response& res) {
        if (!ctx.require_operator(req, res)) return;
        const solver::Problem problem = planner::parse_matrix_instance(req.body, "request body");
        check_instance_limits(problem, ctx.config.limits);
        solver::SolverOptions options;
        options.time_limit_seconds = time_limit_param(req, ctx.config.limits.max_time_limit_s);
        options.seed = seed_param(req);
        options.threads = 1;  // one core: the others serve planning jobs and requests

        ToolSlot slot(*slots, res);
        const nlohmann::ordered_json out =
            planner::to_json(planner::solve_instance(problem, options));
        res.status = 200;
        res.set_content(json_text(out), kJsonType);
      });
}

}  // namespace waverley::server
