// Trains GoalNet (method.md, "GoalNet") with libtorch: a conditional VAE on
// an object's interaction grid whose condition encoder and decoder are
// exactly the engine's (core/model/goal_net.h), plus a training-only
// posterior encoder.
//
//   cond          = condition_encoder(I_n)                 2048 -> 512 -> 512 -> 64
//   (mu, logvar)  = encoder([goal_n, cond])                [6, 64] -> 32 -> 16 -> 8 -> 3, 3
//   goal_n'       = decoder([z, cond]), z = mu + e^(logvar / 2) eps
//   loss          = mean((goal_n' - goal_n)^2) + kl_weight * mean(KL(q || N(0, I)))
// with I_n and goal_n normalised by the dataset's training statistics
// (GoalDatasetReader::stats(): mean and deviation over the training split,
// deviations below kMinStddev stored as 1), which the exported file carries
// as its normalisation. Adam; one optimiser step per batch.
//
// Determinism: the same config, seed and dataset give the same weights bit
// for bit on one machine: parameters are initialised after
// torch::manual_seed(seed), each epoch's shuffle comes from SeededRandom and
// its reparameterisation noise from torch's generator, both seeded from
// (seed, epoch), and torch and OpenBLAS run on one thread. A checkpoint is
// taken between epochs, so resuming reproduces the uninterrupted run.
//
// The test split's reconstruction error decodes z = mu (the posterior mean)
// and is reported in normalised units, like the training losses.
//
// Ownership and threads: a GoalTrainer belongs to one thread; Create sets
// torch's and OpenBLAS's thread counts process-wide to 1.
// Errors: InvalidArgument naming the config field; FailedPrecondition for a
// dataset without training samples or a checkpoint made with another config;
// NotFound / Internal / DataLoss for files.
#ifndef SAMP_TRAINING_GOAL_TRAINER_H_
#define SAMP_TRAINING_GOAL_TRAINER_H_

#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/model/dataset.h"
#include "core/model/goal_net.h"
#include "core/nn/layers.h"

namespace samp::training {

struct GoalTrainerConfig {
  // The exported network's sizes (condition encoder, latent, decoder,
  // activation); the interaction and goal sizes must be the layout's.
  model::GoalNetArchitecture architecture;
  // Hidden layers of the training-only posterior encoder; the mu and
  // log-variance heads (latent_size each) follow. [Limit: 0..16 layers, each 1..16384]
  std::vector<int> encoder_hidden = {32, 16, 8};
  int epochs = 100;             // [Limit: 1..100000]
  int batch_size = 32;          // [Limit: 1..65536]
  double learning_rate = 1e-3;  // [Limit: (0, 1]] Adam's
  double kl_weight = 0.1;       // [Limit: [0, 1000]] beta2
  uint64_t seed = 1;
  // Batches between two progress lines (the running losses). [Limit: >= 1]
  int progress_every = 20;

  // Errors: InvalidArgument naming the field, e.g. "GoalTrainerConfig.epochs".
  absl::Status Validate() const;
};

// One epoch's figures, in normalised units; means over the epoch's batches
// weighted by their sizes.
struct GoalEpochLosses {
  int epoch = 0;           // 1-based
  double train_recon = 0;  // MSE of the decoded goal, z from the posterior
  double train_kl = 0;     // KL divergence, mean over batch and latent
  double test_recon = 0;   // MSE on the test split, z = mu; 0 without test samples
  // The same decoded test goals denormalised: mean position error (m) and
  // mean angle (degrees) between the predicted and true forwards.
  double test_position_m = 0;
  double test_angle_deg = 0;
  double seconds = 0;  // wall time of the epoch
};

// The test split decoded with z = mu (zeros without test samples).
struct GoalTestErrors {
  double recon = 0;  // normalised MSE
  double position_m = 0;
  double angle_deg = 0;
};

class GoalTrainer {
 public:
  // Loads both splits into memory. Errors: those of Validate and of the
  // reader; FailedPrecondition when the dataset has no training sample.
  static absl::StatusOr<std::unique_ptr<GoalTrainer>> Create(
      const GoalTrainerConfig& config, const model::GoalDatasetReader& dataset);
  ~GoalTrainer();
  GoalTrainer(const GoalTrainer&) = delete;
  GoalTrainer& operator=(const GoalTrainer&) = delete;

  const GoalTrainerConfig& config() const;
  int epochs_done() const;
  // Every finished epoch's losses, in order (restored by LoadCheckpoint).
  const std::vector<GoalEpochLosses>& history() const;

  // Trains one epoch over the training split and evaluates the test split.
  // `progress` (may be null) gets a "\r"-updated line with the running
  // losses and a final newline. FailedPrecondition once config().epochs are done.
  absl::StatusOr<GoalEpochLosses> TrainEpoch(std::ostream* progress);
  // The test split's errors as TrainEpoch reports them.
  GoalTestErrors EvaluateTest();

  // torch::save of the module, the optimiser, the epoch count, the loss
  // history and the config; written to "<path>.partial", then renamed.
  absl::Status SaveCheckpoint(const std::string& path) const;
  // Restores a checkpoint written by a trainer with the same config (the
  // epoch count may differ). Errors: FailedPrecondition for another config.
  absl::Status LoadCheckpoint(const std::string& path);

  // The engine's network built from the trained tensors (GoalNet::Create
  // validates them).
  absl::StatusOr<std::unique_ptr<const model::GoalNet>> Export() const;

  // libtorch's decoder on raw inputs: one goal (denormalised) per column of
  // z (latent_size x count), for parity checks against GoalNet::Decode.
  absl::StatusOr<nn::Matrix> TorchDecode(const nn::Vector& grid, const nn::Matrix& z) const;
  // The module's parameters, flattened in registration order (tests).
  std::vector<float> Parameters() const;

 private:
  struct State;
  explicit GoalTrainer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

// The command's work (`samp-train goalnet`): trains `config.epochs` epochs
// on `dataset_path`, writing into `out_dir` (created if missing):
//   checkpoint.pt        after every epoch
//   losses.csv           epoch,train_recon,train_kl,test_recon,test_position_cm,
//                        test_angle_deg,seconds
//   goalnet.safetensors  the engine's weight file, after the last epoch
// With `resume`, continues from out_dir/checkpoint.pt (NotFound without one).
struct GoalTrainingResult {
  std::vector<GoalEpochLosses> history;
  std::string weights_path;
  double seconds = 0;  // this call's wall time
};
absl::StatusOr<GoalTrainingResult> TrainGoalNet(const GoalTrainerConfig& config,
                                                const std::string& dataset_path,
                                                const std::string& out_dir, bool resume,
                                                std::ostream* progress);

}  // namespace samp::training

#endif  // SAMP_TRAINING_GOAL_TRAINER_H_
