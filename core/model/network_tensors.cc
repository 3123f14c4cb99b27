#include "core/model/network_tensors.h"

#include <cmath>
#include <utility>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/model/dataset.h"
#include "core/model/feature_layout.h"

namespace samp::model::internal {
namespace {

using L = FeatureLayout;

std::string ShapeString(const std::vector<int64_t>& shape) {
  return absl::StrCat("[", absl::StrJoin(shape, ", "), "]");
}

absl::StatusOr<const nn::Tensor*> Take(const nn::TensorFile& file, const std::string& name,
                                       const std::vector<int64_t>& shape,
                                       std::set<std::string>* used) {
  const auto it = file.tensors.find(name);
  if (it == file.tensors.end()) {
    return absl::InvalidArgumentError(absl::StrFormat("tensor \"%s\" is missing", name));
  }
  if (it->second.shape != shape) {
    return absl::InvalidArgumentError(absl::StrFormat("tensor \"%s\" has shape %s, expected %s",
                                                      name, ShapeString(it->second.shape),
                                                      ShapeString(shape)));
  }
  // DecodeSafetensors guarantees values.size() == product(shape) and finite
  // values; checked again because a TensorFile can also be built in memory.
  for (size_t j = 0; j < it->second.values.size(); ++j) {
    if (!std::isfinite(it->second.values[j])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("tensor \"%s\": value %d is not finite", name, j));
    }
  }
  used->insert(name);
  return &it->second;
}

nn::Tensor ToTensor(std::vector<int64_t> shape, std::vector<float> values) {
  nn::Tensor tensor;
  tensor.shape = std::move(shape);
  tensor.values = std::move(values);
  return tensor;
}

absl::Status CheckFinite(const nn::Matrix& m, const std::string& name) {
  for (Eigen::Index c = 0; c < m.cols(); ++c) {
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      if (!std::isfinite(m(r, c))) {
        return absl::InvalidArgumentError(
            absl::StrFormat("%s: value (%d, %d) is not finite", name, r, c));
      }
    }
  }
  return absl::OkStatus();
}

absl::Status CheckRowsCols(const nn::Matrix& m, const std::string& name, int64_t rows,
                           int64_t cols) {
  if (m.rows() != rows || m.cols() != cols) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s is %d x %d, expected %d x %d", name, m.rows(), m.cols(), rows, cols));
  }
  return CheckFinite(m, name);
}

float Uniform(base::SeededRandom* random, float bound) { return random->Uniform(-bound, bound); }

}  // namespace

void PutDense(const std::string& name, const nn::Dense& layer, nn::TensorFile* file) {
  const int outputs = layer.outputs();
  const int inputs = layer.inputs();
  std::vector<float> weight(static_cast<size_t>(outputs) * inputs);
  for (int o = 0; o < outputs; ++o) {
    for (int i = 0; i < inputs; ++i)
      weight[static_cast<size_t>(o) * inputs + i] = layer.weight(o, i);
  }
  file->tensors[name + ".weight"] = ToTensor({outputs, inputs}, std::move(weight));
  file->tensors[name + ".bias"] =
      ToTensor({outputs}, std::vector<float>(layer.bias.data(), layer.bias.data() + outputs));
}

void PutMixture(const std::string& name, const nn::Mixture& layer, nn::TensorFile* file) {
  const int experts = layer.experts();
  const int outputs = layer.outputs();
  const int inputs = layer.inputs();
  std::vector<float> weight(static_cast<size_t>(experts) * outputs * inputs);
  std::vector<float> bias(static_cast<size_t>(experts) * outputs);
  for (int k = 0; k < experts; ++k) {
    for (int o = 0; o < outputs; ++o) {
      const size_t row = static_cast<size_t>(k) * outputs + o;
      for (int i = 0; i < inputs; ++i) {
        weight[row * inputs + i] = layer.stacked_weight(static_cast<Eigen::Index>(row), i);
      }
      bias[row] = layer.biases(o, k);
    }
  }
  file->tensors[name + ".weight"] = ToTensor({experts, outputs, inputs}, std::move(weight));
  file->tensors[name + ".bias"] = ToTensor({experts, outputs}, std::move(bias));
}

void PutVector(const std::string& name, const nn::Vector& values, nn::TensorFile* file) {
  file->tensors[name] =
      ToTensor({values.size()}, std::vector<float>(values.data(), values.data() + values.size()));
}

absl::StatusOr<nn::Dense> TakeDense(const nn::TensorFile& file, const std::string& name,
                                    int outputs, int inputs, std::set<std::string>* used) {
  auto weight = Take(file, name + ".weight", {outputs, inputs}, used);
  if (!weight.ok()) return weight.status();
  auto bias = Take(file, name + ".bias", {outputs}, used);
  if (!bias.ok()) return bias.status();
  nn::Dense layer;
  // Row-major [outputs, inputs] onto the column-major Matrix.
  layer.weight =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          (*weight)->values.data(), outputs, inputs);
  layer.bias = Eigen::Map<const nn::Vector>((*bias)->values.data(), outputs);
  return layer;
}

absl::StatusOr<nn::Mixture> TakeMixture(const nn::TensorFile& file, const std::string& name,
                                        int experts, int outputs, int inputs,
                                        std::set<std::string>* used) {
  auto weight = Take(file, name + ".weight", {experts, outputs, inputs}, used);
  if (!weight.ok()) return weight.status();
  auto bias = Take(file, name + ".bias", {experts, outputs}, used);
  if (!bias.ok()) return bias.status();
  nn::Mixture layer;
  // [experts, outputs, inputs] in C order is (experts * outputs) x inputs
  // row-major: expert k's rows are k * outputs + o, as stacked_weight wants.
  layer.stacked_weight =
      Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
          (*weight)->values.data(), static_cast<Eigen::Index>(experts) * outputs, inputs);
  // [experts, outputs] row-major is outputs x experts column-major.
  layer.biases = Eigen::Map<const nn::Matrix>((*bias)->values.data(), outputs, experts);
  return layer;
}

absl::StatusOr<nn::Vector> TakeVector(const nn::TensorFile& file, const std::string& name, int size,
                                      std::set<std::string>* used) {
  auto tensor = Take(file, name, {size}, used);
  if (!tensor.ok()) return tensor.status();
  return nn::Vector(Eigen::Map<const nn::Vector>((*tensor)->values.data(), size));
}

absl::Status RejectUnused(const nn::TensorFile& file, const std::set<std::string>& used,
                          const std::string& what) {
  for (const auto& [name, tensor] : file.tensors) {
    if (used.count(name) == 0) {
      return absl::InvalidArgumentError(
          absl::StrFormat("tensor \"%s\" is not part of the %s architecture", name, what));
    }
  }
  return absl::OkStatus();
}

absl::StatusOr<std::string> GetString(const nn::TensorFile& file, const std::string& key) {
  const auto it = file.metadata.find(key);
  if (it == file.metadata.end()) {
    return absl::InvalidArgumentError(absl::StrFormat("metadata \"%s\" is missing", key));
  }
  return it->second;
}

absl::StatusOr<int> GetInt(const nn::TensorFile& file, const std::string& key, int min, int max) {
  auto text = GetString(file, key);
  if (!text.ok()) return text.status();
  int value = 0;
  if (!absl::SimpleAtoi(*text, &value) || value < min || value > max ||
      *text != absl::StrCat(value)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "metadata \"%s\" is \"%s\", expected an integer in [%d, %d]", key, *text, min, max));
  }
  return value;
}

absl::StatusOr<std::vector<int>> GetSizes(const nn::TensorFile& file, const std::string& key,
                                          int min, int max) {
  auto text = GetString(file, key);
  if (!text.ok()) return text.status();
  std::vector<int> sizes;
  if (text->empty()) return sizes;
  for (absl::string_view part : absl::StrSplit(*text, ',')) {
    int value = 0;
    if (!absl::SimpleAtoi(part, &value) || value < min || value > max ||
        part != absl::StrCat(value)) {
      return absl::InvalidArgumentError(absl::StrFormat(
          "metadata \"%s\" is \"%s\", expected comma-separated integers in [%d, %d]", key, *text,
          min, max));
    }
    sizes.push_back(value);
  }
  return sizes;
}

absl::StatusOr<nn::Activation> GetActivation(const nn::TensorFile& file, const std::string& key) {
  auto text = GetString(file, key);
  if (!text.ok()) return text.status();
  auto activation = nn::ParseActivation(*text);
  if (!activation.ok()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("metadata \"%s\": %s", key, activation.status().message()));
  }
  return *activation;
}

absl::Status Expect(const nn::TensorFile& file, const std::string& key,
                    const std::string& expected) {
  auto text = GetString(file, key);
  if (!text.ok()) return text.status();
  if (*text != expected) {
    return absl::InvalidArgumentError(
        absl::StrFormat("metadata \"%s\" is \"%s\", expected \"%s\"", key, *text, expected));
  }
  return absl::OkStatus();
}

std::string JoinSizes(const std::vector<int>& sizes) { return absl::StrJoin(sizes, ","); }

void PutLayout(nn::TensorFile* file) {
  file->metadata["layout_hash"] = absl::StrFormat("%016x", LayoutHash());
  file->metadata["layout_version"] = absl::StrCat(L::kVersion);
  file->metadata["layout_identity"] = LayoutIdentity();
  file->metadata["layout_motion_size"] = absl::StrCat(L::kMotionSize);
  file->metadata["layout_interaction_size"] = absl::StrCat(L::kInteractionSize);
  file->metadata["layout_goal_size"] = absl::StrCat(L::kGoalNetGoalSize);
}

absl::Status CheckLayout(const nn::TensorFile& file, const std::string& what) {
  auto hash_text = GetString(file, "layout_hash");
  if (!hash_text.ok()) return hash_text.status();
  uint64_t hash = 0;
  if (hash_text->size() != 16 || !absl::SimpleHexAtoi(*hash_text, &hash)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "metadata \"layout_hash\" is \"%s\", expected 16 hexadecimal digits", *hash_text));
  }
  if (absl::Status status = CheckLayoutHash(hash, what); !status.ok()) return status;
  // The hash matched: the remaining fields can only differ in a file edited
  // by hand, but they are what a reader of the file sees, so they must agree.
  auto identity = GetString(file, "layout_identity");
  if (!identity.ok()) return identity.status();
  if (absl::Status status = CheckLayoutIdentity(*identity, what); !status.ok()) return status;
  for (const auto& [key, value] : {std::pair<const char*, int>{"layout_version", L::kVersion},
                                   {"layout_motion_size", L::kMotionSize},
                                   {"layout_interaction_size", L::kInteractionSize},
                                   {"layout_goal_size", L::kGoalNetGoalSize}}) {
    if (absl::Status status = Expect(file, key, absl::StrCat(value)); !status.ok()) {
      return absl::FailedPreconditionError(absl::StrCat(what, ": ", status.message()));
    }
  }
  return absl::OkStatus();
}

absl::Status CheckSize(const char* what, const std::string& field, int value, int min, int max) {
  if (value < min || value > max) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "%s architecture: %s is %d, must be in [%d, %d]", what, field, value, min, max));
  }
  return absl::OkStatus();
}

absl::Status CheckLayerSizes(const char* what, const char* field, const std::vector<int>& sizes,
                             int min_layers, int max_layers, int max_size) {
  const int layers = static_cast<int>(sizes.size());
  if (layers < min_layers || layers > max_layers) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s architecture: %s has %d layers, must have %d to %d", what, field,
                        layers, min_layers, max_layers));
  }
  for (int l = 0; l < layers; ++l) {
    if (absl::Status s =
            CheckSize(what, absl::StrFormat("%s[%d]", field, l), sizes[l], 1, max_size);
        !s.ok()) {
      return s;
    }
  }
  return absl::OkStatus();
}

absl::Status CheckDense(const nn::Dense& layer, const std::string& name, int outputs, int inputs) {
  if (absl::Status s = CheckRowsCols(layer.weight, name + ".weight", outputs, inputs); !s.ok()) {
    return s;
  }
  return CheckRowsCols(layer.bias, name + ".bias", outputs, 1);
}

absl::Status CheckMixture(const nn::Mixture& layer, const std::string& name, int experts,
                          int outputs, int inputs) {
  if (absl::Status s = CheckRowsCols(layer.stacked_weight, name + ".weight",
                                     static_cast<int64_t>(experts) * outputs, inputs);
      !s.ok()) {
    return s;
  }
  return CheckRowsCols(layer.biases, name + ".bias", outputs, experts);
}

absl::Status CheckStats(const nn::Vector& values, const std::string& name, int size,
                        bool is_stddev) {
  if (values.size() != size) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s has %d values, expected %d", name, values.size(), size));
  }
  for (Eigen::Index j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j]) || (is_stddev && values[j] < 0.0f)) {
      return absl::InvalidArgumentError(absl::StrFormat("%s[%d] is %g, expected a finite%s value",
                                                        name, j, values[j],
                                                        is_stddev ? " non-negative" : ""));
    }
  }
  return absl::OkStatus();
}

nn::Vector EffectiveStddev(const nn::Vector& stddev) {
  return (stddev.array() < kMinStddev).select(nn::Vector::Ones(stddev.size()), stddev);
}

nn::Dense RandomDense(int outputs, int inputs, base::SeededRandom* random) {
  const float bound = std::sqrt(6.0f / static_cast<float>(inputs + outputs));
  nn::Dense layer;
  layer.weight.resize(outputs, inputs);
  for (int i = 0; i < inputs; ++i) {
    for (int o = 0; o < outputs; ++o) layer.weight(o, i) = Uniform(random, bound);
  }
  layer.bias.resize(outputs);
  for (int o = 0; o < outputs; ++o) layer.bias[o] = Uniform(random, 0.1f);
  return layer;
}

nn::Mixture RandomMixture(int experts, int outputs, int inputs, base::SeededRandom* random) {
  const float bound = std::sqrt(6.0f / (static_cast<float>(inputs) * static_cast<float>(outputs)));
  nn::Mixture layer;
  layer.stacked_weight.resize(static_cast<Eigen::Index>(experts) * outputs, inputs);
  for (int i = 0; i < inputs; ++i) {
    for (Eigen::Index r = 0; r < layer.stacked_weight.rows(); ++r) {
      layer.stacked_weight(r, i) = Uniform(random, bound);
    }
  }
  layer.biases.resize(outputs, experts);
  for (int k = 0; k < experts; ++k) {
    for (int o = 0; o < outputs; ++o) layer.biases(o, k) = Uniform(random, 0.1f);
  }
  return layer;
}

void RandomStats(int size, base::SeededRandom* random, nn::Vector* mean, nn::Vector* stddev) {
  mean->resize(size);
  stddev->resize(size);
  for (int j = 0; j < size; ++j) {
    (*mean)[j] = random->Uniform(-1.0f, 1.0f);
    (*stddev)[j] = random->Uniform(0.5f, 2.0f);
  }
}

}  // namespace samp::model::internal
