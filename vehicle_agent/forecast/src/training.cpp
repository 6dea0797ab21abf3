#include "waverley/forecast/training.hpp"

#include "waverley/core/random.hpp"
#include "waverley/core/threads.hpp"
#include "waverley/forecast/window_gradient.hpp"
#include "waverley/protocol/invalid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace waverley::forecast {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void check_sequences(const Network& network, const std::vector<Sequence>& sequences,
                     const char* name) {
  for (std::size_t k = 0; k < sequences.size(); ++k) {
    const Sequence& s = sequences[k];
    if (s.inputs.rows() != network.shape().inputs || s.targets.rows() != network.shape().outputs ||
        s.targets.cols() != s.inputs.cols()) {
      throw std::invalid_argument(std::string(name) + " sequence " + std::to_string(k) +
                                  ": its inputs and targets do not fit the network's shape");
    }
  }
}

Window window_of(const Sequence& s, Eigen::Index first, Eigen::Index steps, int feed_in) {
  Window w;
  w.inputs = s.inputs.middleCols(first, steps);
  w.targets = s.targets.middleCols(first, steps);
  w.step_weights = Eigen::VectorXd::Ones(steps);
  w.step_weights.head(std::min<Eigen::Index>(feed_in, steps)).setZero();
  return w;
}

// Windows of window_steps, each starting feed_in steps before the previous one ended; a last,
// shorter remainder is shifted back to end at the sequence's end.
std::vector<Window> cut_windows(const std::vector<Sequence>& sequences, const TrainOptions& o) {
  std::vector<Window> windows;
  const Eigen::Index length = o.window_steps;
  const Eigen::Index stride = o.window_steps - o.feed_in_steps;
  for (const Sequence& s : sequences) {
    if (s.steps() < length) continue;
    Eigen::Index first = 0;
    for (; first + length <= s.steps(); first += stride) {
      windows.push_back(window_of(s, first, length, o.feed_in_steps));
    }
    if (first + o.feed_in_steps < s.steps()) {
      windows.push_back(window_of(s, s.steps() - length, length, o.feed_in_steps));
    }
  }
  return windows;
}

Eigen::MatrixXd dropout_masks(const NetworkShape& shape, Eigen::Index steps, double p,
                              core::Rng& rng) {
  Eigen::MatrixXd masks(shape.dense, steps);
  const double kept = 1.0 / (1.0 - p);
  for (Eigen::Index t = 0; t < steps; ++t) {
    for (Eigen::Index i = 0; i < shape.dense; ++i) {
      masks(i, t) = rng.uniform_closed_open() < p ? 0.0 : kept;
    }
  }
  return masks;
}

}  // namespace

bool TrainOptions::IsValid(std::string* error) const {
  if (epochs < 1) return invalid(error, "epochs must be >= 1");
  if (window_steps < 2) return invalid(error, "window_steps must be >= 2");
  if (feed_in_steps < 0 || feed_in_steps >= window_steps) {
    return invalid(error, "feed_in_steps must be in [0, window_steps)");
  }
  if (batch_windows < 1) return invalid(error, "batch_windows must be >= 1");
  if (!(dropout >= 0.0 && dropout < 1.0)) return invalid(error, "dropout must be in [0, 1)");
  std::string why;
  if (!adam.IsValid(&why)) return invalid(error, "adam: " + why);
  if (!(gradient_clip > 0.0)) return invalid(error, "gradient_clip must be > 0");
  if (patience < 0) return invalid(error, "patience must be >= 0");
  if (threads < 0) return invalid(error, "threads must be >= 0");
  return true;
}

double sequence_loss(const Network& network, const std::vector<Sequence>& sequences,
                     int feed_in_steps) {
  check_sequences(network, sequences, "evaluation");
  double loss = 0.0, weight = 0.0;
  for (const Sequence& s : sequences) {
    const Window w = window_of(s, 0, s.steps(), feed_in_steps);
    loss += window_loss(network, w);
    weight += w.step_weights.sum();
  }
  return weight > 0.0 ? loss / (weight * network.shape().outputs) : kNaN;
}

TrainResult train_network(Network& network, const std::vector<Sequence>& training,
                          const std::vector<Sequence>& validation, const TrainOptions& options,
                          const TrainProgress& progress) {
  std::string error;
  if (!options.IsValid(&error)) throw std::invalid_argument("train options: " + error);
  check_sequences(network, training, "training");
  check_sequences(network, validation, "validation");
  const std::vector<Window> windows = cut_windows(training, options);
  if (windows.empty()) {
    throw std::invalid_argument("training: no sequence is as long as one window (" +
                                std::to_string(options.window_steps) + " steps)");
  }
  const NetworkShape& shape = network.shape();
  const Eigen::Index size = network.layout().size;
  const int threads = std::min(core::resolve_threads(options.threads), options.batch_windows);
  const double outputs = shape.outputs;

  TrainResult result;
  const bool validating = !validation.empty();
  Eigen::VectorXd best = network.parameters();
  result.best_validation_loss =
      validating ? sequence_loss(network, validation, options.feed_in_steps) : kNaN;
  double best_loss = validating ? result.best_validation_loss : kNaN;

  Adam adam(size, options.adam);
  core::Rng order_rng(options.seed);
  std::vector<std::size_t> order(windows.size());
  // One gradient per window of a batch, summed in window order: the same sum on any thread count.
  std::vector<Eigen::VectorXd> gradients(options.batch_windows, Eigen::VectorXd(size));
  std::vector<double> losses(options.batch_windows);
  std::vector<double> weights(options.batch_windows);
  Eigen::VectorXd gradient(size);
  int stale_epochs = 0;
  std::uint64_t batch_number = 0;

  for (int epoch = 1; epoch <= options.epochs; ++epoch) {
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    for (std::size_t k = order.size(); k > 1; --k) {  // Fisher-Yates
      std::swap(order[k - 1], order[order_rng.below(static_cast<int>(k))]);
    }
    double epoch_loss = 0.0, epoch_weight = 0.0;
    bool finite = true;
    for (std::size_t first = 0; first < order.size(); first += options.batch_windows) {
      const int count =
          static_cast<int>(std::min<std::size_t>(options.batch_windows, order.size() - first));
      const std::uint64_t batch = batch_number++;
      const auto work = [&](int worker) {
        for (int b = worker; b < count; b += threads) {
          const Window& w = windows[order[first + b]];
          core::Rng mask_rng(options.seed, batch * options.batch_windows + b + 1);
          gradients[b].setZero();
          if (options.dropout > 0.0) {
            const Eigen::MatrixXd masks =
                dropout_masks(shape, w.inputs.cols(), options.dropout, mask_rng);
            losses[b] = window_loss(network, w, &masks, &gradients[b]);
          } else {
            losses[b] = window_loss(network, w, nullptr, &gradients[b]);
          }
          weights[b] = w.step_weights.sum();
        }
      };
      std::vector<std::thread> pool;
      for (int worker = 1; worker < std::min(threads, count); ++worker) {
        pool.emplace_back(work, worker);
      }
      work(0);
      for (std::thread& t : pool) t.join();

      gradient.setZero();
      double batch_weight = 0.0;
      for (int b = 0; b < count; ++b) {
        gradient += gradients[b];
        epoch_loss += losses[b];
        batch_weight += weights[b];
      }
      epoch_weight += batch_weight;
      gradient /= batch_weight * outputs;
      const double norm = gradient.norm();
      if (!std::isfinite(norm)) {
        finite = false;
        break;
      }
      if (norm > options.gradient_clip) gradient *= options.gradient_clip / norm;
      adam.step(network.parameters(), gradient);
    }

    EpochRecord record;
    record.epoch = epoch;
    record.train_loss = finite ? epoch_loss / (epoch_weight * outputs) : kNaN;
    record.validation_loss =
        validating && finite ? sequence_loss(network, validation, options.feed_in_steps) : kNaN;
    result.epochs.push_back(record);
    if (progress) progress(record, options.epochs);
    if (!finite || !std::isfinite(record.train_loss)) {
      result.status = TrainStatus::kDiverged;
      break;
    }
    if (!validating) {
      best = network.parameters();
      result.best_epoch = epoch;
      continue;
    }
    if (std::isfinite(record.validation_loss) && record.validation_loss < best_loss) {
      best_loss = record.validation_loss;
      best = network.parameters();
      result.best_epoch = epoch;
      stale_epochs = 0;
    } else if (options.patience > 0 && ++stale_epochs >= options.patience) {
      result.status = TrainStatus::kEarlyStopped;
      break;
    }
  }
  network.parameters() = best;
  result.best_validation_loss = validating ? best_loss : kNaN;
  return result;
}

}  // namespace waverley::forecast
