// GoalNet's run-time decoder (method.md, "GoalNet"): goals to sit or lie on
// an object, sampled from its interaction grid.
//
//   cond  = condition encoder(I_n)     dense layers, ReLU hidden, last linear
//   goal  = decoder([z, cond])         dense layers, ReLU hidden, last linear
// with I_n = (I - i_mean) / i_std and goal = goal_n * goal_std + goal_mean,
// z ~ N(0, sigma^2 I) (sigma 1 by default, latent.h), one z per goal. The
// grid is relative to the object centre (FeatureLayout::kInteraction), the
// goal is FeatureLayout::kGoalNetGoal: position (m) then forward, in the
// object-centre frame. The forward comes out as the network predicts it
// (close to, not exactly, unit length); callers normalise it.
//
// The condition encoder (almost all of the cost) runs once per call; the
// decoder runs for all goals of the call as one batch.
//
// Ownership and threads: immutable after Create/Load, shared by every
// thread; each thread passes its own GoalNetScratch.
// Errors: InvalidArgument naming the field, tensor or metadata key;
// FailedPrecondition for a weight file made for another feature layout.
#ifndef SAMP_CORE_MODEL_GOAL_NET_H_
#define SAMP_CORE_MODEL_GOAL_NET_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/base/seeded_random.h"
#include "core/model/feature_layout.h"
#include "core/model/latent.h"
#include "core/nn/layers.h"
#include "core/nn/safetensors.h"

namespace samp::model {

struct GoalNetLimits {
  static constexpr int kMaxFeatures = 65536;  // interaction, goal
  static constexpr int kMaxLayerSize = 16384;
  static constexpr int kMaxLatent = 4096;
  static constexpr int kMaxLayers = 16;  // per sub-network
  static constexpr int64_t kMaxParameters = int64_t{1} << 28;
  static constexpr int kMaxGoals = 4096;  // per SampleGoals / Decode
};

struct GoalNetArchitecture {
  int interaction_size = FeatureLayout::kInteractionSize;  // [Limit: 1..kMaxFeatures]
  // Output sizes of the condition encoder's layers; the last is the
  // condition's size. [Limit: 1..kMaxLayers layers, each 1..kMaxLayerSize]
  std::vector<int> condition_encoder = {512, 512, 64};
  int latent_size = 3;  // [Limit: 1..kMaxLatent]
  // Hidden layers of the decoder (a last layer to goal_size follows).
  // [Limit: 0..kMaxLayers layers, each 1..kMaxLayerSize]
  std::vector<int> decoder_hidden = {32, 16, 8};
  int goal_size = FeatureLayout::kGoalNetGoalSize;  // [Limit: 1..kMaxFeatures]
  // Hidden layers of both networks; both last layers are linear.
  nn::Activation activation = nn::Activation::kRelu;

  // Errors: InvalidArgument naming the field.
  absl::Status Validate() const;
  int64_t ParameterCount() const;
  int DecoderInputs() const { return latent_size + condition_encoder.back(); }
};

struct GoalNetWeights {
  std::vector<nn::Dense> condition_encoder;  // one per architecture.condition_encoder
  std::vector<nn::Dense> decoder;            // decoder_hidden.size() + 1
};

// Deviations below kMinStddev (0 included) become 1 (core/model/dataset.h).
struct GoalNetNormalization {
  nn::Vector i_mean, i_std;        // interaction_size each
  nn::Vector goal_mean, goal_std;  // goal_size each
};

// Caller-owned working memory; one per thread, reused across calls.
class GoalNetScratch {
 private:
  friend class GoalNet;
  nn::Matrix grid;                  // I_n, one column
  std::vector<nn::Matrix> encoder;  // condition encoder outputs
  nn::Matrix z;                     // SampleGoals' draws
  nn::Matrix decoder_input;         // [z; cond] per goal
  std::vector<nn::Matrix> decoder;  // decoder outputs
};

class GoalNet {
 public:
  // Validates the architecture, every layer's shape, finite values and the
  // statistics (deviations >= 0).
  static absl::StatusOr<std::unique_ptr<const GoalNet>> Create(
      const GoalNetArchitecture& architecture, GoalNetWeights weights,
      GoalNetNormalization normalization);
  // Glorot-uniform weights, biases U(+-0.1), random statistics, from
  // `seed` (network_tensors.h): for tests and benchmarks.
  static absl::StatusOr<std::unique_ptr<const GoalNet>> Random(
      const GoalNetArchitecture& architecture, uint64_t seed);

  // The weight file (docs/weights.md): format, feature layout, architecture,
  // every tensor's presence and shape, no tensor left over, finite values.
  // The interaction and goal sizes must be the layout's.
  static absl::StatusOr<std::unique_ptr<const GoalNet>> FromTensorFile(const nn::TensorFile& file);
  static absl::StatusOr<std::unique_ptr<const GoalNet>> Load(
      const std::string& path, const nn::TensorFileLimits& limits = {});
  // FailedPrecondition when the interaction or goal size is not the
  // feature layout's.
  absl::StatusOr<nn::TensorFile> ToTensorFile() const;
  absl::Status Save(const std::string& path) const;

  const GoalNetArchitecture& architecture() const { return architecture_; }
  const GoalNetWeights& weights() const { return weights_; }
  const GoalNetNormalization& normalization() const { return normalization_; }

  // One goal per column of z (latent_size x count); goals is resized to
  // goal_size x count. Errors: InvalidArgument for a grid or z of the wrong
  // size, or count > kMaxGoals.
  absl::Status Decode(const Eigen::Ref<const nn::Vector>& grid,
                      const Eigen::Ref<const nn::Matrix>& z, GoalNetScratch* scratch,
                      nn::Matrix* goals) const;

  // `count` goals for one grid, z drawn from `random` (column by column,
  // latent.h) with standard deviation `sigma`. The same seed, grid and count
  // give the same goals. Errors: as Decode, and count < 0 or an invalid
  // sigma.
  absl::Status SampleGoals(const Eigen::Ref<const nn::Vector>& grid, int count,
                           base::SeededRandom* random, GoalNetScratch* scratch, nn::Matrix* goals,
                           float sigma = kGoalNetLatentSigma) const;

 private:
  GoalNet() = default;

  GoalNetArchitecture architecture_;
  GoalNetWeights weights_;
  GoalNetNormalization normalization_;
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_GOAL_NET_H_
