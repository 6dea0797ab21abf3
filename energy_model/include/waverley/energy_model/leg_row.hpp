// Legs from an arbitrary point: for a location L (a vehicle's reported position when it asks
// for a replan, SPEC §2 "replan start legs") and the nodes of a scenario matrix, the energy of
// every leg L -> j under the *same* scenario draws as the matrix (common random numbers:
// scenario s of the row is the vehicle model and weather of scenario s of the matrix, so route
// sums mixing row and matrix legs stay per-scenario sums).
//
// Legs are evaluated exactly (no heading tables): a row is n legs, not n^2, so the tables would
// cost more to fill than they save. Fewer draws than the matrix may be used for speed; the
// first `scenarios` draws are always evaluated since they are kept as vectors. Realistic
// trajectories are sampled at a coarser step by default (LegRowOptions::time_step_s).
#pragma once

#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/energy_model/scenario_matrix.hpp"
#include "waverley/energy_model/trajectory.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace waverley::energy {

struct LegRowOptions {
  // Draws behind mean and std. 0: automatic, max(scenarios, min(matrix samples, 1000)): the
  // standard error of a leg mean is then about 3 % of the leg's spread, far below the
  // supervisor's thresholds, at a tenth of the work of 10,000 draws. Never below `scenarios`
  // and never above the matrix's samples.
  int samples = 0;
  int threads = 1;  // rows are computed on request threads: 1 by default
  // Realistic trajectories only: the step the row's turns and surge ramps are sampled at. 0:
  // automatic, max(the matrix's step, 0.5 s). Steps keep the exact mean rate of each interval
  // (the distance and angle are exact whatever the step), so a coarser step only changes where
  // the smooth power curve is sampled: about 5x fewer states than at 10 Hz for a measured
  // difference of about 1e-3 of a leg's mean (4e-3 at 1 s) (tests/energy_model/leg_row_test.cpp).
  // Set it to the matrix's step to reproduce the matrix's legs exactly.
  double time_step_s = 0.0;
  bool IsValid(std::string* error) const;  // samples >= 0, threads >= 1, time_step_s >= 0
};

struct LegRow {
  int samples = 0;                    // draws behind mean_j / std_j
  int scenarios = 0;                  // per-leg vectors kept (the matrix's)
  std::vector<double> mean_j, std_j;  // [j] (a node at `from` costs its hold only)
  std::vector<float> scenarios_j;     // [j][s], j-major, scenarios floats per node
  double seconds = 0.0;
  const float* scenario_row(int j) const {
    return scenarios_j.data() + static_cast<std::size_t>(j) * scenarios;
  }
};

// Holds the vessel model and the first draws of a matrix's seed, so that rows for many
// locations (one per replan) do not rebuild them. Immutable after construction: row() may be
// called from several threads at once.
class LegRowBuilder {
 public:
  // `matrix` gives the seed, samples and scenarios the matrix was built with.
  LegRowBuilder(std::vector<MatrixNode> nodes, const protocol::Vessel& vessel,
                const protocol::Environment& environment, const TrajectoryOptions& trajectory,
                const ScenarioMatrixOptions& matrix, const LegRowOptions& options = {});

  // Legs from `from` (a node with no hold) to every node, including station keeping at hold
  // nodes, exactly as the matrix's legs i -> j.
  LegRow row(protocol::LocalPoint from) const;

  int samples() const { return static_cast<int>(samples_.size()); }
  int scenarios() const { return scenarios_; }
  const std::vector<MatrixNode>& nodes() const { return nodes_; }

 private:
  std::vector<MatrixNode> nodes_;
  LegEnergyModel model_;
  TrajectoryOptions trajectory_;
  std::vector<SampleModel> samples_;
  int scenarios_ = 0;
  int threads_ = 1;
};

// One-off convenience: LegRowBuilder(...).row(from).
LegRow build_leg_row(protocol::LocalPoint from, const std::vector<MatrixNode>& nodes,
                     const protocol::Vessel& vessel, const protocol::Environment& environment,
                     const TrajectoryOptions& trajectory, const ScenarioMatrixOptions& matrix,
                     const LegRowOptions& options = {});

}  // namespace waverley::energy
