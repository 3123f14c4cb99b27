// core/nn: the dense building blocks of MotionNet and GoalNet, evaluated for a
// batch of characters at once.
//
// Batch layout: a batch is a column-major `features x batch` matrix, column b
// belongs to character b. A layer is then one matrix product for the whole
// batch (`out = W * in + b`), which is where the time goes and what Eigen's
// GEMM does well.
//
// Ownership and threads: layers are plain values, immutable after loading and
// shared read-only by every thread. Every function that needs intermediate
// storage takes caller-owned scratch; an output or scratch matrix that already
// has the right size is reused, so the steady state (same batch size frame
// after frame) allocates none of our buffers. (Eigen's matrix product itself
// heap-allocates its two packing buffers per product once they exceed its
// 128 KB stack limit: two malloc/free pairs per large product, negligible
// next to its arithmetic; a batch of 1 takes the matrix-vector path and
// allocates nothing.)
// Scratch belongs to one thread.
//
// Preconditions: the sizes documented on each function must match; a mismatch
// is a programming error and aborts with a message (checked in every build,
// because a wrong size would otherwise read out of bounds). Outputs must not
// alias inputs. Threads: Eigen uses OpenMP only if the final program is
// compiled with it; this library adds none.
#ifndef SAMP_CORE_NN_LAYERS_H_
#define SAMP_CORE_NN_LAYERS_H_

#include <string_view>

#include "Eigen/Core"
#include "absl/status/statusor.h"

namespace samp::nn {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor>;
using Vector = Eigen::VectorXf;

enum class Activation { kLinear, kElu, kRelu };

// "linear", "elu", "relu" (the names the weight files use).
std::string_view ActivationName(Activation activation);
absl::StatusOr<Activation> ParseActivation(std::string_view name);

// In place, element-wise. ELU has alpha = 1: x > 0 ? x : exp(x) - 1;
// ReLU: max(x, 0).
void Activate(Activation activation, Eigen::Ref<Matrix> values);

// Softmax of every column in place (max-subtracted, so large logits do not
// overflow). Finite input gives columns of non-negative values summing to 1.
void SoftmaxColumns(Eigen::Ref<Matrix> logits);

// out = weight * in + bias, for every column of `in`.
struct Dense {
  Matrix weight;  // outputs x inputs
  Vector bias;    // outputs
  int inputs() const { return static_cast<int>(weight.cols()); }
  int outputs() const { return static_cast<int>(weight.rows()); }
};

// `in` is inputs x batch; `out` is resized to outputs x batch.
void Apply(const Dense& layer, const Eigen::Ref<const Matrix>& in, Matrix* out);

// A mixture-of-experts affine layer (method.md): expert k has weight W_k
// (outputs x inputs) and bias b_k; character b with gating weights w (experts,
// summing to 1) gets (sum_k w_k W_k) x + sum_k w_k b_k.
struct Mixture {
  // Expert k's weight is rows [k * outputs, (k + 1) * outputs) of
  // `stacked_weight`, so one GEMM evaluates every expert for the whole batch.
  Matrix stacked_weight;  // (experts * outputs) x inputs
  Matrix biases;          // outputs x experts: column k is b_k
  int experts() const { return static_cast<int>(biases.cols()); }
  int inputs() const { return static_cast<int>(stacked_weight.cols()); }
  int outputs() const { return static_cast<int>(biases.rows()); }
};

struct MixtureScratch {
  Matrix expert_outputs;  // (experts * outputs) x batch
  Matrix blended_weight;  // outputs x inputs (the per-character reference only)
  Vector blended_bias;    // outputs
};

// The batched form: all experts for all characters in one matrix product,
// then each column blended by its own gating weights. `in` is inputs x batch,
// `gating` is experts x batch (the gating weights are used as given: they are
// not renormalised); `out` is resized to outputs x batch. Uses
// scratch->expert_outputs.
void ApplyStacked(const Mixture& layer, const Eigen::Ref<const Matrix>& in,
                  const Eigen::Ref<const Matrix>& gating, MixtureScratch* scratch, Matrix* out);

// The reference form the authors' runtime used: per character, blend the
// expert weights into one matrix, then one matrix-vector product. Equal to
// ApplyStacked up to rounding; slow (it reads every expert's weights per
// character). Kept for tests and benchmarks. Sizes as ApplyStacked; uses
// scratch->blended_weight and scratch->blended_bias.
void ApplyBlended(const Mixture& layer, const Eigen::Ref<const Matrix>& in,
                  const Eigen::Ref<const Matrix>& gating, MixtureScratch* scratch, Matrix* out);

}  // namespace samp::nn

#endif  // SAMP_CORE_NN_LAYERS_H_
