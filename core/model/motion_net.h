// MotionNet's run-time decoder (method.md, "MotionNet network"): given a
// batch of characters' state X, interaction grid I and latent code z, the
// next frame's Y.
//
//   I_enc  = interaction encoder(I_n)          dense layers, ELU
//   g      = softmax(gating([z, X_n]))         dense layers, ELU hidden, K outputs
//   h_1    = ELU(mix_1([z, X_n, I_enc]; g))    mixture of K experts
//   h_l    = ELU(mix_l([z, h_{l-1}]; g))       z is fed to every layer
//   Y_n    = mix_last([z, h_last]; g)          linear
// with X_n = (X - x_mean) / x_std, I_n likewise, Y = Y_n * y_std + y_mean,
// and mix(x; g) = sum_k g_k (W_k x + b_k). The latent code is not
// normalised. At the authors' size (the default architecture) the decoder
// has 15.1 M parameters and costs 30.2 MFLOP per character and frame.
//
// Batches are column-major matrices, one column per character:
// x_raw is state_size x batch, i_raw interaction_size x batch, z
// latent_size x batch, Y state_size x batch, in the feature layout of
// core/model/feature_layout.h.
//
// Determinism: a character's Y depends only on its own column of the inputs,
// bit for bit, whatever the batch size, its position in the batch, the
// thread count or the build's memory alignment (see packed_layer.h); with
// latent codes drawn from a per-character source (latent.h) a character
// evaluated alone and inside a batch of 200 gives the same frames. This
// holds within one kernel variant (kernel_isa.h): Create and Load pack for
// DefaultKernelIsa(), the best exact (fp32) variant this CPU runs unless
// SAMP_KERNEL says otherwise, and WithKernel gives the same network on
// another variant. KernelIsa::kV4Bf16 (SAMP_KERNEL=bf16) is the opt-in
// reduced-precision one: its frames differ from the fp32 variants' and
// from the reference paths by up to about 0.1 % of their largest value
// (kernel_isa.h), and are still bit-identical per character within it.
//
// Ownership and threads: a MotionNet is immutable after Create/Load and
// shared by every thread (Evaluate is const). Each concurrent Evaluate call
// passes its own MotionNetScratch; after the first call at a given batch
// size, Evaluate allocates nothing. Memory: the weights twice, as core/nn
// layers (for the reference paths and Save) and packed for the kernel;
// 116 MB at full size (about 90 MB packed for bf16, whose panels are half
// the size).
//
// Errors: InvalidArgument naming the field, tensor or metadata key;
// FailedPrecondition for a weight file made for another feature layout.
#ifndef SAMP_CORE_MODEL_MOTION_NET_H_
#define SAMP_CORE_MODEL_MOTION_NET_H_

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "Eigen/Core"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/model/feature_layout.h"
#include "core/model/kernel_isa.h"
#include "core/model/packed_layer.h"
#include "core/model/task_runner.h"
#include "core/nn/layers.h"
#include "core/nn/safetensors.h"

namespace samp::model {

struct MotionNetLimits {
  static constexpr int kMaxFeatures = 65536;   // state, interaction
  static constexpr int kMaxLayerSize = 16384;  // any hidden layer
  static constexpr int kMaxLatent = 4096;
  static constexpr int kMaxExperts = 256;
  static constexpr int kMaxLayers = 16;                        // per sub-network
  static constexpr int64_t kMaxParameters = int64_t{1} << 28;  // 1 GiB of floats
  static constexpr int kMaxBatch = 65536;                      // characters per Evaluate
};

struct MotionNetArchitecture {
  int state_size = FeatureLayout::kMotionSize;             // X and Y [Limit: 1..kMaxFeatures]
  int interaction_size = FeatureLayout::kInteractionSize;  // I [Limit: 1..kMaxFeatures]
  int latent_size = 64;                                    // z [Limit: 1..kMaxLatent]
  int experts = 12;                                        // K [Limit: 1..kMaxExperts]
  // Output sizes of the interaction encoder's layers; the last is I_enc's
  // size. [Limit: 1..kMaxLayers layers, each 1..kMaxLayerSize]
  std::vector<int> interaction_encoder = {256, 256, 256};
  // Hidden layers of the gating network (a last layer to K logits
  // follows). [Limit: 0..kMaxLayers layers, each 1..kMaxLayerSize]
  std::vector<int> gating_hidden = {512, 256};
  // Hidden layers of the prediction network (a last layer to state_size
  // follows). [Limit: 0..kMaxLayers layers, each 1..kMaxLayerSize]
  std::vector<int> expert_hidden = {512, 512};
  // Hidden-layer activations (the authors use ELU everywhere). The gating
  // output is always a softmax and the prediction output always linear.
  nn::Activation interaction_encoder_activation = nn::Activation::kElu;
  nn::Activation gating_activation = nn::Activation::kElu;
  nn::Activation expert_activation = nn::Activation::kElu;

  // Every size within its limit and the parameter count within
  // kMaxParameters. Errors: InvalidArgument naming the field.
  absl::Status Validate() const;
  int64_t ParameterCount() const;
  // 2 x the multiply-adds of one character's evaluation with every expert
  // evaluated (what the stacked form computes); the blend itself is not
  // counted. 30.2 M at the default size.
  int64_t FlopsPerFrame() const;
  // Inputs of the gating network's first layer and of prediction layer l.
  int GatingInputs() const { return latent_size + state_size; }
  int ExpertInputs(int layer) const;
};

// The layers, as core/nn values: weight matrices are outputs x inputs, a
// mixture's experts stacked (nn::Mixture).
struct MotionNetWeights {
  std::vector<nn::Dense> interaction_encoder;  // one per architecture.interaction_encoder
  std::vector<nn::Dense> gating;               // gating_hidden.size() + 1; the last -> K logits
  std::vector<nn::Mixture> prediction;         // expert_hidden.size() + 1; the last -> Y_n
};

// Per-feature statistics. A deviation below kMinStddev (0 included) is
// replaced by 1 when the network is created (core/model/dataset.h's rule).
struct MotionNetNormalization {
  nn::Vector x_mean, x_std;  // state_size each
  nn::Vector y_mean, y_std;  // state_size each
  nn::Vector i_mean, i_std;  // interaction_size each
};

// Caller-owned working memory for Evaluate: one per concurrent Evaluate call
// (the runner's threads share it inside a call, each task using its own
// part). Reuse it across frames; its contents between calls mean nothing.
class MotionNetScratch {
 private:
  friend class MotionNet;
  nn::Matrix interaction;                 // I_n
  std::vector<nn::Matrix> encoder;        // hidden outputs of the interaction encoder
  nn::Matrix first_input;                 // [z; X_n; I_enc]; the gating reads its top rows
  std::vector<nn::Matrix> gating;         // hidden outputs of the gating network
  nn::Matrix weights;                     // gating weights, K x batch
  std::vector<nn::Matrix> hidden;         // [z; h_l] per hidden prediction layer
  std::vector<std::vector<float>> tasks;  // PackedLayer scratch, one per task
  nn::MixtureScratch mixture;             // reference paths
  nn::Matrix reference;                   // reference paths
};

class MotionNet {
 public:
  // Validates the architecture, every layer's shape against it, finite
  // values and the statistics' sizes (deviations >= 0).
  static absl::StatusOr<std::unique_ptr<const MotionNet>> Create(
      const MotionNetArchitecture& architecture, MotionNetWeights weights,
      MotionNetNormalization normalization);
  // Random weights (network_tensors.h: experts U(+-sqrt(6/(in*out))) as the
  // authors initialised them, dense layers Glorot, biases U(+-0.1)) and
  // random statistics, all from `seed`: for tests and benchmarks.
  static absl::StatusOr<std::unique_ptr<const MotionNet>> Random(
      const MotionNetArchitecture& architecture, uint64_t seed);

  // The weight file (docs/weights.md): checks the format, the feature layout
  // (hash, identity and sizes; a file for another layout is
  // FailedPrecondition naming both hashes), the architecture in the
  // metadata, every tensor's presence and shape, that no tensor is left
  // over, and finite values (core/nn). The network's state and interaction
  // sizes must be the layout's.
  static absl::StatusOr<std::unique_ptr<const MotionNet>> FromTensorFile(
      const nn::TensorFile& file);
  static absl::StatusOr<std::unique_ptr<const MotionNet>> Load(
      const std::string& path, const nn::TensorFileLimits& limits = {});
  // FailedPrecondition when the state or interaction size is not the
  // feature layout's (such a file could never be loaded).
  absl::StatusOr<nn::TensorFile> ToTensorFile() const;
  absl::Status Save(const std::string& path) const;

  // The same network packed for another kernel variant (tests and
  // benchmarks compare them in one process; kV4Bf16 to opt in to bf16's
  // reduced precision). FailedPrecondition when this CPU does not run `isa`.
  absl::StatusOr<std::unique_ptr<const MotionNet>> WithKernel(KernelIsa isa) const;
  // The variant Evaluate runs.
  KernelIsa kernel() const { return kernel_; }

  const MotionNetArchitecture& architecture() const { return architecture_; }
  const MotionNetWeights& weights() const { return weights_; }
  // With the effective deviations (never below kMinStddev).
  const MotionNetNormalization& normalization() const { return normalization_; }

  // Y for a batch (see the top of this file); y_raw is resized to
  // state_size x batch. With a runner, each layer's rows are split over
  // runner->parallelism() tasks; the result is the same bit for bit.
  // Errors: InvalidArgument when a matrix's rows or the batch sizes do not
  // match (naming the argument), or batch > kMaxBatch. A batch of 0 is OK.
  absl::Status Evaluate(const Eigen::Ref<const nn::Matrix>& x_raw,
                        const Eigen::Ref<const nn::Matrix>& i_raw,
                        const Eigen::Ref<const nn::Matrix>& z, MotionNetScratch* scratch,
                        nn::Matrix* y_raw, TaskRunner* runner = nullptr) const;

  // The same network through core/nn's layers, for tests and benchmarks:
  // kStacked uses nn::ApplyStacked (one Eigen product for all experts, then
  // the blend), kBlended nn::ApplyBlended (per character, blend the expert
  // weights, then one matrix-vector product: what the authors' runtime did).
  // Equal to Evaluate up to rounding (fp32's, or bf16's on kV4Bf16: see
  // the top of this file). Single-threaded.
  enum class Reference { kStacked, kBlended };
  absl::Status EvaluateReference(Reference form, const Eigen::Ref<const nn::Matrix>& x_raw,
                                 const Eigen::Ref<const nn::Matrix>& i_raw,
                                 const Eigen::Ref<const nn::Matrix>& z, MotionNetScratch* scratch,
                                 nn::Matrix* y_raw) const;
  absl::Status EvaluateBlended(const Eigen::Ref<const nn::Matrix>& x_raw,
                               const Eigen::Ref<const nn::Matrix>& i_raw,
                               const Eigen::Ref<const nn::Matrix>& z, MotionNetScratch* scratch,
                               nn::Matrix* y_raw) const {
    return EvaluateReference(Reference::kBlended, x_raw, i_raw, z, scratch, y_raw);
  }

 private:
  MotionNet() = default;
  absl::Status CheckInputs(const Eigen::Ref<const nn::Matrix>& x_raw,
                           const Eigen::Ref<const nn::Matrix>& i_raw,
                           const Eigen::Ref<const nn::Matrix>& z) const;
  // Writes [z; X_n] into scratch->first_input and I_n into
  // scratch->interaction.
  void Normalize(const Eigen::Ref<const nn::Matrix>& x_raw,
                 const Eigen::Ref<const nn::Matrix>& i_raw, const Eigen::Ref<const nn::Matrix>& z,
                 MotionNetScratch* scratch) const;

  // Fills the packed_* layers from weights_.
  void Pack(KernelIsa isa);

  MotionNetArchitecture architecture_;
  KernelIsa kernel_ = KernelIsa::kV2;
  MotionNetWeights weights_;
  MotionNetNormalization normalization_;
  std::vector<PackedLayer> packed_encoder_;
  std::vector<PackedLayer> packed_gating_;
  std::vector<PackedLayer> packed_prediction_;
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_MOTION_NET_H_
