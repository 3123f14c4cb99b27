// Shared by MotionNet and GoalNet: moving layers in and out of safetensors
// files (docs/weights.md, "MotionNet and GoalNet weight files"), reading the
// metadata strings strictly, and random initialisation for tests and
// benchmarks. Errors are InvalidArgument (or FailedPrecondition for a file
// made for another feature layout) naming the tensor or metadata key.
//
// Tensor conventions (PyTorch's, so that a trainer's state dict maps 1:1):
// a dense weight is [outputs, inputs] and its bias [outputs]; a mixture's
// weights are [experts, outputs, inputs] and its biases [experts, outputs];
// a vector is [size].
//
// Thread safety: free functions.
#ifndef SAMP_CORE_MODEL_NETWORK_TENSORS_H_
#define SAMP_CORE_MODEL_NETWORK_TENSORS_H_

#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "core/base/seeded_random.h"
#include "core/nn/layers.h"
#include "core/nn/safetensors.h"

namespace samp::model::internal {

// ---- Writing (the names become "<name>.weight" / "<name>.bias").
void PutDense(const std::string& name, const nn::Dense& layer, nn::TensorFile* file);
void PutMixture(const std::string& name, const nn::Mixture& layer, nn::TensorFile* file);
void PutVector(const std::string& name, const nn::Vector& values, nn::TensorFile* file);

// ---- Reading. Each Take* marks the tensors it read in `*used` so that the
// caller can refuse tensors that belong to no layer (RejectUnused).
absl::StatusOr<nn::Dense> TakeDense(const nn::TensorFile& file, const std::string& name,
                                    int outputs, int inputs, std::set<std::string>* used);
absl::StatusOr<nn::Mixture> TakeMixture(const nn::TensorFile& file, const std::string& name,
                                        int experts, int outputs, int inputs,
                                        std::set<std::string>* used);
absl::StatusOr<nn::Vector> TakeVector(const nn::TensorFile& file, const std::string& name, int size,
                                      std::set<std::string>* used);
absl::Status RejectUnused(const nn::TensorFile& file, const std::set<std::string>& used,
                          const std::string& what);

// ---- Metadata.
absl::StatusOr<std::string> GetString(const nn::TensorFile& file, const std::string& key);
// A decimal integer in [min, max].
absl::StatusOr<int> GetInt(const nn::TensorFile& file, const std::string& key, int min, int max);
// A comma-separated list of decimal integers, each in [min, max]; the empty
// string is the empty list.
absl::StatusOr<std::vector<int>> GetSizes(const nn::TensorFile& file, const std::string& key,
                                          int min, int max);
absl::StatusOr<nn::Activation> GetActivation(const nn::TensorFile& file, const std::string& key);
// OK when metadata `key` is exactly `expected`.
absl::Status Expect(const nn::TensorFile& file, const std::string& key,
                    const std::string& expected);
std::string JoinSizes(const std::vector<int>& sizes);

// `Net::FromTensorFile` of the safetensors file at `path`, its errors
// prefixed with the path (the networks' Load).
template <typename Net>
absl::StatusOr<std::unique_ptr<const Net>> LoadNetwork(const std::string& path,
                                                       const nn::TensorFileLimits& limits) {
  absl::StatusOr<nn::TensorFile> file = nn::ReadSafetensors(path, limits);
  if (!file.ok()) return file.status();
  absl::StatusOr<std::unique_ptr<const Net>> net = Net::FromTensorFile(*file);
  if (!net.ok()) {
    return absl::Status(net.status().code(), absl::StrCat(path, ": ", net.status().message()));
  }
  return net;
}

// Writes layout_hash, layout_version, layout_identity, layout_motion_size,
// layout_interaction_size and layout_goal_size (core/model/feature_layout.h).
void PutLayout(nn::TensorFile* file);
// The file's layout against this build's: FailedPrecondition naming both
// hashes (or the differing field) when it was made for another layout.
absl::Status CheckLayout(const nn::TensorFile& file, const std::string& what);

// ---- Architecture fields: "<what> architecture: <field> is ..., must be ...".
absl::Status CheckSize(const char* what, const std::string& field, int value, int min, int max);
// Between min_layers and max_layers entries, each in [1, max_size].
absl::Status CheckLayerSizes(const char* what, const char* field, const std::vector<int>& sizes,
                             int min_layers, int max_layers, int max_size);

// ---- Validation of in-memory layers: shapes, finite values.
absl::Status CheckDense(const nn::Dense& layer, const std::string& name, int outputs, int inputs);
absl::Status CheckMixture(const nn::Mixture& layer, const std::string& name, int experts,
                          int outputs, int inputs);
// `values` has `size` finite entries; for a deviation also >= 0.
absl::Status CheckStats(const nn::Vector& values, const std::string& name, int size,
                        bool is_stddev);
// A deviation below kMinStddev (0 included) becomes 1: the datasets' rule
// (core/model/dataset.h), so a constant feature is not amplified noise.
nn::Vector EffectiveStddev(const nn::Vector& stddev);

// ---- Random initialisation (tests and benchmarks).
// Weights U(-a, a) with a = sqrt(6 / (inputs + outputs)) (Glorot), biases
// U(-0.1, 0.1).
nn::Dense RandomDense(int outputs, int inputs, base::SeededRandom* random);
// Expert weights U(-a, a) with a = sqrt(6 / (inputs * outputs)), the
// authors' initialisation (method.md); biases U(-0.1, 0.1).
nn::Mixture RandomMixture(int experts, int outputs, int inputs, base::SeededRandom* random);
// Means U(-1, 1), deviations U(0.5, 2): statistics a test can see the
// effect of.
void RandomStats(int size, base::SeededRandom* random, nn::Vector* mean, nn::Vector* stddev);

}  // namespace samp::model::internal

#endif  // SAMP_CORE_MODEL_NETWORK_TENSORS_H_
