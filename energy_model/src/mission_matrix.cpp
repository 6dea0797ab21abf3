#include "waverley/energy_model/mission_matrix.hpp"

#include "waverley/protocol/error.hpp"

#include <cmath>

namespace waverley::energy {

std::vector<MatrixNode> mission_nodes(const protocol::Mission& mission) {
  std::vector<MatrixNode> nodes;
  nodes.reserve(mission.tasks.size() + 1);
  nodes.push_back({"home", {0.0, 0.0}, 0.0});
  for (const protocol::Task& task : mission.tasks) {
    const double hold = task.kind == protocol::TaskKind::kHold ? task.hold_s : 0.0;
    nodes.push_back({task.id, task.position.local, hold});
  }
  return nodes;
}

ScenarioMatrixOptions matrix_options(const protocol::PlannerOptions& planner) {
  ScenarioMatrixOptions o;
  o.samples = planner.samples;
  o.scenarios = planner.scenarios;
  o.seed = planner.seed;
  o.threads = planner.threads;
  return o;
}

ScenarioMatrix build_mission_matrix(const protocol::Mission& mission, std::size_t vehicle,
                                    const ProgressCallback& progress) {
  if (vehicle >= mission.vehicles.size()) {
    throw Error(ErrorCode::kInvalidField,
                "expected a vehicle index below " + std::to_string(mission.vehicles.size()),
                "/vehicles");
  }
  const protocol::Vehicle& v = mission.vehicles[vehicle];
  const TrajectoryOptions trajectory =
      TrajectoryOptions::from(v.vessel, v.speed_mps(), mission.planner);
  return build_scenario_matrix(mission_nodes(mission), v.vessel, mission.environment, trajectory,
                               matrix_options(mission.planner), progress);
}

namespace {

template <typename Get>
nlohmann::json square(int n, Get get) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (int j = 0; j < n; ++j) row.push_back(get(i, j));
    rows.push_back(std::move(row));
  }
  return rows;
}

// JSON has no NaN: untested legs (diagonal, zero spread) are null.
nlohmann::json number_or_null(double x) { return std::isfinite(x) ? nlohmann::json(x) : nullptr; }

}  // namespace

nlohmann::json to_json(const ScenarioMatrix& m, bool include_scenarios) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const MatrixNode& node : m.nodes()) nodes.push_back(node.id);
  const int n = m.size();
  const NormalitySummary& ns = m.normality();
  const MatrixTimings& t = m.timings();
  nlohmann::json j = {
      {"nodes", nodes},
      {"samples", m.samples()},
      {"scenarios", m.scenarios()},
      {"mean_j", square(n, [&](int a, int b) { return m.mean(a, b); })},
      {"std_j", square(n, [&](int a, int b) { return m.stddev(a, b); })},
      {"skewness", square(n, [&](int a, int b) { return m.skewness(a, b); })},
      {"normality",
       {{"test", "anderson-darling"},
        {"critical_5pct", 0.752},
        {"legs_tested", ns.legs_tested},
        {"legs_rejected", ns.legs_rejected},
        {"fraction_rejected", ns.fraction_rejected},
        {"mean_statistic", ns.mean_statistic},
        {"statistic", square(n,
                             [&](int a, int b) {
                               return a == b ? nlohmann::json(nullptr)
                                             : number_or_null(m.anderson_darling(a, b));
                             })}}},
      {"timings",
       {{"setup_s", t.trajectories_s},
        {"sampling_s", t.sampling_s},
        {"total_s", t.total_s},
        {"sample_legs_per_s", t.sample_legs_per_s},
        {"threads", t.threads}}},
      {"scenario_bytes", m.scenario_bytes()},
  };
  if (include_scenarios) {
    j["scenarios_j"] = square(n, [&](int a, int b) {
      const float* row = m.scenario_row(a, b);
      return std::vector<float>(row, row + m.scenarios());
    });
  }
  return j;
}

}  // namespace waverley::energy
