// Power of recurring reference states as a function of heading, per Monte Carlo sample.
//
// Every leg of a matrix reuses the same few motion states (the cruise, the steps of the turn
// profile and of the speed ramps) and differs only in heading, and the power depends on heading
// only through the wind and current seen in the body frame, smoothly. So instead of evaluating
// the full model (inverse dynamics, gust quadrature, allocation, power curves) for every state of
// every leg of every sample, each recurring state is evaluated once per sample on a grid of
// headings and interpolated (periodic Catmull-Rom): 72 evaluations per state and sample instead
// of one per leg that uses it. States that recur less often than the grid has points are
// evaluated exactly. The interpolation error is measured in tests/energy_model.
#pragma once

#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/trajectory.hpp"

#include <array>
#include <cstddef>
#include <map>
#include <tuple>
#include <vector>

namespace waverley::energy::detail {

class HeadingPowerTables {
 public:
  static constexpr int kHeadings = 72;  // 5 degree grid

  // Interpolation stencil for one heading: four grid indices and their weights (sum 1).
  struct Stencil {
    std::array<int, 4> index{};
    std::array<double, 4> weight{};
  };
  static Stencil stencil(double psi);

  // A trajectory state resolved against the tables: `shape` < 0 means evaluate exactly.
  struct TabulatedState {
    int shape = -1;
    Stencil at;
    const ReferenceState* state = nullptr;
  };

  // Finds the states worth tabulating over all `trajectories`, keeping the table within
  // `max_bytes` for `samples` samples.
  HeadingPowerTables(const std::vector<Trajectory>& trajectories, std::size_t samples,
                     std::size_t max_bytes);

  bool empty() const { return shapes_.empty(); }
  std::size_t shapes() const { return shapes_.size(); }

  // Fills sample k's tables; calls for different k may run concurrently.
  void fill(const LegEnergyModel& model, const SampleModel& sample, std::size_t k);

  std::vector<TabulatedState> resolve(const Trajectory& trajectory) const;

  // Adds the energy of a resolved trajectory for every sample to energies[k] (exact states
  // evaluated with `model`). Sweeps the samples innermost: the table is laid out
  // [shape][heading][sample] so that a leg reads contiguous runs.
  void add_energy(const LegEnergyModel& model, const std::vector<SampleModel>& samples,
                  const std::vector<TabulatedState>& states, std::vector<double>& energies) const;

 private:
  // States from one profile are bitwise identical across legs, so an exact key finds them.
  using ShapeKey = std::tuple<double, double, double, double, double, double, int>;
  static ShapeKey key_of(const ReferenceState& s);
  int find(const ReferenceState& s) const;
  std::size_t offset(std::size_t shape, int heading) const {
    return (shape * kHeadings + static_cast<std::size_t>(heading)) * samples_;
  }

  std::vector<ReferenceState> shapes_;  // psi and duration unused
  std::map<ShapeKey, int> index_;       // shape of a key
  std::size_t samples_ = 0;
  // [shape][heading][sample], W; float halves the memory traffic (relative error 6e-8).
  std::vector<float> table_;
};

}  // namespace waverley::energy::detail
