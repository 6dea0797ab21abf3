#include "waverley/flight_model/navigation_error.hpp"

#include "route_follower.hpp"

#include "waverley/agent/navigator.hpp"
#include "waverley/agent/pilot.hpp"
#include "waverley/energy_model/dynamics.hpp"
#include "waverley/protocol/mission_io.hpp"
#include "waverley/simulation/plant.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace waverley::flight {
namespace {

constexpr int kChannels = NavigationErrorModel::kChannels;

// The calibration course (local metres from the launch point, which faces the first stop): two
// straight transits, a right-angle turn, a hold and a U-turn home, so that the filter's error is
// seen in cruise, turning and station keeping as the plans fly them.
std::vector<RouteStop> calibration_course() {
  return {{{30.0, 0.0}, 0.0},
          {{30.0, 25.0}, 40.0},
          {{5.0, 25.0}, 0.0},
          {{30.0, 12.0}, 0.0},
          {{0.0, 0.0}, 0.0}};
}

// One flight of the course: appends the filter's error at every tick once it has settled to
// `record`, and the error before that (its initial uncertainty, which a mission pays once, on
// its first leg) to `startup`.
void record_course(const protocol::Vessel& vessel, std::uint64_t seed,
                   std::vector<NavigationErrorModel::Sample>* record,
                   std::vector<NavigationErrorModel::Sample>* startup) {
  simulation::PlantOptions plant_options;
  plant_options.seed = seed;
  plant_options.draw_true_model = false;
  plant_options.battery.draw_capacity = false;
  simulation::SimulatedPlant plant(vessel, plant_options);
  agent::Navigator navigator;
  agent::Pilot pilot(vessel);
  const std::vector<RouteStop> course = calibration_course();
  const double dt = 1.0 / vessel.control.rate_hz;
  constexpr double kSettle_s = 5.0;
  std::optional<detail::RouteFollower> follower;
  double started_s = -1.0;
  for (std::int64_t tick = 0; tick < static_cast<std::int64_t>(600.0 / dt); ++tick) {
    const double t = static_cast<double>(tick) * dt;
    navigator.update(plant.read(t), t);
    agent::ThrustCommand command = pilot.idle();
    if (navigator.initialized()) {
      const Eigen::Vector3d eta = navigator.eta(), nu = navigator.nu();
      if (!follower) {
        follower.emplace(pilot, course, eta.head<2>());
        started_s = t;
      }
      const Eigen::Vector3d de = eta - plant.eta(), dn = nu - plant.nu();
      (t - started_s >= kSettle_s ? record : startup)
          ->push_back({de.x(), de.y(), energy::wrap_angle(de.z()), dn.x(), dn.y(), dn.z()});
      command = follower->tick(t, eta, nu, dt).command;
      if (follower->finished()) break;
    }
    agent::ActuatorCommand out;
    out.mode = command.mode;
    out.duty.assign(command.duty.data(), command.duty.data() + command.duty.size());
    plant.write(out);
  }
}

// A uniform index in [0, n), n > 0.
std::size_t draw_index(energy::Rng& rng, std::size_t n) {
  return static_cast<std::size_t>(rng.uniform() * static_cast<double>(n)) % n;
}

// Each channel's standard deviation and correlation time: the lag-1 autocorrelation of a
// Gauss-Markov process sampled at dt is exp(-dt / tau).
void fit_gauss_markov(NavigationErrorModel* model) {
  const std::vector<NavigationErrorModel::Sample>& e = model->record;
  const auto n = static_cast<double>(e.size());
  for (std::size_t k = 0; k < static_cast<std::size_t>(kChannels); ++k) {
    double mean = 0.0;
    for (const auto& x : e) mean += x[k];
    mean /= n;
    double var = 0.0, lag = 0.0;
    for (std::size_t i = 0; i < e.size(); ++i) {
      const double a = e[i][k] - mean;
      var += a * a;
      if (i > 0) lag += a * (e[i - 1][k] - mean);
    }
    if (!(var > 0.0)) continue;
    const double rho = std::clamp(lag / var, 1e-6, 1.0 - 1e-9);
    model->std[k] = std::sqrt(var / n);
    model->time_constant_s[k] = -model->step_s / std::log(rho);
  }
}

}  // namespace

bool NavigationErrorModel::empty() const {
  return std::all_of(std.begin(), std.end(), [](double s) { return !(s > 0.0); });
}

NavigationErrorModel measure_navigation_error(const protocol::Vessel& vessel, std::uint64_t seed,
                                              int courses) {
  NavigationErrorModel model;
  model.step_s = 1.0 / vessel.control.rate_hz;
  for (int c = 0; c < courses; ++c) {
    model.startups.emplace_back();
    record_course(vessel, seed + static_cast<std::uint64_t>(c), &model.record,
                  &model.startups.back());
  }
  model.measured_s = static_cast<double>(model.record.size()) * model.step_s;
  if (model.record.size() < 100) {
    model.record.clear();
    model.startups.clear();
    return model;
  }
  fit_gauss_markov(&model);
  return model;
}

const NavigationErrorModel& navigation_error_for(const protocol::Vessel& vessel) {
  static std::mutex mutex;
  static std::map<std::string, NavigationErrorModel> models;
  const std::string key = protocol::to_json(vessel).dump();
  std::lock_guard<std::mutex> lock(mutex);
  auto it = models.find(key);
  if (it == models.end()) it = models.emplace(key, measure_navigation_error(vessel)).first;
  return it->second;
}

NavigationError::NavigationError(const NavigationErrorModel& model, double step_s,
                                 std::uint64_t seed, std::uint64_t stream, bool from_start)
    : rng_(seed, stream) {
  if (!model.record.empty() && std::abs(step_s - model.step_s) <= 1e-9 * step_s) {
    record_ = &model.record;
    at_ = draw_index(rng_, record_->size());
    value_ = (*record_)[at_];
    active_ = true;
    if (from_start && !model.startups.empty()) {
      const auto& startup = model.startups[draw_index(rng_, model.startups.size())];
      if (!startup.empty()) startup_ = &startup;
    }
    return;
  }
  for (std::size_t k = 0; k < value_.size(); ++k) {
    const double tau = model.time_constant_s[k], sigma = model.std[k];
    if (!(sigma > 0.0 && tau > 0.0)) continue;
    active_ = true;
    decay_[k] = std::exp(-step_s / tau);
    noise_[k] = sigma * std::sqrt(1.0 - decay_[k] * decay_[k]);
    value_[k] = sigma * rng_.normal();  // stationary start
  }
}

const NavigationErrorModel::Sample& NavigationError::step() {
  if (!active_) return value_;
  if (startup_ != nullptr && startup_next_ < startup_->size()) {
    value_ = (*startup_)[startup_next_++];
    return value_;
  }
  if (record_ != nullptr) {
    at_ = (at_ + 1) % record_->size();
    value_ = (*record_)[at_];
    return value_;
  }
  for (std::size_t k = 0; k < value_.size(); ++k) {
    if (noise_[k] > 0.0) value_[k] = value_[k] * decay_[k] + noise_[k] * rng_.normal();
  }
  return value_;
}

}  // namespace waverley::flight
