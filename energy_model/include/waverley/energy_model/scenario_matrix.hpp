// The core data structure: for every ordered pair of nodes (i, j), the electrical energy of the
// leg i -> j (plus station keeping at j when j is a hold task) under N Monte Carlo scenarios.
// Per leg it keeps mean, std and skewness over `samples` draws and the first `scenarios` draws as
// a float vector, stored [i][j][s] (row = from), for the planner's chance constraint and the
// supervisor's survival functions. Every leg of every vehicle uses the same draw per scenario.
#pragma once

#include "waverley/energy_model/trajectory.hpp"
#include "waverley/protocol/geo.hpp"
#include "waverley/protocol/mission.hpp"
#include "waverley/protocol/vessel.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace waverley::energy {

struct MatrixNode {
  std::string id;
  protocol::LocalPoint position;
  double hold_s = 0.0;  // station keeping on arrival (hold tasks)
};

struct ScenarioMatrixOptions {
  int samples = 10000;   // draws behind mean / std / skewness
  int scenarios = 1000;  // draws kept as vectors (<= samples)
  std::uint64_t seed = 1;
  int threads = 0;  // 0: all hardware threads
  // Evaluate recurring motion states on a 5-degree heading grid per sample and interpolate
  // (see src/heading_power_table.hpp): an order of magnitude faster for realistic trajectories,
  // within about 1e-4 of the exact energies (tests/energy_model). false: every state exactly.
  bool tabulate_headings = true;
  std::size_t max_table_bytes = std::size_t{512} << 20;  // tables beyond this are not kept
  bool IsValid(std::string* error) const;
};

struct NormalitySummary {
  int legs_tested = 0;
  int legs_rejected = 0;
  double fraction_rejected = 0.0;
  double mean_statistic = 0.0;  // mean Anderson-Darling A*^2 over tested legs
};

struct MatrixTimings {
  double trajectories_s = 0.0;
  double sampling_s = 0.0;
  double total_s = 0.0;
  double sample_legs_per_s = 0.0;  // samples * legs / sampling time
  int threads = 0;
};

class ScenarioMatrix {
 public:
  ScenarioMatrix() = default;
  ScenarioMatrix(std::vector<MatrixNode> nodes, int samples, int scenarios);

  int size() const { return n_; }
  int samples() const { return samples_; }
  int scenarios() const { return scenarios_; }
  const std::vector<MatrixNode>& nodes() const { return nodes_; }

  double mean(int i, int j) const { return mean_[index(i, j)]; }
  double stddev(int i, int j) const { return std_[index(i, j)]; }
  double skewness(int i, int j) const { return skew_[index(i, j)]; }
  double anderson_darling(int i, int j) const { return ad_[index(i, j)]; }
  // Scenario s of leg (i, j); the vector of leg (i, j) is contiguous.
  const float* scenario_row(int i, int j) const {
    return scenarios_data_.data() + static_cast<std::size_t>(index(i, j)) * scenarios_;
  }
  std::size_t scenario_bytes() const { return scenarios_data_.size() * sizeof(float); }

  const NormalitySummary& normality() const { return normality_; }
  // Scales each leg's energies (mean, std and stored scenarios) by factor[i * size() + j] > 0;
  // skewness and the normality statistic do not change. Flight mode calibrates a paper-mode
  // matrix to the flown legs with it (flight_model/flight_matrix.hpp).
  void scale_legs(const std::vector<double>& factor);
  const MatrixTimings& timings() const { return timings_; }

 private:
  friend class ScenarioMatrixBuilder;
  int index(int i, int j) const { return i * n_ + j; }

  std::vector<MatrixNode> nodes_;
  int n_ = 0, samples_ = 0, scenarios_ = 0;
  std::vector<double> mean_, std_, skew_, ad_;
  std::vector<float> scenarios_data_;
  NormalitySummary normality_;
  MatrixTimings timings_;
};

// Called from the calling thread with (legs done, legs total) while the matrix is built.
using ProgressCallback = std::function<void(std::size_t done, std::size_t total)>;

ScenarioMatrix build_scenario_matrix(const std::vector<MatrixNode>& nodes,
                                     const protocol::Vessel& vessel,
                                     const protocol::Environment& environment,
                                     const TrajectoryOptions& trajectory,
                                     const ScenarioMatrixOptions& options,
                                     const ProgressCallback& progress = {});

// The reference trajectory of leg (from -> to) including station keeping at `to`.
Trajectory leg_with_hold(const MatrixNode& from, const MatrixNode& to,
                         const TrajectoryOptions& options);

}  // namespace waverley::energy
