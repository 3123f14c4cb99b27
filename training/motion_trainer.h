// Trains MotionNet (method.md, "MotionNet network" and "Training") with
// libtorch: a conditional VAE whose decoder is exactly the engine's
// (core/model/motion_net.h), plus a training-only posterior encoder.
//
//   (mu, logvar) = encoder([X_n, Y_n], I_n)   state branch [X, Y] -> 512 -> 256 -> 256,
//                                             interaction branch 2048 -> 256 -> 256 -> 256,
//                                             concatenated -> mu, logvar (ELU everywhere)
//   z            = mu + e^(logvar / 2) eps
//   Y_n'         = decoder(X_n, I_n, z)       the engine's MotionNet, experts stacked
//   loss         = mean over the batch of sum((Y_n' - Y_n)^2) + kl_weight * mean over
//                  the batch of sum over latent of KL(q || N(0, I))
// normalised with the dataset's training statistics (MotionDatasetReader::
// stats()), which the exported file carries.
//
// Rollouts (method.md): an epoch cuts every training sequence into windows of
// `rollout_length` consecutive frames (from an offset drawn per epoch and
// sequence; a sequence's last, shorter window is kept) and shuffles them. A
// batch is `batch_size` windows stepped together: step t evaluates every
// window's frame t and takes one Adam step; no gradient flows from step t to
// step t+1. Scheduled sampling: at each step each window feeds its own
// prediction back as the next input with probability p(epoch) (0 up to
// `sampling_start_epoch`, rising linearly to 1 at `sampling_full_epoch`),
// re-expressed by training/rollout_feedback.h (core/model's
// ReexpressPrediction, goal block from the truth); otherwise it takes the
// clip's next X and I. The target is always the dataset's Y_t: the clip's own
// continuation seen from the current root.
// Learning rate: linear from `learning_rate` at epoch 1 to
// `learning_rate * final_learning_rate_share` at the last epoch.
//
// The test split is scored after every epoch teacher-forced (inputs from the
// clip), z = mu: the same loss per frame, and the joint position error of
// the pose block in cm.
//
// Determinism: the same config, seed, thread count and dataset give the
// same weights on one machine. Parameters are initialised after
// torch::manual_seed(seed); each epoch's windows, offsets and sampling draws
// come from SeededRandom and its noise from torch's generator, both seeded
// from (seed, epoch). A checkpoint is taken between epochs, so resuming
// reproduces the uninterrupted run.
//
// Ownership and threads: a MotionTrainer belongs to one thread; Create sets
// torch's intra-op threads to `threads` and OpenBLAS's to 1, process-wide.
// Memory: the training split in memory (13.4 KB per frame: 2.4 GB for the
// full dataset's 183K training frames) plus the test split.
// Errors: InvalidArgument naming the config field; FailedPrecondition for a
// dataset without training frames or a checkpoint made with another config;
// NotFound / Internal / DataLoss for files.
#ifndef SAMP_TRAINING_MOTION_TRAINER_H_
#define SAMP_TRAINING_MOTION_TRAINER_H_

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/model/dataset.h"
#include "core/model/motion_net.h"
#include "core/nn/layers.h"

namespace samp::training {

struct MotionTrainerConfig {
  // The exported decoder's sizes; state and interaction sizes must be the
  // layout's. The default is the authors' full size.
  model::MotionNetArchitecture architecture;
  // The training-only posterior encoder's branches (ELU after every layer);
  // the mu and log-variance heads (latent_size each) follow their
  // concatenation. [Limit: 1..16 layers, each 1..16384]
  std::vector<int> encoder_state_hidden = {512, 256, 256};
  std::vector<int> encoder_interaction_hidden = {256, 256, 256};
  int epochs = 100;                         // [Limit: 1..100000]
  int batch_size = 32;                      // [Limit: 1..65536] windows per batch
  int rollout_length = 60;                  // [Limit: 1..10000] L, frames per window
  double learning_rate = 5e-5;              // [Limit: (0, 1]] Adam's, at epoch 1
  double final_learning_rate_share = 0.02;  // [Limit: (0, 1]] of it at the last epoch
  double kl_weight = 0.1;                   // [Limit: [0, 1000]] beta1
  int sampling_start_epoch = 30;            // [Limit: 0..100000] C1: truth only up to it
  int sampling_full_epoch = 60;             // [Limit: C1..100000] C2: predictions only from it
  // Windows per epoch, drawn from the shuffled windows (0: all). For short
  // runs and tests. [Limit: >= 0]
  int max_windows_per_epoch = 0;
  // Test frames scored per epoch, evenly spaced over the test split (0:
  // all). [Limit: >= 0]
  int max_test_frames = 0;
  int threads = 1;  // [Limit: 1..64] torch's intra-op threads
  uint64_t seed = 1;
  int progress_every = 20;  // [Limit: >= 1] optimiser steps between progress updates

  // Errors: InvalidArgument naming the field, e.g. "MotionTrainerConfig.epochs".
  absl::Status Validate() const;
  // Probability of feeding a prediction back during `epoch` (1-based).
  double SamplingProbability(int epoch) const;
  double LearningRate(int epoch) const;
};

// One epoch's figures (normalised units unless named otherwise); training
// means are over the epoch's optimiser steps weighted by the frames in them.
struct MotionEpochLosses {
  int epoch = 0;             // 1-based
  double train_recon = 0;    // sum over the 647 features of the squared error, per frame
  double train_kl = 0;       // KL summed over latent, per frame
  double test_recon = 0;     // the same on the test split, teacher-forced, z = mu
  double test_joint_cm = 0;  // mean joint position error of the test frames' pose block
  double sampling_probability = 0;
  double learning_rate = 0;
  double seconds = 0;  // wall time of the epoch
};

class MotionTrainer {
 public:
  // Loads both splits into memory. Errors: those of Validate and of the
  // reader; FailedPrecondition when the dataset has no training frame.
  static absl::StatusOr<std::unique_ptr<MotionTrainer>> Create(
      const MotionTrainerConfig& config, const model::MotionDatasetReader& dataset);
  ~MotionTrainer();
  MotionTrainer(const MotionTrainer&) = delete;
  MotionTrainer& operator=(const MotionTrainer&) = delete;

  const MotionTrainerConfig& config() const;
  int epochs_done() const;
  const std::vector<MotionEpochLosses>& history() const;

  // One epoch of rollouts, then the test split. `progress` (may be null)
  // gets a "\r"-updated line (steps done, running losses, frames/s, time
  // left) and a final newline. FailedPrecondition once all epochs are done.
  absl::StatusOr<MotionEpochLosses> TrainEpoch(std::ostream* progress);

  // As GoalTrainer's: torch::save archive written as .partial and renamed;
  // LoadCheckpoint refuses one made with another config (FailedPrecondition).
  absl::Status SaveCheckpoint(const std::string& path) const;
  absl::Status LoadCheckpoint(const std::string& path);

  // The engine's network from the trained decoder (MotionNet::Create
  // validates it).
  absl::StatusOr<std::unique_ptr<const model::MotionNet>> Export() const;

  // libtorch's decoder on raw inputs (column-major, one column per
  // character, as MotionNet::Evaluate), for parity checks.
  absl::StatusOr<nn::Matrix> TorchEvaluate(const nn::Matrix& x_raw, const nn::Matrix& i_raw,
                                           const nn::Matrix& z) const;
  std::vector<float> Parameters() const;  // flattened, registration order (tests)

 private:
  struct State;
  explicit MotionTrainer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// `samp-train motionnet`: trains config.epochs epochs on `dataset_path`,
// writing into `out_dir` (created if missing): checkpoint.pt and losses.csv
// after every epoch, motionnet.safetensors at the end. With `resume`,
// continues from out_dir/checkpoint.pt (NotFound without one).
struct MotionTrainingResult {
  std::vector<MotionEpochLosses> history;
  std::string weights_path;
  double seconds = 0;  // this call's wall time
};
absl::StatusOr<MotionTrainingResult> TrainMotionNet(const MotionTrainerConfig& config,
                                                    const std::string& dataset_path,
                                                    const std::string& out_dir, bool resume,
                                                    std::ostream* progress);

}  // namespace samp::training

#endif  // SAMP_TRAINING_MOTION_TRAINER_H_
