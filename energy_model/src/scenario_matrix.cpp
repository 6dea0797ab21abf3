#include "waverley/energy_model/scenario_matrix.hpp"

#include "heading_power_table.hpp"

#include "waverley/core/threads.hpp"
#include "waverley/energy_model/leg_energy.hpp"
#include "waverley/energy_model/normality.hpp"
#include "waverley/energy_model/parallel_for.hpp"
#include "waverley/energy_model/scenario.hpp"
#include "waverley/protocol/error.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

namespace waverley::energy {

bool ScenarioMatrixOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* message) {
    if (error) *error = message;
    return false;
  };
  if (samples < 1) return fail("samples: expected an integer >= 1");
  if (scenarios < 0) return fail("scenarios: expected an integer >= 0");
  if (scenarios > samples) return fail("scenarios: expected at most `samples`");
  if (threads < 0) return fail("threads: expected an integer >= 0 (0: all cores)");
  return true;
}

ScenarioMatrix::ScenarioMatrix(std::vector<MatrixNode> nodes, int samples, int scenarios)
    : nodes_(std::move(nodes)),
      n_(static_cast<int>(nodes_.size())),
      samples_(samples),
      scenarios_(scenarios) {
  const auto legs = static_cast<std::size_t>(n_) * n_;
  mean_.assign(legs, 0.0);
  std_.assign(legs, 0.0);
  skew_.assign(legs, 0.0);
  ad_.assign(legs, 0.0);
  scenarios_data_.assign(legs * scenarios_, 0.0f);
}

Trajectory leg_with_hold(const MatrixNode& from, const MatrixNode& to,
                         const TrajectoryOptions& options) {
  Trajectory t = leg_trajectory(from.position, to.position, options);
  if (to.hold_s > 0.0) {
    // Station keeping at the heading of arrival (the heading the leg ends on).
    const double psi = t.states.empty() ? 0.0 : t.states.back().psi;
    const Trajectory hold = hold_trajectory(psi, to.hold_s);
    t.states.insert(t.states.end(), hold.states.begin(), hold.states.end());
    t.duration_s += hold.duration_s;
    t.steps += hold.steps;
  }
  return t;
}

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// Fills a ScenarioMatrix row by row on a pool of threads. A leg's numbers depend only on its
// trajectory and the sample models, never on which thread computed it, so the result is the same
// for any thread count.
class ScenarioMatrixBuilder {
 public:
  ScenarioMatrixBuilder(ScenarioMatrix& matrix, const LegEnergyModel& model,
                        const std::vector<SampleModel>& samples,
                        const std::vector<Trajectory>& trajectories,
                        const detail::HeadingPowerTables* tables)
      : m_(matrix),
        model_(model),
        samples_(samples),
        trajectories_(trajectories),
        tables_(tables) {}

  // The whole build (the free function forwards here: this class may write the matrix).
  static ScenarioMatrix build(const std::vector<MatrixNode>& nodes, const protocol::Vessel& vessel,
                              const protocol::Environment& environment,
                              const TrajectoryOptions& trajectory,
                              const ScenarioMatrixOptions& options,
                              const ProgressCallback& progress);

  void run(int threads, const ProgressCallback& progress) {
    const std::size_t total = static_cast<std::size_t>(m_.n_) * (m_.n_ - 1);
    std::vector<std::thread> pool;
    pool.reserve(threads);
    for (int t = 0; t < threads; ++t) pool.emplace_back([this] { work(); });
    {
      // The calling thread reports progress; workers only bump a counter.
      std::unique_lock lock(mutex_);
      while (running_ > 0 || !started_all(threads)) {
        done_cv_.wait_for(lock, std::chrono::milliseconds(100));
        if (progress && running_ > 0) progress(legs_done_.load(), total);
      }
    }
    for (auto& thread : pool) thread.join();
    if (error_) std::rethrow_exception(error_);
    // Workers may all finish before the first poll: always report the end.
    if (progress) progress(legs_done_.load(), total);
    summarise_normality();
  }

 private:
  bool started_all(int threads) const { return started_ == threads; }

  void work() {
    {
      std::lock_guard lock(mutex_);
      ++started_;
      ++running_;
    }
    std::vector<double> energies(samples_.size());
    std::vector<double> sorted;
    try {
      for (int i = next_row_++; i < m_.n_ && !failed_; i = next_row_++) {
        for (int j = 0; j < m_.n_; ++j) {
          if (j == i) continue;
          compute_leg(i, j, energies, sorted);
          ++legs_done_;
        }
      }
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      failed_ = true;
    }
    std::lock_guard lock(mutex_);
    --running_;
    done_cv_.notify_all();
  }

  void compute_leg(int i, int j, std::vector<double>& energies, std::vector<double>& sorted) {
    const Trajectory& trajectory = trajectories_[m_.index(i, j)];
    const std::size_t count = samples_.size();
    double sum = 0.0;
    const int leg = m_.index(i, j);
    if (tables_ != nullptr) {
      std::fill(energies.begin(), energies.end(), 0.0);
      tables_->add_energy(model_, samples_, tables_->resolve(trajectory), energies);
    } else {
      for (std::size_t k = 0; k < count; ++k)
        energies[k] = model_.energy_j(samples_[k], trajectory);
    }
    for (double e : energies) sum += e;
    // Two-pass central moments: exact enough for skewness where a one-pass sum of cubes is not.
    const double mean = sum / static_cast<double>(count);
    double m2 = 0.0, m3 = 0.0;
    for (double e : energies) {
      const double d = e - mean;
      m2 += d * d;
      m3 += d * d * d;
    }
    m2 /= static_cast<double>(count);
    m3 /= static_cast<double>(count);
    m_.mean_[leg] = mean;
    m_.std_[leg] = count > 1 ? std::sqrt(m2 * count / (count - 1.0)) : 0.0;
    m_.skew_[leg] = m2 > 1e-24 * mean * mean && m2 > 0.0 ? m3 / std::pow(m2, 1.5) : 0.0;

    float* row = m_.scenarios_data_.data() + static_cast<std::size_t>(leg) * m_.scenarios_;
    for (int s = 0; s < m_.scenarios_; ++s) row[s] = static_cast<float>(energies[s]);

    // Normality of the stored scenarios (the vectors the planner and supervisor use).
    sorted.assign(energies.begin(), energies.begin() + m_.scenarios_);
    const NormalityTest test = anderson_darling(sorted);
    m_.ad_[leg] = test.tested ? test.statistic : std::nan("");
  }

  void summarise_normality() {
    NormalitySummary& s = m_.normality_;
    double sum = 0.0;
    for (int i = 0; i < m_.n_; ++i) {
      for (int j = 0; j < m_.n_; ++j) {
        const double a = m_.ad_[m_.index(i, j)];
        if (i == j || std::isnan(a)) continue;
        ++s.legs_tested;
        s.legs_rejected += a > kAndersonDarlingCritical5;
        sum += a;
      }
    }
    if (s.legs_tested > 0) {
      s.fraction_rejected = static_cast<double>(s.legs_rejected) / s.legs_tested;
      s.mean_statistic = sum / s.legs_tested;
    }
  }

  ScenarioMatrix& m_;
  const LegEnergyModel& model_;
  const std::vector<SampleModel>& samples_;
  const std::vector<Trajectory>& trajectories_;
  const detail::HeadingPowerTables* tables_;

  std::atomic<int> next_row_{0};
  std::atomic<std::size_t> legs_done_{0};
  std::atomic<bool> failed_{false};
  std::mutex mutex_;
  std::condition_variable done_cv_;
  int started_ = 0, running_ = 0;
  std::exception_ptr error_;
};

ScenarioMatrix ScenarioMatrixBuilder::build(const std::vector<MatrixNode>& nodes,
                                            const protocol::Vessel& vessel,
                                            const protocol::Environment& environment,
                                            const TrajectoryOptions& trajectory,
                                            const ScenarioMatrixOptions& options,
                                            const ProgressCallback& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw Error(ErrorCode::kInvalidField, error, "/planner");
  if (!trajectory.IsValid(&error)) throw Error(ErrorCode::kInvalidField, error, "/trajectory");
  if (nodes.empty()) throw Error(ErrorCode::kInvalidField, "expected at least one node", "/nodes");
  const auto start = std::chrono::steady_clock::now();

  ScenarioMatrix matrix(nodes, options.samples, options.scenarios);
  const int n = matrix.size();
  const int threads = std::clamp(core::resolve_threads(options.threads), 1, std::max(1, n));
  const auto size = static_cast<std::size_t>(n);
  std::vector<Trajectory> trajectories(size * size);
  parallel_for(size, threads, [&](std::size_t i) {
    for (std::size_t j = 0; j < size; ++j) {
      if (i != j) trajectories[i * size + j] = leg_with_hold(nodes[i], nodes[j], trajectory);
    }
  });
  // One vehicle model and weather per scenario, shared by every leg (common random numbers).
  std::vector<SampleModel> samples;
  samples.reserve(options.samples);
  for (int k = 0; k < options.samples; ++k) {
    samples.push_back(make_sample_model(vessel, environment, draw_scenario(options.seed, k)));
  }
  matrix.timings_.trajectories_s = seconds_since(start);

  const LegEnergyModel model(vessel);
  const auto sampling_start = std::chrono::steady_clock::now();
  std::optional<detail::HeadingPowerTables> tables;
  if (options.tabulate_headings && n > 1) {
    tables.emplace(trajectories, samples.size(), options.max_table_bytes);
    if (tables->empty()) {
      tables.reset();
    } else {
      parallel_for(samples.size(), threads,
                   [&](std::size_t k) { tables->fill(model, samples[k], k); });
    }
  }
  if (n > 1) {
    ScenarioMatrixBuilder(matrix, model, samples, trajectories, tables ? &*tables : nullptr)
        .run(threads, progress);
  }

  MatrixTimings& t = matrix.timings_;
  t.sampling_s = seconds_since(sampling_start);
  t.total_s = seconds_since(start);
  t.threads = threads;
  const double sample_legs = static_cast<double>(options.samples) * n * (n - 1);
  t.sample_legs_per_s = t.sampling_s > 0.0 ? sample_legs / t.sampling_s : 0.0;
  return matrix;
}

ScenarioMatrix build_scenario_matrix(const std::vector<MatrixNode>& nodes,
                                     const protocol::Vessel& vessel,
                                     const protocol::Environment& environment,
                                     const TrajectoryOptions& trajectory,
                                     const ScenarioMatrixOptions& options,
                                     const ProgressCallback& progress) {
  return ScenarioMatrixBuilder::build(nodes, vessel, environment, trajectory, options, progress);
}

void ScenarioMatrix::scale_legs(const std::vector<double>& factor) {
  if (factor.size() != mean_.size()) {
    throw std::invalid_argument("scale_legs: expected one factor per leg");
  }
  for (std::size_t k = 0; k < factor.size(); ++k) {
    mean_[k] *= factor[k];
    std_[k] *= factor[k];
    float* s = scenarios_data_.data() + k * static_cast<std::size_t>(scenarios_);
    for (int i = 0; i < scenarios_; ++i) s[i] = static_cast<float>(s[i] * factor[k]);
  }
}

}  // namespace waverley::energy
