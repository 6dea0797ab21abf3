#include "waverley/energy_model/leg_row.hpp"

#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/protocol/error.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace waverley::energy {
namespace {

constexpr double kCoarseStepS = 0.5;

int automatic_samples(const ScenarioMatrixOptions& matrix, const LegRowOptions& options) {
  const int wanted = options.samples > 0
                         ? options.samples
                         : std::max(matrix.scenarios, std::min(matrix.samples, 1000));
  return std::clamp(wanted, std::max(1, matrix.scenarios), std::max(1, matrix.samples));
}

}  // namespace

bool LegRowOptions::IsValid(std::string* error) const {
  if (samples < 0) return invalid(error, "samples must be >= 0 (0: automatic)");
  if (threads < 1) return invalid(error, "threads must be >= 1");
  if (!(std::isfinite(time_step_s) && time_step_s >= 0.0)) {
    return invalid(error, "time_step_s must be >= 0 (0: automatic)");
  }
  return true;
}

LegRowBuilder::LegRowBuilder(std::vector<MatrixNode> nodes, const protocol::Vessel& vessel,
                             const protocol::Environment& environment,
                             const TrajectoryOptions& trajectory,
                             const ScenarioMatrixOptions& matrix, const LegRowOptions& options)
    : nodes_(std::move(nodes)),
      model_(vessel),
      trajectory_(trajectory),
      scenarios_(matrix.scenarios),
      threads_(options.threads) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("leg row options: " + error);
  if (!matrix.IsValid(&error)) throw Error(ErrorCode::kInvalidField, error, "/planner");
  if (!trajectory.IsValid(&error)) throw Error(ErrorCode::kInvalidField, error, "/trajectory");
  if (trajectory_.mode == protocol::TrajectoryMode::kRealistic) {
    trajectory_.time_step_s = options.time_step_s > 0.0
                                  ? options.time_step_s
                                  : std::max(trajectory.time_step_s, kCoarseStepS);
  }
  const int count = automatic_samples(matrix, options);
  samples_.reserve(static_cast<std::size_t>(count));
  // Draw k of the matrix's seed: the same vehicle and weather as the matrix's scenario k.
  for (int k = 0; k < count; ++k) {
    samples_.push_back(make_sample_model(vessel, environment, draw_scenario(matrix.seed, k)));
  }
}

LegRow LegRowBuilder::row(protocol::LocalPoint from) const {
  const auto start = std::chrono::steady_clock::now();
  const int n = static_cast<int>(nodes_.size());
  const std::size_t count = samples_.size();
  LegRow out;
  out.samples = static_cast<int>(count);
  out.scenarios = scenarios_;
  out.mean_j.assign(static_cast<std::size_t>(n), 0.0);
  out.std_j.assign(static_cast<std::size_t>(n), 0.0);
  out.scenarios_j.assign(static_cast<std::size_t>(n) * scenarios_, 0.0f);
  const MatrixNode origin{"location", from, 0.0};

  // The same arithmetic as ScenarioMatrix's exact path (sum, two-pass moments), so that a row
  // from a node's own position reproduces that node's matrix row bit for bit.
  auto leg = [&](std::size_t leg_index) {
    const int j = static_cast<int>(leg_index);
    std::vector<double> energies(count);
    const Trajectory trajectory =
        leg_with_hold(origin, nodes_[static_cast<std::size_t>(j)], trajectory_);
    double sum = 0.0;
    for (std::size_t k = 0; k < count; ++k) {
      energies[k] = model_.energy_j(samples_[k], trajectory);
    }
    for (double e : energies) sum += e;
    const double mean = sum / static_cast<double>(count);
    double m2 = 0.0;
    for (double e : energies) m2 += (e - mean) * (e - mean);
    m2 /= static_cast<double>(count);
    out.mean_j[static_cast<std::size_t>(j)] = mean;
    out.std_j[static_cast<std::size_t>(j)] =
        count > 1 ? std::sqrt(m2 * count / (count - 1.0)) : 0.0;
    float* dst = out.scenarios_j.data() + static_cast<std::size_t>(j) * scenarios_;
    for (int s = 0; s < scenarios_; ++s) dst[s] = static_cast<float>(energies[s]);
  };

  parallel_for(static_cast<std::size_t>(n), std::clamp(threads_, 1, std::max(1, n)), leg);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

LegRow build_leg_row(protocol::LocalPoint from, const std::vector<MatrixNode>& nodes,
                     const protocol::Vessel& vessel, const protocol::Environment& environment,
                     const TrajectoryOptions& trajectory, const ScenarioMatrixOptions& matrix,
                     const LegRowOptions& options) {
  return LegRowBuilder(nodes, vessel, environment, trajectory, matrix, options).row(from);
}

}  // namespace waverley::energy
