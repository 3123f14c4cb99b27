#include "core/nn/layers.h"

#include <cstdio>
#include <cstdlib>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"

namespace samp::nn {
namespace {

// Always on, also in Release builds: Eigen's own size asserts vanish with
// NDEBUG, and a size mismatch in a product reads out of bounds.
void CheckShape(bool ok, const char* function, const char* what, Eigen::Index got,
                Eigen::Index want) {
  if (ok) return;
  std::fprintf(stderr, "samp::nn::%s: %s is %lld, expected %lld\n", function, what,
               static_cast<long long>(got), static_cast<long long>(want));
  std::abort();
}

void CheckMixtureShapes(const char* function, const Mixture& layer,
                        const Eigen::Ref<const Matrix>& in,
                        const Eigen::Ref<const Matrix>& gating) {
  CheckShape(layer.stacked_weight.rows() == Eigen::Index{layer.experts()} * layer.outputs(),
             function, "stacked_weight.rows()", layer.stacked_weight.rows(),
             Eigen::Index{layer.experts()} * layer.outputs());
  CheckShape(in.rows() == layer.inputs(), function, "in.rows()", in.rows(), layer.inputs());
  CheckShape(gating.rows() == layer.experts(), function, "gating.rows()", gating.rows(),
             layer.experts());
  CheckShape(gating.cols() == in.cols(), function, "gating.cols()", gating.cols(), in.cols());
}

}  // namespace

std::string_view ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kLinear:
      return "linear";
    case Activation::kElu:
      return "elu";
    case Activation::kRelu:
      return "relu";
  }
  return "unknown";
}

absl::StatusOr<Activation> ParseActivation(std::string_view name) {
  for (Activation activation : {Activation::kLinear, Activation::kElu, Activation::kRelu}) {
    if (name == ActivationName(activation)) return activation;
  }
  return absl::InvalidArgumentError(
      absl::StrFormat("activation \"%s\" is not one of linear, elu, relu", name));
}

void Activate(Activation activation, Eigen::Ref<Matrix> values) {
  switch (activation) {
    case Activation::kLinear:
      return;
    case Activation::kElu:
      // max(x, 0) + expm1(min(x, 0)) is exactly x for x > 0 (expm1(0) == 0)
      // and expm1(x) otherwise. Written this way rather than with select()
      // because Eigen 3.4 does not vectorise select(); min, max and expm1
      // are vectorised.
      values.array() = values.array().max(0.0f) + values.array().min(0.0f).expm1();
      return;
    case Activation::kRelu:
      values.array() = values.array().max(0.0f);
      return;
  }
}

void SoftmaxColumns(Eigen::Ref<Matrix> logits) {
  if (logits.rows() == 0) return;
  // Column by column, so no temporary row of maxima or sums is allocated.
  for (Eigen::Index b = 0; b < logits.cols(); ++b) {
    auto column = logits.col(b).array();
    const float max = column.maxCoeff();
    column = (column - max).exp();
    column *= 1.0f / column.sum();
  }
}

void Apply(const Dense& layer, const Eigen::Ref<const Matrix>& in, Matrix* out) {
  CheckShape(layer.bias.size() == layer.outputs(), "Apply", "bias.size()", layer.bias.size(),
             layer.outputs());
  CheckShape(in.rows() == layer.inputs(), "Apply", "in.rows()", in.rows(), layer.inputs());
  out->resize(layer.outputs(), in.cols());
  out->noalias() = layer.weight * in;
  out->colwise() += layer.bias;
}

void ApplyStacked(const Mixture& layer, const Eigen::Ref<const Matrix>& in,
                  const Eigen::Ref<const Matrix>& gating, MixtureScratch* scratch, Matrix* out) {
  CheckMixtureShapes("ApplyStacked", layer, in, gating);
  const Eigen::Index outputs = layer.outputs();
  const Eigen::Index experts = layer.experts();
  const Eigen::Index batch = in.cols();

  // The one big product: every expert's affine output (without bias) for
  // every character. This is where nearly all of the time goes.
  Matrix& expert_outputs = scratch->expert_outputs;
  expert_outputs.resize(experts * outputs, batch);
  expert_outputs.noalias() = layer.stacked_weight * in;

  // Blended biases for the whole batch: (outputs x experts) * (experts x batch).
  out->resize(outputs, batch);
  out->noalias() = layer.biases * gating;

  // Column b of expert_outputs is the K expert outputs stacked; viewed as an
  // outputs x experts matrix (column-major, contiguous), blending them with
  // the gating weights is one matrix-vector product.
  for (Eigen::Index b = 0; b < batch; ++b) {
    const Eigen::Map<const Matrix> per_expert(expert_outputs.col(b).data(), outputs, experts);
    out->col(b).noalias() += per_expert * gating.col(b);
  }
}

void ApplyBlended(const Mixture& layer, const Eigen::Ref<const Matrix>& in,
                  const Eigen::Ref<const Matrix>& gating, MixtureScratch* scratch, Matrix* out) {
  CheckMixtureShapes("ApplyBlended", layer, in, gating);
  const Eigen::Index outputs = layer.outputs();
  const Eigen::Index experts = layer.experts();
  const Eigen::Index batch = in.cols();

  Matrix& weight = scratch->blended_weight;
  Vector& bias = scratch->blended_bias;
  weight.resize(outputs, layer.inputs());
  bias.resize(outputs);
  out->resize(outputs, batch);
  for (Eigen::Index b = 0; b < batch; ++b) {
    weight.setZero();
    for (Eigen::Index k = 0; k < experts; ++k) {
      weight.noalias() += gating(k, b) * layer.stacked_weight.middleRows(k * outputs, outputs);
    }
    bias.noalias() = layer.biases * gating.col(b);
    out->col(b).noalias() = weight * in.col(b);
    out->col(b) += bias;
  }
}

}  // namespace samp::nn
