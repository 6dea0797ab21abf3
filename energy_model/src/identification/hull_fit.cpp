// Output error with a noise model, rather than equation error, because of what a log holds: u,
// v and r are the EKF's estimates from 1.5 m GPS fixes and an IMU, noisy and correlated over
// seconds. Equation error needs the accelerations, and differentiating those estimates
// amplifies their noise into exactly the regressor that multiplies the added mass, which
// errors-in-variables then biases towards zero; smoothing first trades that for lag. Output
// error simulates the model forward from each window's initial velocity under the logged force
// and compares velocities, so the accelerations are never formed. But plain output error is
// biased too on these logs: the EKF's velocity error persists for seconds, and in closed loop
// the autopilot reacts to it, so the logged force is correlated with the error it leaves; a fit
// then makes the hull slower to follow (more added mass, less damping) than it is. The residual
// is therefore whitened with an AR(1) model of that error per channel, e(t) - phi e(t - dt),
// phi from the residuals' own autocorrelation (the prediction-error method, consistent in
// closed loop when the noise model holds): its increments are what the IMU measured between two
// rows plus the GPS corrections, white enough that the covariance is honest as well. Each
// window's initial velocity is estimated with the coefficients (the logged one is only the
// EKF's guess), eliminated by the Schur solver and as a nuisance in the information and the
// covariance. Windows break where the log does (gaps, supply-limited thrust).
#include "hull_fit.hpp"

#include "hull_dynamics.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace waverley::energy::identification {

const std::array<const char*, kHullFactors> kHullFactorNames = {
    "x_udot", "y_vdot", "n_rdot", "x_u", "x_uu", "y_v", "y_vv", "n_r", "n_rr", "y_r", "n_v"};

namespace {

template <typename T>
HullCoefficients<T> scaled_hull(const HullModel& prior, const T* theta) {
  using std::exp;
  HullCoefficients<T> h = HullCoefficients<T>::from(prior);
  h.xudot *= exp(theta[0]);
  h.yvdot *= exp(theta[1]);
  h.nrdot *= exp(theta[2]);
  h.xu *= exp(theta[3]);
  h.xuu *= exp(theta[4]);
  h.yv *= exp(theta[5]);
  h.yvv *= exp(theta[6]);
  h.nr *= exp(theta[7]);
  h.nrr *= exp(theta[8]);
  h.yr *= exp(theta[9]);
  h.nv *= exp(theta[10]);
  return h;
}

// The window simulated from its initial velocity; residual (simulated - logged) whitened by the
// AR(1) noise model and weighted: w sqrt(1 - phi^2) e_0, then w (e_j - phi e_j-1).
struct WindowResidual {
  const HullWindow* window;
  const HullModel* prior;
  std::array<double, 3> weight;
  std::array<double, 3> phi;

  template <typename T>
  bool operator()(const T* theta, const T* initial, T* residual) const {
    const HullCoefficients<T> h = scaled_hull(*prior, theta);
    T nu[3] = {initial[0], initial[1], initial[2]};
    T previous[3];
    const int length = window->length();
    for (int j = 0; j < length; ++j) {
      const auto row = static_cast<std::size_t>(3 * j);
      for (int c = 0; c < 3; ++c) {
        const auto cc = static_cast<std::size_t>(c);
        const T error = nu[c] - T(window->nu[row + cc]);
        residual[3 * j + c] = j == 0 ? T(weight[cc] * std::sqrt(1.0 - phi[cc] * phi[cc])) * error
                                     : T(weight[cc]) * (error - T(phi[cc]) * previous[c]);
        previous[c] = error;
      }
      if (j + 1 < length) {
        hull_rk4_step(h, nu, &window->tau[row], window->dt[static_cast<std::size_t>(j)]);
      }
    }
    return true;
  }
};

struct SoftBound {
  double scale;
  template <typename T>
  bool operator()(const T* theta, T* residual) const {
    for (int i = 0; i < kHullFactors; ++i) residual[i] = T(scale) * theta[i];
    return true;
  }
};

double median_step(const VehicleLog& log) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < log.rows(); ++k) steps.push_back(log.t_s[k] - log.t_s[k - 1]);
  if (steps.empty()) return 0.05;
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

// A window where the vessel sits still with the thrusters off says nothing about the hull.
bool at_rest(const HullWindow& w) {
  for (double f : w.tau) {
    if (f != 0.0) return false;
  }
  for (std::size_t i = 0; i < w.nu.size(); i += 3) {
    if (std::abs(w.nu[i]) > 0.05 || std::abs(w.nu[i + 1]) > 0.05 || std::abs(w.nu[i + 2]) > 0.02)
      return false;
  }
  return true;
}

}  // namespace

struct HullFit::Problem {
  ceres::Problem problem;
  std::array<double, kHullFactors> theta{};
  std::vector<std::array<double, 3>> initial;
};

HullFit::HullFit(const std::vector<VehicleLog>& logs, const std::vector<LogForces>& forces,
                 const HullModel& prior, double window_s, double max_factor)
    : prior_(prior), log_bound_(std::log(max_factor)) {
  for (std::size_t l = 0; l < logs.size(); ++l) {
    const VehicleLog& log = logs[l];
    const LogForces& f = forces[l];
    const auto rows_per_window = std::max<std::size_t>(
        3, static_cast<std::size_t>(std::lround(window_s / median_step(log))));
    std::size_t start = 0;
    while (start < log.rows()) {
      // A stretch of usable rows without a gap.
      if (!f.usable[start]) {
        ++start;
        continue;
      }
      std::size_t end = start + 1;
      while (end < log.rows() && !f.segment_start[end] && f.usable[end]) ++end;
      // Consecutive windows share their boundary row, so every step of the segment is used.
      for (std::size_t first = start; first + 1 < end; first += rows_per_window - 1) {
        const std::size_t last = std::min(end, first + rows_per_window);
        if (last - first < std::max<std::size_t>(3, rows_per_window / 2)) break;
        HullWindow w;
        for (std::size_t k = first; k < last; ++k) {
          w.nu.insert(w.nu.end(), {log.u[k], log.v[k], log.r[k]});
          if (k + 1 < last) {
            w.tau.insert(w.tau.end(), {f.tau[k].x(), f.tau[k].y(), f.tau[k].z()});
            w.dt.push_back(log.t_s[k + 1] - log.t_s[k]);
          }
        }
        if (at_rest(w)) continue;
        initial_.push_back({w.nu[0], w.nu[1], w.nu[2]});
        windows_.push_back(std::move(w));
      }
      start = end;
    }
  }
}

std::size_t HullFit::samples() const {
  std::size_t n = 0;
  for (const HullWindow& w : windows_) n += static_cast<std::size_t>(w.length());
  return n;
}

void HullFit::build(Problem& p, const std::array<bool, kHullFactors>* free) const {
  p.theta = theta_;
  p.initial = initial_;
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    auto* cost = new ceres::AutoDiffCostFunction<WindowResidual, ceres::DYNAMIC, kHullFactors, 3>(
        new WindowResidual{&windows_[w], &prior_, weight_, phi_}, 3 * windows_[w].length());
    p.problem.AddResidualBlock(cost, nullptr, p.theta.data(), p.initial[w].data());
  }
  // No hard bounds: Ceres would then need a projected line search with a Jacobian per trial
  // step, several times the cost. A soft one instead keeps a factor the data do not move from
  // wandering off to where the model breaks down: theta / ln(max_factor), one sigma at the
  // plausible limit, whose pull on a factor the data pin down (sigma ~ 0.01-0.05) is 1e-4 of
  // its sigma or less. An estimate beyond the limit is rejected after the fit.
  if (windows_.empty()) return;
  p.problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SoftBound, kHullFactors, kHullFactors>(
                                 new SoftBound{1.0 / log_bound_}),
                             nullptr, p.theta.data());
  if (free != nullptr) hold_fixed_factors(p.problem, p.theta.data(), *free);
}

SolveReport HullFit::solve(const std::array<bool, kHullFactors>& free, int max_iterations,
                           int threads) {
  if (windows_.empty()) return {};
  Problem p;
  build(p, &free);
  ceres::Solver::Options options;
  // The initial velocities are per window: the Schur complement eliminates them and leaves a
  // dense system of the factors alone.
  const bool factors_fixed = std::none_of(free.begin(), free.end(), [](bool f) { return f; });
  options.linear_solver_type = factors_fixed ? ceres::SPARSE_NORMAL_CHOLESKY : ceres::DENSE_SCHUR;
  options.max_num_iterations = max_iterations;
  options.num_threads = threads;
  options.function_tolerance = 1e-9;
  options.parameter_tolerance = 1e-8;
  const SolveReport report = solve_problem(options, p.problem);
  theta_ = p.theta;
  initial_ = p.initial;
  return report;
}

std::vector<std::vector<double>> HullFit::raw_residuals() const {
  std::vector<std::vector<double>> out;
  const HullCoefficients<double> h = scaled_hull(prior_, theta_.data());
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    const HullWindow& window = windows_[w];
    double nu[3] = {initial_[w][0], initial_[w][1], initial_[w][2]};
    std::vector<double> e(window.nu.size());
    for (int j = 0; j < window.length(); ++j) {
      const auto row = static_cast<std::size_t>(3 * j);
      for (std::size_t c = 0; c < 3; ++c) e[row + c] = nu[c] - window.nu[row + c];
      if (j + 1 < window.length()) {
        hull_rk4_step(h, nu, &window.tau[row], window.dt[static_cast<std::size_t>(j)]);
      }
    }
    out.push_back(std::move(e));
  }
  return out;
}

Eigen::Vector3d HullFit::rms() const {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double rows = 0.0;
  for (const std::vector<double>& e : raw_residuals()) {
    for (std::size_t i = 0; i < e.size(); ++i) sum(static_cast<Eigen::Index>(i % 3)) += e[i] * e[i];
    rows += static_cast<double>(e.size() / 3);
  }
  return rows > 0.0 ? Eigen::Vector3d((sum / rows).cwiseSqrt()) : Eigen::Vector3d::Zero();
}

void HullFit::reweight() {
  const std::vector<std::vector<double>> residuals = raw_residuals();
  std::array<double, 3> lagged{}, square{};
  for (const std::vector<double>& e : residuals) {
    for (std::size_t i = 0; i < e.size(); ++i) {
      square[i % 3] += e[i] * e[i];
      if (i + 3 < e.size()) lagged[i % 3] += e[i] * e[i + 3];
    }
  }
  for (std::size_t c = 0; c < 3; ++c) {
    phi_[c] = square[c] > 0.0 ? std::clamp(lagged[c] / square[c], 0.0, 0.999) : 0.0;
  }
  std::array<double, 3> innovation{};
  double rows = 0.0;
  for (const std::vector<double>& e : residuals) {
    for (std::size_t i = 3; i < e.size(); ++i) {
      const double x = e[i] - phi_[i % 3] * e[i - 3];
      innovation[i % 3] += x * x;
    }
    rows += static_cast<double>(e.size() / 3 - 1);
  }
  for (std::size_t c = 0; c < 3; ++c) {
    if (rows > 0.0 && innovation[c] > 0.0) weight_[c] = 1.0 / std::sqrt(innovation[c] / rows);
  }
}

double HullFit::autocorrelation() const {
  double lagged = 0.0, square = 0.0;
  for (const std::vector<double>& e : raw_residuals()) {
    for (std::size_t i = 3; i < e.size(); ++i) {
      const double x = weight_[i % 3] * (e[i] - phi_[i % 3] * e[i - 3]);
      square += x * x;
      if (i >= 6) lagged += x * weight_[i % 3] * (e[i - 3] - phi_[i % 3] * e[i - 6]);
    }
  }
  return square > 0.0 ? lagged / square : 0.0;
}

Eigen::MatrixXd HullFit::information() const {
  Eigen::MatrixXd info = Eigen::MatrixXd::Zero(kHullFactors, kHullFactors);
  if (windows_.empty()) return info;
  Problem p;
  build(p, nullptr);
  ceres::Problem::EvaluateOptions eo;
  eo.parameter_blocks.push_back(p.theta.data());
  for (auto& s : p.initial) eo.parameter_blocks.push_back(s.data());
  ceres::CRSMatrix jacobian;
  p.problem.Evaluate(eo, nullptr, nullptr, nullptr, &jacobian);
  // Per window: [A B] with A the factors' columns and B its initial velocity's; eliminating
  // the velocity leaves A'A - A'B (B'B)^-1 B'A.
  int row = 0;
  for (std::size_t w = 0; w < windows_.size(); ++w) {
    Eigen::Matrix<double, kHullFactors, kHullFactors> ata =
        Eigen::Matrix<double, kHullFactors, kHullFactors>::Zero();
    Eigen::Matrix<double, kHullFactors, 3> atb = Eigen::Matrix<double, kHullFactors, 3>::Zero();
    Eigen::Matrix3d btb = Eigen::Matrix3d::Zero();
    const int state_column = kHullFactors + 3 * static_cast<int>(w);
    for (int k = 0; k < 3 * windows_[w].length(); ++k, ++row) {
      Eigen::Matrix<double, kHullFactors, 1> a = Eigen::Matrix<double, kHullFactors, 1>::Zero();
      Eigen::Vector3d b = Eigen::Vector3d::Zero();
      for (int idx = jacobian.rows[static_cast<std::size_t>(row)];
           idx < jacobian.rows[static_cast<std::size_t>(row) + 1]; ++idx) {
        const int col = jacobian.cols[static_cast<std::size_t>(idx)];
        const double value = jacobian.values[static_cast<std::size_t>(idx)];
        if (col < kHullFactors) {
          a(col) = value;
        } else if (col >= state_column && col < state_column + 3) {
          b(col - state_column) = value;
        }
      }
      ata += a * a.transpose();
      atb += a * b.transpose();
      btb += b * b.transpose();
    }
    info += ata - atb * btb.ldlt().solve(atb.transpose());
  }
  return 0.5 * (info + info.transpose());
}

bool HullFit::covariance(const std::array<bool, kHullFactors>& free, Eigen::MatrixXd* out) const {
  *out = Eigen::MatrixXd::Zero(kHullFactors, kHullFactors);
  if (windows_.empty() || std::none_of(free.begin(), free.end(), [](bool f) { return f; })) {
    return true;
  }
  Problem p;
  build(p, &free);
  return factor_covariance<kHullFactors>(p.problem, p.theta.data(), out);
}

HullModel HullFit::model() const {
  // scaled_hull leaves the coefficients that are not fitted (mass, x_g, I_z, Y_rdot, N_vdot) at
  // the prior's values.
  return scaled_hull(prior_, theta_.data()).to_model();
}

bool HullFit::at_bound(int factor) const {
  return !(std::abs(theta_[static_cast<std::size_t>(factor)]) < log_bound_);
}

}  // namespace waverley::energy::identification
