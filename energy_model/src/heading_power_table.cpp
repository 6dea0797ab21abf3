#include "heading_power_table.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace waverley::energy::detail {

HeadingPowerTables::ShapeKey HeadingPowerTables::key_of(const ReferenceState& s) {
  return {
      s.nu[0], s.nu[1], s.nu[2], s.nu_dot[0], s.nu_dot[1], s.nu_dot[2], static_cast<int>(s.mode)};
}

HeadingPowerTables::Stencil HeadingPowerTables::stencil(double psi) {
  constexpr double kStep = 2.0 * std::numbers::pi / kHeadings;
  double x = psi / kStep;
  x -= kHeadings * std::floor(x / kHeadings);  // [0, kHeadings)
  const int i = std::min(static_cast<int>(x), kHeadings - 1);
  const double t = x - i, t2 = t * t, t3 = t2 * t;
  Stencil s;
  for (int k = 0; k < 4; ++k) s.index[k] = (i - 1 + k + kHeadings) % kHeadings;
  // Catmull-Rom: exact for quadratics, continuous first derivative.
  s.weight = {0.5 * (-t3 + 2 * t2 - t), 0.5 * (3 * t3 - 5 * t2 + 2), 0.5 * (-3 * t3 + 4 * t2 + t),
              0.5 * (t3 - t2)};
  return s;
}

HeadingPowerTables::HeadingPowerTables(const std::vector<Trajectory>& trajectories,
                                       std::size_t samples, std::size_t max_bytes)
    : samples_(samples) {
  std::map<ShapeKey, std::size_t> uses;
  std::map<ShapeKey, const ReferenceState*> example;
  for (const Trajectory& t : trajectories) {
    for (const ReferenceState& s : t.states) {
      const ShapeKey key = key_of(s);
      ++uses[key];
      example.emplace(key, &s);
    }
  }
  // Tabulating costs kHeadings evaluations per sample; worth it for states used more often.
  std::vector<std::pair<std::size_t, ShapeKey>> ranked;
  for (const auto& [key, count] : uses) {
    if (count > static_cast<std::size_t>(kHeadings)) ranked.emplace_back(count, key);
  }
  std::sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  const std::size_t bytes_per_shape = samples * kHeadings * sizeof(float);
  const std::size_t limit = bytes_per_shape > 0 ? max_bytes / bytes_per_shape : 0;
  for (std::size_t r = 0; r < ranked.size() && r < limit; ++r) {
    index_.emplace(ranked[r].second, static_cast<int>(shapes_.size()));
    shapes_.push_back(*example.at(ranked[r].second));
  }
  table_.assign(samples * shapes_.size() * kHeadings, 0.0);
}

void HeadingPowerTables::fill(const LegEnergyModel& model, const SampleModel& sample,
                              std::size_t k) {
  constexpr double kStep = 2.0 * std::numbers::pi / kHeadings;
  for (std::size_t shape = 0; shape < shapes_.size(); ++shape) {
    ReferenceState s = shapes_[shape];
    for (int h = 0; h < kHeadings; ++h) {
      s.psi = h * kStep;
      table_[offset(shape, h) + k] = static_cast<float>(model.power(sample, s).total_w());
    }
  }
}

int HeadingPowerTables::find(const ReferenceState& s) const {
  const auto it = index_.find(key_of(s));
  return it == index_.end() ? -1 : it->second;
}

std::vector<HeadingPowerTables::TabulatedState> HeadingPowerTables::resolve(
    const Trajectory& trajectory) const {
  std::vector<TabulatedState> states;
  states.reserve(trajectory.states.size());
  for (const ReferenceState& s : trajectory.states) {
    TabulatedState t;
    t.shape = find(s);
    if (t.shape >= 0) t.at = stencil(s.psi);
    t.state = &s;
    states.push_back(t);
  }
  return states;
}

void HeadingPowerTables::add_energy(const LegEnergyModel& model,
                                    const std::vector<SampleModel>& samples,
                                    const std::vector<TabulatedState>& states,
                                    std::vector<double>& energies) const {
  const std::size_t count = samples.size();
  for (const TabulatedState& t : states) {
    const double duration = t.state->duration_s;
    if (t.shape < 0) {
      for (std::size_t k = 0; k < count; ++k) {
        energies[k] += model.power(samples[k], *t.state).total_w() * duration;
      }
      continue;
    }
    const auto shape = static_cast<std::size_t>(t.shape);
    const float* p0 = table_.data() + offset(shape, t.at.index[0]);
    const float* p1 = table_.data() + offset(shape, t.at.index[1]);
    const float* p2 = table_.data() + offset(shape, t.at.index[2]);
    const float* p3 = table_.data() + offset(shape, t.at.index[3]);
    const double w0 = duration * t.at.weight[0], w1 = duration * t.at.weight[1];
    const double w2 = duration * t.at.weight[2], w3 = duration * t.at.weight[3];
    for (std::size_t k = 0; k < count; ++k) {
      energies[k] += w0 * p0[k] + w1 * p1[k] + w2 * p2[k] + w3 * p3[k];
    }
  }
}

}  // namespace waverley::energy::detail
