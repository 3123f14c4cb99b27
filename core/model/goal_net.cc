#include "core/model/goal_net.h"

#include <set>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/model/network_tensors.h"

namespace samp::model {
namespace {

using Limits = GoalNetLimits;
using nn::Matrix;
using nn::Vector;

constexpr char kWhat[] = "goalnet";
constexpr char kFormat[] = "samp.goalnet";
constexpr char kFormatVersion[] = "1";

struct LayerShape {
  std::string name;
  int outputs;
  int inputs;
};
struct Shapes {
  std::vector<LayerShape> encoder, decoder;
};
Shapes ShapesOf(const GoalNetArchitecture& a) {
  Shapes s;
  for (size_t l = 0; l < a.condition_encoder.size(); ++l) {
    s.encoder.push_back({absl::StrCat("condition_encoder.", l), a.condition_encoder[l],
                         l == 0 ? a.interaction_size : a.condition_encoder[l - 1]});
  }
  for (size_t l = 0; l <= a.decoder_hidden.size(); ++l) {
    s.decoder.push_back({absl::StrCat("decoder.", l),
                         l < a.decoder_hidden.size() ? a.decoder_hidden[l] : a.goal_size,
                         l == 0 ? a.DecoderInputs() : a.decoder_hidden[l - 1]});
  }
  return s;
}

}  // namespace

absl::Status GoalNetArchitecture::Validate() const {
  SAMP_RETURN_IF_ERROR(
      internal::CheckSize(kWhat, "interaction_size", interaction_size, 1, Limits::kMaxFeatures));
  SAMP_RETURN_IF_ERROR(internal::CheckLayerSizes(kWhat, "condition_encoder", condition_encoder, 1,
                                                 Limits::kMaxLayers, Limits::kMaxLayerSize));
  SAMP_RETURN_IF_ERROR(
      internal::CheckSize(kWhat, "latent_size", latent_size, 1, Limits::kMaxLatent));
  SAMP_RETURN_IF_ERROR(internal::CheckLayerSizes(kWhat, "decoder_hidden", decoder_hidden, 0,
                                                 Limits::kMaxLayers, Limits::kMaxLayerSize));
  SAMP_RETURN_IF_ERROR(internal::CheckSize(kWhat, "goal_size", goal_size, 1, Limits::kMaxFeatures));
  const int64_t parameters = ParameterCount();
  if (parameters > Limits::kMaxParameters) {
    return absl::InvalidArgumentError(
        absl::StrFormat("goalnet architecture: %d parameters, more than the limit of %d",
                        parameters, Limits::kMaxParameters));
  }
  return absl::OkStatus();
}

int64_t GoalNetArchitecture::ParameterCount() const {
  const Shapes s = ShapesOf(*this);
  int64_t count = 0;
  for (const auto* list : {&s.encoder, &s.decoder}) {
    for (const LayerShape& l : *list) count += (int64_t{l.inputs} + 1) * l.outputs;
  }
  return count;
}

absl::StatusOr<std::unique_ptr<const GoalNet>> GoalNet::Create(
    const GoalNetArchitecture& architecture, GoalNetWeights weights,
    GoalNetNormalization normalization) {
  SAMP_RETURN_IF_ERROR(architecture.Validate());
  const Shapes shapes = ShapesOf(architecture);
  const auto check_count = [](const char* field, size_t got, size_t want) {
    if (got == want) return absl::OkStatus();
    return absl::InvalidArgumentError(absl::StrFormat(
        "goalnet weights: %s has %d layers, the architecture %d", field, got, want));
  };
  SAMP_RETURN_IF_ERROR(
      check_count("condition_encoder", weights.condition_encoder.size(), shapes.encoder.size()));
  SAMP_RETURN_IF_ERROR(check_count("decoder", weights.decoder.size(), shapes.decoder.size()));
  for (size_t l = 0; l < shapes.encoder.size(); ++l) {
    const LayerShape& s = shapes.encoder[l];
    SAMP_RETURN_IF_ERROR(
        internal::CheckDense(weights.condition_encoder[l], s.name, s.outputs, s.inputs));
  }
  for (size_t l = 0; l < shapes.decoder.size(); ++l) {
    const LayerShape& s = shapes.decoder[l];
    SAMP_RETURN_IF_ERROR(internal::CheckDense(weights.decoder[l], s.name, s.outputs, s.inputs));
  }
  GoalNetNormalization& n = normalization;
  const int interaction = architecture.interaction_size;
  const int goal = architecture.goal_size;
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.i_mean, "normalization.i_mean", interaction, false));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.i_std, "normalization.i_std", interaction, true));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.goal_mean, "normalization.goal_mean", goal, false));
  SAMP_RETURN_IF_ERROR(internal::CheckStats(n.goal_std, "normalization.goal_std", goal, true));
  n.i_std = internal::EffectiveStddev(n.i_std);
  n.goal_std = internal::EffectiveStddev(n.goal_std);

  std::unique_ptr<GoalNet> net(new GoalNet());
  net->architecture_ = architecture;
  net->weights_ = std::move(weights);
  net->normalization_ = std::move(normalization);
  return std::unique_ptr<const GoalNet>(std::move(net));
}

absl::StatusOr<std::unique_ptr<const GoalNet>> GoalNet::Random(
    const GoalNetArchitecture& architecture, uint64_t seed) {
  SAMP_RETURN_IF_ERROR(architecture.Validate());
  base::SeededRandom random(seed);
  const Shapes shapes = ShapesOf(architecture);
  GoalNetWeights weights;
  for (const LayerShape& s : shapes.encoder) {
    weights.condition_encoder.push_back(internal::RandomDense(s.outputs, s.inputs, &random));
  }
  for (const LayerShape& s : shapes.decoder) {
    weights.decoder.push_back(internal::RandomDense(s.outputs, s.inputs, &random));
  }
  GoalNetNormalization n;
  internal::RandomStats(architecture.interaction_size, &random, &n.i_mean, &n.i_std);
  internal::RandomStats(architecture.goal_size, &random, &n.goal_mean, &n.goal_std);
  return Create(architecture, std::move(weights), std::move(n));
}

absl::StatusOr<std::unique_ptr<const GoalNet>> GoalNet::FromTensorFile(const nn::TensorFile& file) {
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "format", kFormat));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "format_version", kFormatVersion));
  SAMP_RETURN_IF_ERROR(internal::CheckLayout(file, "goalnet weight file"));

  GoalNetArchitecture a;
  SAMP_ASSIGN_OR_RETURN(a.interaction_size,
                        internal::GetInt(file, "interaction_size", 1, Limits::kMaxFeatures));
  SAMP_ASSIGN_OR_RETURN(a.condition_encoder, internal::GetSizes(file, "condition_encoder_sizes", 1,
                                                                Limits::kMaxLayerSize));
  SAMP_ASSIGN_OR_RETURN(a.latent_size,
                        internal::GetInt(file, "latent_size", 1, Limits::kMaxLatent));
  SAMP_ASSIGN_OR_RETURN(a.decoder_hidden,
                        internal::GetSizes(file, "decoder_hidden_sizes", 1, Limits::kMaxLayerSize));
  SAMP_ASSIGN_OR_RETURN(a.goal_size, internal::GetInt(file, "goal_size", 1, Limits::kMaxFeatures));
  SAMP_ASSIGN_OR_RETURN(a.activation, internal::GetActivation(file, "activation"));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "condition_output", "linear"));
  SAMP_RETURN_IF_ERROR(internal::Expect(file, "decoder_output", "linear"));
  if (a.interaction_size != FeatureLayout::kInteractionSize ||
      a.goal_size != FeatureLayout::kGoalNetGoalSize) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "goalnet weight file: interaction_size %d and goal_size %d, but the feature layout has "
        "%d and %d",
        a.interaction_size, a.goal_size, FeatureLayout::kInteractionSize,
        FeatureLayout::kGoalNetGoalSize));
  }
  SAMP_RETURN_IF_ERROR(a.Validate());

  const Shapes shapes = ShapesOf(a);
  std::set<std::string> used;
  GoalNetWeights weights;
  for (const LayerShape& s : shapes.encoder) {
    SAMP_ASSIGN_OR_RETURN(nn::Dense layer,
                          internal::TakeDense(file, s.name, s.outputs, s.inputs, &used));
    weights.condition_encoder.push_back(std::move(layer));
  }
  for (const LayerShape& s : shapes.decoder) {
    SAMP_ASSIGN_OR_RETURN(nn::Dense layer,
                          internal::TakeDense(file, s.name, s.outputs, s.inputs, &used));
    weights.decoder.push_back(std::move(layer));
  }
  GoalNetNormalization n;
  SAMP_ASSIGN_OR_RETURN(
      n.i_mean, internal::TakeVector(file, "normalization.i_mean", a.interaction_size, &used));
  SAMP_ASSIGN_OR_RETURN(
      n.i_std, internal::TakeVector(file, "normalization.i_std", a.interaction_size, &used));
  SAMP_ASSIGN_OR_RETURN(n.goal_mean,
                        internal::TakeVector(file, "normalization.goal_mean", a.goal_size, &used));
  SAMP_ASSIGN_OR_RETURN(n.goal_std,
                        internal::TakeVector(file, "normalization.goal_std", a.goal_size, &used));
  SAMP_RETURN_IF_ERROR(internal::RejectUnused(file, used, kWhat));
  return Create(a, std::move(weights), std::move(n));
}

absl::StatusOr<std::unique_ptr<const GoalNet>> GoalNet::Load(const std::string& path,
                                                             const nn::TensorFileLimits& limits) {
  return internal::LoadNetwork<GoalNet>(path, limits);
}

absl::StatusOr<nn::TensorFile> GoalNet::ToTensorFile() const {
  const GoalNetArchitecture& a = architecture_;
  if (a.interaction_size != FeatureLayout::kInteractionSize ||
      a.goal_size != FeatureLayout::kGoalNetGoalSize) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "goalnet: interaction_size %d and goal_size %d are not the feature layout's %d and %d, "
        "so the file could not be loaded",
        a.interaction_size, a.goal_size, FeatureLayout::kInteractionSize,
        FeatureLayout::kGoalNetGoalSize));
  }
  nn::TensorFile file;
  file.metadata["format"] = kFormat;
  file.metadata["format_version"] = kFormatVersion;
  internal::PutLayout(&file);
  file.metadata["interaction_size"] = absl::StrCat(a.interaction_size);
  file.metadata["condition_encoder_sizes"] = internal::JoinSizes(a.condition_encoder);
  file.metadata["latent_size"] = absl::StrCat(a.latent_size);
  file.metadata["decoder_hidden_sizes"] = internal::JoinSizes(a.decoder_hidden);
  file.metadata["goal_size"] = absl::StrCat(a.goal_size);
  file.metadata["activation"] = std::string(nn::ActivationName(a.activation));
  file.metadata["condition_output"] = "linear";
  file.metadata["decoder_output"] = "linear";
  const Shapes shapes = ShapesOf(a);
  for (size_t l = 0; l < shapes.encoder.size(); ++l) {
    internal::PutDense(shapes.encoder[l].name, weights_.condition_encoder[l], &file);
  }
  for (size_t l = 0; l < shapes.decoder.size(); ++l) {
    internal::PutDense(shapes.decoder[l].name, weights_.decoder[l], &file);
  }
  internal::PutVector("normalization.i_mean", normalization_.i_mean, &file);
  internal::PutVector("normalization.i_std", normalization_.i_std, &file);
  internal::PutVector("normalization.goal_mean", normalization_.goal_mean, &file);
  internal::PutVector("normalization.goal_std", normalization_.goal_std, &file);
  return file;
}

absl::Status GoalNet::Save(const std::string& path) const {
  SAMP_ASSIGN_OR_RETURN(const nn::TensorFile file, ToTensorFile());
  return nn::WriteSafetensors(path, file);
}

absl::Status GoalNet::Decode(const Eigen::Ref<const Vector>& grid,
                             const Eigen::Ref<const Matrix>& z, GoalNetScratch* scratch,
                             Matrix* goals) const {
  const GoalNetArchitecture& a = architecture_;
  if (grid.size() != a.interaction_size) {
    return absl::InvalidArgumentError(absl::StrFormat("goalnet: grid has %d values, expected %d",
                                                      grid.size(), a.interaction_size));
  }
  if (z.rows() != a.latent_size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("goalnet: z has %d rows, expected %d", z.rows(), a.latent_size));
  }
  if (z.cols() > Limits::kMaxGoals) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "goalnet: %d goals requested, more than the limit of %d", z.cols(), Limits::kMaxGoals));
  }
  const Eigen::Index count = z.cols();
  goals->resize(a.goal_size, count);
  if (count == 0) return absl::OkStatus();

  const GoalNetNormalization& n = normalization_;
  scratch->grid = ((grid - n.i_mean).array() / n.i_std.array()).matrix();
  scratch->encoder.resize(weights_.condition_encoder.size());
  const Matrix* in = &scratch->grid;
  for (size_t l = 0; l < weights_.condition_encoder.size(); ++l) {
    nn::Apply(weights_.condition_encoder[l], *in, &scratch->encoder[l]);
    if (l + 1 < weights_.condition_encoder.size()) nn::Activate(a.activation, scratch->encoder[l]);
    in = &scratch->encoder[l];
  }
  const int condition = a.condition_encoder.back();
  scratch->decoder_input.resize(a.DecoderInputs(), count);
  scratch->decoder_input.topRows(a.latent_size) = z;
  scratch->decoder_input.bottomRows(condition) = in->col(0).replicate(1, count);

  scratch->decoder.resize(weights_.decoder.size());
  in = &scratch->decoder_input;
  for (size_t l = 0; l < weights_.decoder.size(); ++l) {
    const bool last = l + 1 == weights_.decoder.size();
    Matrix* out = last ? goals : &scratch->decoder[l];
    nn::Apply(weights_.decoder[l], *in, out);
    if (!last) nn::Activate(a.activation, *out);
    in = out;
  }
  goals->array().colwise() *= n.goal_std.array();
  goals->array().colwise() += n.goal_mean.array();
  return absl::OkStatus();
}

absl::Status GoalNet::SampleGoals(const Eigen::Ref<const Vector>& grid, int count,
                                  base::SeededRandom* random, GoalNetScratch* scratch,
                                  Matrix* goals, float sigma) const {
  SAMP_RETURN_IF_ERROR(ValidateLatentSigma(sigma));
  if (count < 0 || count > Limits::kMaxGoals) {
    return absl::InvalidArgumentError(
        absl::StrFormat("goalnet: count is %d, must be in [0, %d]", count, Limits::kMaxGoals));
  }
  scratch->z.resize(architecture_.latent_size, count);
  for (int g = 0; g < count; ++g) DrawLatent(sigma, random, scratch->z.col(g));
  return Decode(grid, scratch->z, scratch, goals);
}

}  // namespace samp::model
