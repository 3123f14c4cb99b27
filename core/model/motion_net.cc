#include "core/model/motion_net.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/seeded_random.h"
#include "core/base/status_macros.h"
#include "core/model/network_tensors.h"
#include "core/nn/safetensors.h"

namespace samp::model {
namespace {

using Limits = MotionNetLimits;
using nn::Matrix;
using nn::Vector;

constexpr char kFormat[] = "samp.motionnet";
constexpr char kFormatVersion[] = "1";

absl::Status CheckRange(const char* field, int value, int min, int max) {
  return internal::CheckSize("motionnet", field, value, min, max);
}

absl::Status CheckLayers(const char* field, const std::vector<int>& sizes, int min_layers) {
  return internal::CheckLayerSizes("motionnet", field, sizes, min_layers, Limits::kMaxLayers,
                                   Limits::kMaxLayerSize);
}

// Every layer's (outputs, inputs), in file order; shared by Create, Random,
// the file reader and ParameterCount so the shapes are written once.
struct LayerShape {
  std::string name;
  int outputs;
  int inputs;
};
struct Shapes {
  std::vector<LayerShape> encoder, gating, prediction;
};
Shapes ShapesOf(const MotionNetArchitecture& a) {
  Shapes s;
  for (size_t l = 0; l < a.interaction_encoder.size(); ++l) {
    s.encoder.push_back({absl::StrCat("interaction_encoder.", l), a.interaction_encoder[l],
                         l == 0 ? a.interaction_size : a.interaction_encoder[l - 1]});
  }
  for (size_t l = 0; l <= a.gating_hidden.size(); ++l) {
    s.gating.push_back({absl::StrCat("gating.", l),
                        l < a.gating_hidden.size() ? a.gating_hidden[l] : a.experts,
                        l == 0 ? a.GatingInputs() : a.gating_hidden[l - 1]});
  }
  for (size_t l = 0; l <= a.expert_hidden.size(); ++l) {
    s.prediction.push_back({absl::StrCat("prediction.", l),
                            l < a.expert_hidden.size() ? a.expert_hidden[l] : a.state_size,
                            a.ExpertInputs(static_cast<int>(l))});
  }
  return s;
}

// Softmax of each column of a K x batch matrix, in plain scalar code: the
// same operations for every column wherever it sits in memory, so the
// gating weights, like everything else, do not depend on the batch.
void SoftmaxColumns(int rows, int batch, float* values) {
  for (int b = 0; b < batch; ++b) {
    float* column = values + static_cast<int64_t>(b) * rows;
    float max = column[0];
    for (int k = 1; k < rows; ++k) max = std::max(max, column[k]);
    float sum = 0.0f;
    for (int k = 0; k < rows; ++k) {
      column[k] = std::exp(column[k] - max);
      sum += column[k];
    }
    const float scale = 1.0f / sum;
    for (int k = 0; k < rows; ++k) column[k] *= scale;
  }
}

// Y = Y_n * std + mean, column by column in plain code (see SoftmaxColumns).
void Denormalize(const Vector& mean, const Vector& stddev, Matrix* y) {
  const int rows = static_cast<int>(y->rows());
  for (Eigen::Index b = 0; b < y->cols(); ++b) {
    float* column = y->col(b).data();
    for (int r = 0; r < rows; ++r) column[r] = column[r] * stddev[r] + mean[r];
  }
}

absl::StatusOr<int> ReadSize(const nn::TensorFile& file, const char* key, int max) {
  return internal::GetInt(file, key, 1, max);
}

}  // namespace

// ---------------------------------------------------------------------------
// Architecture

absl::Status MotionNetArchitecture::Validate() const {
  SAMP_RETURN_IF_ERROR(CheckRange("state_size", state_size, 1, Limits::kMaxFeatures));
  SAMP_RETURN_IF_ERROR(CheckRange("interaction_size", interaction_size, 1, Limits::kMaxFeatures));
  SAMP_RETURN_IF_ERROR(CheckRange("latent_size", latent_size, 1, Limits::kMaxLatent));
  SAMP_RETURN_IF_ERROR(CheckRange("experts", experts, 1, Limits::kMaxExperts));
  SAMP_RETURN_IF_ERROR(CheckLayers("interaction_encoder", interaction_encoder, 1));
  SAMP_RETURN_IF_ERROR(CheckLayers("gating_hidden", gating_hidden, 0));
  SAMP_RETURN_IF_ERROR(CheckLayers("expert_hidden", expert_hidden, 0));
  const int64_t parameters = ParameterCount();
  if (parameters > Limits::kMaxParameters) {
    return absl::InvalidArgumentError(
        absl::StrFormat("motionnet architecture: %d parameters, more than the limit of %d",
                        parameters, Limits::kMaxParameters));
  }
  return absl::OkStatus();
}

int MotionNetArchitecture::ExpertInputs(int layer) const {
  if (layer == 0) {
    return latent_size + state_size +
           (interaction_encoder.empty() ? 0 : interaction_encoder.back());
  }
  return latent_size + expert_hidden[layer - 1];
}

int64_t MotionNetArchitecture::ParameterCount() const {
  const Shapes s = ShapesOf(*this);
  int64_t count = 0;
  for (const auto* list : {&s.encoder, &s.gating}) {
    for (const LayerShape& l : *list) count += (int64_t{l.inputs} + 1) * l.outputs;
  }
  for (const LayerShape& l : s.prediction) count += (int64_t{l.inputs} + 1) * l.outputs * experts;
  return count;
}

int64_t MotionNetArchitecture::FlopsPerFrame() const {
  const Shapes s = ShapesOf(*this);
  int64_t multiply_adds = 0;
  for (const auto* list : {&s.encoder, &s.gating}) {
    for (const LayerShape& l : *list) multiply_adds += int64_t{l.inputs} * l.outputs;
  }
  for (const LayerShape& l : s.prediction) {
    multiply_adds += int64_t{l.inputs} * l.outputs * experts;
  }
  return 2 * multiply_adds;
}

// ---------------------------------------------------------------------------
// Construction

absl::StatusOr<std::unique_ptr<const MotionNet>> MotionNet::Create(
    const MotionNetArchitecture& architecture, MotionNetWeights weights,
    MotionNetNormalization normalization) {
  SAMP_RETURN_IF_ERROR(architecture.Validate());
  const Shapes shapes = ShapesOf(architecture);
  const auto check_count = [](const char* field, size_t got, size_t want) {
    if (got == want) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrFormat(
        "motionnet weights: %s has %d layers, the architecture %d", field, got, want));
  };
  SAMP_RETURN_IF_ERROR(check_count("interaction_encoder", weights.interaction_encoder.size(),
                                   shapes.encoder.size()));
  SAMP_RETURN_IF_ERROR(check_count("gating", weights.gating.size(), shapes.gating.size()));
  SAMP_RETURN_IF_ERROR(
      check_count("prediction", weights.prediction.size(), shapes.prediction.size()));
  for (size_t l = 0; l < shapes.encoder.size(); ++l) {
    const LayerShape& s = shapes.encoder[l];
    SAMP_RETURN_IF_ERROR(
        internal::CheckDense(weights.interaction_encoder[l], s.name, s.outputs, s.inputs));
  }
  for (size_t l = 0; l < shapes.gating.size(); ++l) {
    const LayerShape& s = shapes.gating[l];
    SAMP_RETURN_IF_ERROR(internal::CheckDense(weights.gating[l], s.name, s.outputs, s.inputs));
  }
  for (size_t l = 0; l < shapes.prediction.size(); ++l) {
    const LayerShape& s = shapes.prediction[l];
    SAMP_RETURN_IF_ERROR(internal::CheckMixture(weights.prediction[l], s.name, architecture.experts,
                                                s.outputs, s.inputs));
  }
  MotionNetNormalization& n = normalization;
  const int state = architecture.state_size;
  const int interaction = architecture.interaction_size;
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.x_mean, "normalization.x_mean", state, false));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.x_std, "normalization.x_std", state, true));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.y_mean, "normalization.y_mean", state, false));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.y_std, "normalization.y_std", state, true));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.i_mean, "normalization.i_mean", interaction, false));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.i_std, "normalization.i_std", interaction, true));
  n.x_std = internal::EffectiveStddev(n.x_std);
  n.y_std = internal::EffectiveStddev(n.y_std);
  n.i_std = internal::EffectiveStddev(n.i_std);

  std::unique_ptr<MotionNet> net(new MotionNet());
  net->architecture_ = architecture;
  net->weights_ = std::move(weights);
  net->normalization_ = std::move(normalization);
  net->Pack(DefaultKernelIsa());
  return std::unique_ptr<const MotionNet>(std::move(net));
}

void MotionNet::Pack(KernelIsa isa) {
  kernel_ = isa;
  packed_encoder_.clear();
  packed_gating_.clear();
  packed_prediction_.clear();
  for (const nn::Dense& layer : weights_.interaction_encoder) {
    packed_encoder_.emplace_back(layer, isa);
  }
  for (const nn::Dense& layer : weights_.gating) packed_gating_.emplace_back(layer, isa);
  for (const nn::Mixture& layer : weights_.prediction) packed_prediction_.emplace_back(layer, isa);
}

absl::StatusOr<std::unique_ptr<const MotionNet>> MotionNet::WithKernel(KernelIsa isa) const {
  if (!KernelIsaSupported(isa)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "motionnet: kernel variant ", KernelIsaName(isa), " needs instructions this CPU lacks"));
  }
  std::unique_ptr<MotionNet> net(new MotionNet());
  net->architecture_ = architecture_;
  net->weights_ = weights_;
  net->normalization_ = normalization_;
  net->Pack(isa);
  return std::unique_ptr<const MotionNet>(std::move(net));
}

absl::StatusOr<std::unique_ptr<const MotionNet>> MotionNet::Random(
    const MotionNetArchitecture& architecture, uint64_t seed) {
  SAMP_RETURN_IF_ERROR(architecture.Validate());
  base::SeededRandom random(seed);
  const Shapes shapes = ShapesOf(architecture);
  MotionNetWeights weights;
  for (const LayerShape& s : shapes.encoder) {
    weights.interaction_encoder.push_back(internal::RandomDense(s.outputs, s.inputs, &random));
  }
  for (const LayerShape& s : shapes.gating) {
    weights.gating.push_back(internal::RandomDense(s.outputs, s.inputs, &random));
  }
  for (const LayerShape& s : shapes.prediction) {
    weights.prediction.push_back(
        internal::RandomMixture(architecture.experts, s.outputs, s.inputs, &random));
  }
  MotionNetNormalization n;
  internal::RandomStats(architecture.state_size, &random, &n.x_mean, &n.x_std);
  internal::RandomStats(architecture.state_size, &random, &n.y_mean, &n.y_std);
  internal::RandomStats(architecture.interaction_size, &random, &n.i_mean, &n.i_std);
  return Create(architecture, std::move(weights), std::move(n));
}

// ---------------------------------------------------------------------------
// Weight files (docs/weights.md)

absl::StatusOr<std::unique_ptr<const MotionNet>> MotionNet::FromTensorFile(
    const nn::TensorFile& file) {
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "format", kFormat));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "format_version", kFormatVersion));
  SAMP_RETURN_IF_ERROR(internal::CheckLayout(file, "motionnet weight file"));

  MotionNetArchitecture a;
  SAMP_ASSIGN_OR_RETURN(a.state_size, ReadSize(file, "state_size", Limits::kMaxFeatures));
  SAMP_ASSIGN_OR_RETURN(a.interaction_size,
                        ReadSize(file, "interaction_size", Limits::kMaxFeatures));
  SAMP_ASSIGN_OR_RETURN(a.latent_size, ReadSize(file, "latent_size", Limits::kMaxLatent));
  SAMP_ASSIGN_OR_RETURN(a.experts, ReadSize(file, "experts", Limits::kMaxExperts));
  SAMP_ASSIGN_OR_RETURN(a.interaction_encoder, internal::GetSizes(file, "interaction_encoder_sizes",
                                                                  1, Limits::kMaxLayerSize));
  SAMP_ASSIGN_OR_RETURN(a.gating_hidden,
                        internal::GetSizes(file, "gating_hidden_sizes", 1, Limits::kMaxLayerSize));
  SAMP_ASSIGN_OR_RETURN(a.expert_hidden,
                        internal::GetSizes(file, "expert_hidden_sizes", 1, Limits::kMaxLayerSize));
  SAMP_ASSIGN_OR_RETURN(a.interaction_encoder_activation,
                        internal::GetActivation(file, "interaction_encoder_activation"));
  SAMP_ASSIGN_OR_RETURN(a.gating_activation, internal::GetActivation(file, "gating_activation"));
  SAMP_ASSIGN_OR_RETURN(a.expert_activation, internal::GetActivation(file, "expert_activation"));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "gating_output", "softmax"));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "prediction_output", "linear"));
  if (a.state_size != FeatureLayout::kMotionSize ||
      a.interaction_size != FeatureLayout::kInteractionSize) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "motionnet weight file: state_size %d and interaction_size %d, but the feature layout "
        "has %d and %d",
        a.state_size, a.interaction_size, FeatureLayout::kMotionSize,
        FeatureLayout::kInteractionSize));
  }
  SAMP_RETURN_IF_ERROR(a.Validate());

  const Shapes shapes = ShapesOf(a);
  std::set<std::string> used;
  MotionNetWeights weights;
  for (const LayerShape& s : shapes.encoder) {
    SAMP_ASSIGN_OR_RETURN(nn::Dense layer,
                          internal::TakeDense(file, s.name, s.outputs, s.inputs, &used));
    weights.interaction_encoder.push_back(std::move(layer));
  }
  for (const LayerShape& s : shapes.gating) {
    SAMP_ASSIGN_OR_RETURN(nn::Dense layer,
                          internal::TakeDense(file, s.name, s.outputs, s.inputs, &used));
    weights.gating.push_back(std::move(layer));
  }
  for (const LayerShape& s : shapes.prediction) {
    SAMP_ASSIGN_OR_RETURN(nn::Mixture layer, internal::TakeMixture(file, s.name, a.experts,
                                                                   s.outputs, s.inputs, &used));
    weights.prediction.push_back(std::move(layer));
  }
  MotionNetNormalization n;
  const std::pair<const char*, Vector*> stats[] = {
      {"normalization.x_mean", &n.x_mean}, {"normalization.x_std", &n.x_std},
      {"normalization.y_mean", &n.y_mean}, {"normalization.y_std", &n.y_std},
      {"normalization.i_mean", &n.i_mean}, {"normalization.i_std", &n.i_std}};
  for (const auto& [name, vector] : stats) {
    const bool interaction = vector == &n.i_mean || vector == &n.i_std;
    SAMP_ASSIGN_OR_RETURN(
        *vector,
        internal::TakeVector(file, name, interaction ? a.interaction_size : a.state_size, &used));
  }
  SAMP_RETURN_IF_ERROR(internal::RejectUnused(file, used, "motionnet"));
  return Create(a, std::move(weights), std::move(n));
}

absl::StatusOr<std::unique_ptr<const MotionNet>> MotionNet::Load(
    const std::string& path, const nn::TensorFileLimits& limits) {
  return internal::LoadNetwork<MotionNet>(path, limits);
}

absl::StatusOr<nn::TensorFile> MotionNet::ToTensorFile() const {
  const MotionNetArchitecture& a = architecture_;
  if (a.state_size != FeatureLayout::kMotionSize ||
      a.interaction_size != FeatureLayout::kInteractionSize) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "motionnet: state_size %d and interaction_size %d are not the feature layout's %d and "
        "%d, so the file could not be loaded",
        a.state_size, a.interaction_size, FeatureLayout::kMotionSize,
        FeatureLayout::kInteractionSize));
  }
  nn::TensorFile file;
  file.metadata["format"] = kFormat;
  file.metadata["format_version"] = kFormatVersion;
  internal::PutLayout(&file);
  file.metadata["state_size"] = absl::StrCat(a.state_size);
  file.metadata["interaction_size"] = absl::StrCat(a.interaction_size);
  file.metadata["latent_size"] = absl::StrCat(a.latent_size);
  file.metadata["experts"] = absl::StrCat(a.experts);
  file.metadata["interaction_encoder_sizes"] = internal::JoinSizes(a.interaction_encoder);
  file.metadata["gating_hidden_sizes"] = internal::JoinSizes(a.gating_hidden);
  file.metadata["expert_hidden_sizes"] = internal::JoinSizes(a.expert_hidden);
  file.metadata["interaction_encoder_activation"] =
      std::string(nn::ActivationName(a.interaction_encoder_activation));
  file.metadata["gating_activation"] = std::string(nn::ActivationName(a.gating_activation));
  file.metadata["expert_activation"] = std::string(nn::ActivationName(a.expert_activation));
  file.metadata["gating_output"] = "softmax";
  file.metadata["prediction_output"] = "linear";

  const Shapes shapes = ShapesOf(a);
  for (size_t l = 0; l < shapes.encoder.size(); ++l) {
    internal::PutDense(shapes.encoder[l].name, weights_.interaction_encoder[l], &file);
  }
  for (size_t l = 0; l < shapes.gating.size(); ++l) {
    internal::PutDense(shapes.gating[l].name, weights_.gating[l], &file);
  }
  for (size_t l = 0; l < shapes.prediction.size(); ++l) {
    internal::PutMixture(shapes.prediction[l].name, weights_.prediction[l], &file);
  }
  const MotionNetNormalization& n = normalization_;
  internal::PutVector("normalization.x_mean", n.x_mean, &file);
  internal::PutVector("normalization.x_std", n.x_std, &file);
  internal::PutVector("normalization.y_mean", n.y_mean, &file);
  internal::PutVector("normalization.y_std", n.y_std, &file);
  internal::PutVector("normalization.i_mean", n.i_mean, &file);
  internal::PutVector("normalization.i_std", n.i_std, &file);
  return file;
}

absl::Status MotionNet::Save(const std::string& path) const {
  SAMP_ASSIGN_OR_RETURN(const nn::TensorFile file, ToTensorFile());
  return nn::WriteSafetensors(path, file);
}

// ---------------------------------------------------------------------------
// Evaluation

absl::Status MotionNet::CheckInputs(const Eigen::Ref<const Matrix>& x_raw,
                                    const Eigen::Ref<const Matrix>& i_raw,
                                    const Eigen::Ref<const Matrix>& z) const {
  const MotionNetArchitecture& a = architecture_;
  const auto check_rows = [](const char* name, Eigen::Index got, int want) {
    if (got == want) return absl::OkStatus();
    return absl::InvalidArgumentError(
        absl::StrFormat("motionnet: %s has %d rows, expected %d", name, got, want));
  };
  SAMP_RETURN_IF_ERROR(check_rows("x_raw", x_raw.rows(), a.state_size));
  SAMP_RETURN_IF_ERROR(check_rows("i_raw", i_raw.rows(), a.interaction_size));
  SAMP_RETURN_IF_ERROR(check_rows("z", z.rows(), a.latent_size));
  if (i_raw.cols() != x_raw.cols() || z.cols() != x_raw.cols()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("motionnet: batch sizes differ: x_raw %d, i_raw %d, z %d columns",
                        x_raw.cols(), i_raw.cols(), z.cols()));
  }
  if (x_raw.cols() > Limits::kMaxBatch) {
    return absl::InvalidArgumentError(
        absl::StrFormat("motionnet: batch of %d characters, more than the limit of %d",
                        x_raw.cols(), Limits::kMaxBatch));
  }
  return absl::OkStatus();
}

void MotionNet::Normalize(const Eigen::Ref<const Matrix>& x_raw,
                          const Eigen::Ref<const Matrix>& i_raw, const Eigen::Ref<const Matrix>& z,
                          MotionNetScratch* scratch) const {
  const MotionNetArchitecture& a = architecture_;
  const MotionNetNormalization& n = normalization_;
  const Eigen::Index batch = x_raw.cols();
  const int encoded = a.interaction_encoder.back();
  scratch->first_input.resize(a.latent_size + a.state_size + encoded, batch);
  scratch->interaction.resize(a.interaction_size, batch);
  // Plain loops: the same arithmetic for every element (see SoftmaxColumns).
  for (Eigen::Index b = 0; b < batch; ++b) {
    float* first = scratch->first_input.col(b).data();
    for (int j = 0; j < a.latent_size; ++j) first[j] = z(j, b);
    float* x = first + a.latent_size;
    for (int r = 0; r < a.state_size; ++r) x[r] = (x_raw(r, b) - n.x_mean[r]) / n.x_std[r];
    float* i = scratch->interaction.col(b).data();
    for (int r = 0; r < a.interaction_size; ++r) i[r] = (i_raw(r, b) - n.i_mean[r]) / n.i_std[r];
  }
}

absl::Status MotionNet::Evaluate(const Eigen::Ref<const Matrix>& x_raw,
                                 const Eigen::Ref<const Matrix>& i_raw,
                                 const Eigen::Ref<const Matrix>& z, MotionNetScratch* scratch,
                                 Matrix* y_raw, TaskRunner* runner) const {
  SAMP_RETURN_IF_ERROR(CheckInputs(x_raw, i_raw, z));
  const MotionNetArchitecture& a = architecture_;
  const int batch = static_cast<int>(x_raw.cols());
  y_raw->resize(a.state_size, batch);
  if (batch == 0) return absl::OkStatus();
  Normalize(x_raw, i_raw, z, scratch);

  // More tasks than threads: the runner hands tasks out as threads come
  // free, so a thread that loses its core for a while (a machine shared with
  // other work) holds a layer up by a small task, not by half the layer.
  constexpr int kTasksPerThread = 4;
  const int threads = runner == nullptr ? 1 : std::max(1, runner->parallelism());
  const int tasks = threads == 1 ? 1 : threads * kTasksPerThread;
  if (static_cast<int>(scratch->tasks.size()) < tasks) scratch->tasks.resize(tasks);
  // Enough for any layer: the bf16 variant's scratch grows with the inputs.
  int64_t task_floats = 0;
  for (const std::vector<PackedLayer>* layers :
       {&packed_encoder_, &packed_gating_, &packed_prediction_}) {
    for (const PackedLayer& layer : *layers) {
      task_floats = std::max(task_floats, layer.ScratchFloats(batch));
    }
  }
  for (int t = 0; t < tasks; ++t) {
    if (static_cast<int64_t>(scratch->tasks[t].size()) < task_floats) {
      scratch->tasks[t].resize(task_floats);
    }
  }
  // One parallel region per layer (the next layer needs all of this one's
  // rows), its row blocks split evenly over the tasks.
  const auto apply = [&](const PackedLayer& layer, const Matrix& in, const float* gating,
                         nn::Activation activation, float* out, int64_t ld_out) {
    const int blocks = layer.row_blocks();
    const int parts = std::min(tasks, blocks);
    if (parts <= 1) {
      layer.Apply(in.data(), in.rows(), batch, gating, activation, out, ld_out, 0, blocks,
                  scratch->tasks[0].data());
      return;
    }
    runner->Run(parts, [&](int t) {
      layer.Apply(in.data(), in.rows(), batch, gating, activation, out, ld_out, blocks * t / parts,
                  blocks * (t + 1) / parts, scratch->tasks[t].data());
    });
  };

  // Interaction encoder; its last layer writes I_enc below [z; X_n].
  const int encoder_layers = static_cast<int>(packed_encoder_.size());
  scratch->encoder.resize(encoder_layers - 1);
  const Matrix* in = &scratch->interaction;
  for (int l = 0; l < encoder_layers; ++l) {
    if (l + 1 == encoder_layers) {
      apply(packed_encoder_[l], *in, nullptr, a.interaction_encoder_activation,
            scratch->first_input.data() + a.latent_size + a.state_size,
            scratch->first_input.rows());
    } else {
      Matrix& out = scratch->encoder[l];
      out.resize(a.interaction_encoder[l], batch);
      apply(packed_encoder_[l], *in, nullptr, a.interaction_encoder_activation, out.data(),
            out.rows());
      in = &out;
    }
  }

  // Gating network on [z; X_n], the top rows of first_input.
  const int gating_layers = static_cast<int>(packed_gating_.size());
  scratch->gating.resize(gating_layers - 1);
  scratch->weights.resize(a.experts, batch);
  in = &scratch->first_input;
  for (int l = 0; l < gating_layers; ++l) {
    const bool last = l + 1 == gating_layers;
    Matrix& out = last ? scratch->weights : scratch->gating[l];
    if (!last) out.resize(a.gating_hidden[l], batch);
    apply(packed_gating_[l], *in, nullptr, last ? nn::Activation::kLinear : a.gating_activation,
          out.data(), out.rows());
    in = &out;
  }
  SoftmaxColumns(a.experts, batch, scratch->weights.data());

  // Prediction network: each hidden layer writes h below a copy of z.
  const int prediction_layers = static_cast<int>(packed_prediction_.size());
  scratch->hidden.resize(prediction_layers - 1);
  in = &scratch->first_input;
  for (int l = 0; l < prediction_layers; ++l) {
    if (l + 1 == prediction_layers) {
      apply(packed_prediction_[l], *in, scratch->weights.data(), nn::Activation::kLinear,
            y_raw->data(), y_raw->rows());
    } else {
      Matrix& out = scratch->hidden[l];
      out.resize(a.latent_size + a.expert_hidden[l], batch);
      out.topRows(a.latent_size) = scratch->first_input.topRows(a.latent_size);
      apply(packed_prediction_[l], *in, scratch->weights.data(), a.expert_activation,
            out.data() + a.latent_size, out.rows());
      in = &out;
    }
  }
  Denormalize(normalization_.y_mean, normalization_.y_std, y_raw);
  return absl::OkStatus();
}

absl::Status MotionNet::EvaluateReference(Reference form, const Eigen::Ref<const Matrix>& x_raw,
                                          const Eigen::Ref<const Matrix>& i_raw,
                                          const Eigen::Ref<const Matrix>& z,
                                          MotionNetScratch* scratch, Matrix* y_raw) const {
  SAMP_RETURN_IF_ERROR(CheckInputs(x_raw, i_raw, z));
  const MotionNetArchitecture& a = architecture_;
  const Eigen::Index batch = x_raw.cols();
  y_raw->resize(a.state_size, batch);
  if (batch == 0) return absl::OkStatus();
  Normalize(x_raw, i_raw, z, scratch);
  Matrix& out = scratch->reference;

  const Matrix* in = &scratch->interaction;
  scratch->encoder.resize(weights_.interaction_encoder.size());
  for (size_t l = 0; l < weights_.interaction_encoder.size(); ++l) {
    nn::Apply(weights_.interaction_encoder[l], *in, &scratch->encoder[l]);
    nn::Activate(a.interaction_encoder_activation, scratch->encoder[l]);
    in = &scratch->encoder[l];
  }
  scratch->first_input.bottomRows(a.interaction_encoder.back()) = *in;

  scratch->gating.resize(weights_.gating.size());
  for (size_t l = 0; l < weights_.gating.size(); ++l) {
    if (l == 0) {
      nn::Apply(weights_.gating[l], scratch->first_input.topRows(a.GatingInputs()),
                &scratch->gating[l]);
    } else {
      nn::Apply(weights_.gating[l], scratch->gating[l - 1], &scratch->gating[l]);
    }
    if (l + 1 < weights_.gating.size()) nn::Activate(a.gating_activation, scratch->gating[l]);
  }
  scratch->weights = scratch->gating.back();
  nn::SoftmaxColumns(scratch->weights);

  scratch->hidden.resize(weights_.prediction.size() - 1);
  in = &scratch->first_input;
  for (size_t l = 0; l < weights_.prediction.size(); ++l) {
    const nn::Mixture& layer = weights_.prediction[l];
    if (form == Reference::kStacked) {
      nn::ApplyStacked(layer, *in, scratch->weights, &scratch->mixture, &out);
    } else {
      nn::ApplyBlended(layer, *in, scratch->weights, &scratch->mixture, &out);
    }
    if (l + 1 == weights_.prediction.size()) {
      *y_raw = out;
    } else {
      nn::Activate(a.expert_activation, out);
      Matrix& next = scratch->hidden[l];
      next.resize(a.latent_size + a.expert_hidden[l], batch);
      next.topRows(a.latent_size) = scratch->first_input.topRows(a.latent_size);
      next.bottomRows(a.expert_hidden[l]) = out;
      in = &next;
    }
  }
  Denormalize(normalization_.y_mean, normalization_.y_std, y_raw);
  return absl::OkStatus();
}

}  // namespace samp::model
