// What the libtorch trainers share (training/goal_trainer.cc,
// training/motion_trainer.cc): threads, seeds, the engine's activations in
// torch, tensors to and from core/nn values, errors and atomic files.
// Includes torch: only the trainers' .cc files include this header.
//
// Thread safety: UseThreads is process-wide; the rest are pure functions.
#ifndef SAMP_TRAINING_TORCH_SUPPORT_H_
#define SAMP_TRAINING_TORCH_SUPPORT_H_

#include <torch/torch.h>

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/nn/layers.h"

namespace samp::training::internal {

// A config's list of layer sizes: between `min_layers` and 16 layers, each
// in [1, 16384]. Errors: InvalidArgument naming `field` (and the index).
absl::Status CheckLayerSizes(const std::vector<int>& sizes, const std::string& field,
                             int min_layers);

// torch's intra-op threads and OpenBLAS's (the BLAS under torch's matrix
// products; looked up at run time because libtorch loads it, not us).
// architecture.md: never both above 1.
void UseThreads(int torch_threads, int blas_threads);

// Independent, well-mixed seeds per epoch, so that epoch e's draws do not
// depend on how many draws earlier epochs made.
uint64_t EpochSeed(uint64_t seed, int epoch);

// The engine's hidden-layer activation (core/nn) as torch ops.
torch::Tensor Activated(nn::Activation activation, const torch::Tensor& x);

using Linears = std::vector<std::shared_ptr<torch::nn::LinearImpl>>;
// Registers `sizes.size()` Linear layers under `name` (a ModuleList, so the
// parameters are "<name>.<i>.weight" / ".bias"), appends them to `linears`
// and returns the last layer's output size (`inputs` for none).
int RegisterLinears(torch::nn::Module* module, const char* name, int inputs,
                    const std::vector<int>& sizes, Linears* linears);
// `activation` after every layer but the last, or after every layer with
// `activate_last`.
torch::Tensor RunLinears(const Linears& layers, nn::Activation activation, torch::Tensor x,
                         bool activate_last = false);
// A trained Linear as the engine's layer.
nn::Dense ToDense(const torch::nn::LinearImpl& linear);

// A module's parameters, flattened in registration order (tests compare
// trainers with them).
std::vector<float> FlatParameters(const torch::nn::Module& module);

torch::Tensor ToTensor(const std::vector<float>& values);
nn::Vector ToVector(const std::vector<float>& values);

// c10::Error's what() carries a C++ backtrace; its first line is the reason.
std::string TorchMessage(const std::exception& e);

// Runs `write(partial)` for path + ".partial", then renames it to `path`, so
// a reader never sees half a file. The partial file is removed on failure.
// Errors: Internal naming the path.
absl::Status WriteAtomically(const std::string& path,
                             const std::function<absl::Status(const std::string&)>& write);

// A text file written atomically: `write` fills the stream.
absl::Status WriteTextAtomically(const std::string& path,
                                 const std::function<void(std::ostream&)>& write);

// Trainer checkpoints (torch::save archives): the module, the optimiser,
// the epochs done, the loss history (one row of `columns` numbers per epoch)
// and the config key (what must agree for a resume). Written atomically.
// Errors: Internal naming the path.
absl::Status SaveCheckpoint(const std::string& path, const torch::nn::Module& module,
                            const torch::optim::Optimizer& optimizer, int epochs_done,
                            const std::vector<std::vector<double>>& history, int columns,
                            const std::string& config_key);
// Restores `module` and `optimizer` and returns the history (its row count
// is the epochs done). Errors: NotFound without the file; FailedPrecondition
// for another config key (both named); DataLoss for a damaged archive.
absl::StatusOr<std::vector<std::vector<double>>> LoadCheckpoint(const std::string& path,
                                                                const std::string& config_key,
                                                                int columns,
                                                                torch::nn::Module* module,
                                                                torch::optim::Optimizer* optimizer);

}  // namespace samp::training::internal

#endif  // SAMP_TRAINING_TORCH_SUPPORT_H_
