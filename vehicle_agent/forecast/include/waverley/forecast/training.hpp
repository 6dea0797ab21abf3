// Training the network: truncated back-propagation through time over windows cut from the
// sequences, mini-batches of windows, Adam, gradient clipping, dropout on the dense layer, and
// early stopping on a validation set that the caller splits by mission (never by sample, which
// would leak a mission's neighbouring steps into both sets).
#pragma once

#include "waverley/core/enum_names.hpp"
#include "waverley/forecast/adam.hpp"
#include "waverley/forecast/network.hpp"
#include "waverley/forecast/sequence.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace waverley::forecast {

struct TrainOptions {
  int epochs = 60;         // passes over the training windows, >= 1
  int window_steps = 100;  // steps back-propagated through, >= 2
  // The first steps of each window only bring the state up (weight 0), as the paper's feed-in
  // ("charge") of ground truth before a forecast; in [0, window_steps). Windows overlap by this
  // much, so that every step is learnt from.
  int feed_in_steps = 20;
  int batch_windows = 16;  // windows per Adam step, >= 1
  double dropout = 0.5;    // of the dense layer while training, [0, 1): the paper's 50 %
  AdamOptions adam;
  double gradient_clip = 5.0;  // the batch gradient's norm is clipped to this, > 0
  // Epochs without a lower validation loss before stopping; 0 never stops early.
  int patience = 10;
  std::uint64_t seed = 1;  // window order and dropout masks
  int threads = 0;         // windows of a batch in parallel; 0: the hardware's

  bool IsValid(std::string* error) const;
};

enum class TrainStatus {
  kCompleted,     // ran every epoch
  kEarlyStopped,  // the validation loss stopped falling for `patience` epochs
  kDiverged,      // a loss or gradient went non-finite; the best parameters so far are kept
};
inline constexpr core::EnumName<TrainStatus> kTrainStatusNames[] = {
    {TrainStatus::kCompleted, "completed"},
    {TrainStatus::kEarlyStopped, "early_stopped"},
    {TrainStatus::kDiverged, "diverged"}};
constexpr const auto& enum_names(TrainStatus) { return kTrainStatusNames; }
inline std::string_view to_string(TrainStatus s) { return core::name_of(s); }

// Losses are mean squared errors per output value, in the network's (normalised) units.
struct EpochRecord {
  int epoch = 0;  // 1-based
  double train_loss = 0.0;
  double validation_loss = 0.0;  // NaN without validation sequences
};

struct TrainResult {
  TrainStatus status = TrainStatus::kCompleted;
  int best_epoch = 0;  // whose parameters the network holds (0: the initial ones)
  double best_validation_loss = 0.0;
  std::vector<EpochRecord> epochs;
};

using TrainProgress = std::function<void(const EpochRecord&, int epochs)>;

// Trains `network` from its current parameters (initialise() it first) on sequences already
// normalised. It ends holding the parameters of the epoch with the lowest validation loss, or
// the last epoch's without validation sequences. The result depends on the seed, not on the
// thread count. Throws std::invalid_argument on invalid options or sequences that do not fit
// the network's shape, or when no sequence is as long as a window.
TrainResult train_network(Network& network, const std::vector<Sequence>& training,
                          const std::vector<Sequence>& validation, const TrainOptions& options,
                          const TrainProgress& progress = {});

// The mean squared error per output of the network run over each whole sequence from a zero
// state, the first `feed_in_steps` of each not counted.
double sequence_loss(const Network& network, const std::vector<Sequence>& sequences,
                     int feed_in_steps);

}  // namespace waverley::forecast
