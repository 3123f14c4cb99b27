// libtorch evaluating the same MotionNet / GoalNet weights as core/model,
// written independently from method.md with torch's own operators: the
// reference our decoder is checked against (motion_net_torch_test.cc) and
// the competitor it is timed against (bench/motion_net_bench.cc).
//
// The mixture is evaluated in its best form for torch: one addmm for all
// experts of the whole batch (weights stacked, bias included), then each
// character's K outputs blended by its gating weights with one bmm.
//
// Built only where libtorch is installed; torch's headers stay inside
// torch_reference.cc. Batches are core/nn's column-major matrices, which
// torch reads without copying as row-major batch x features.
//
// Thread safety: an object belongs to one thread; ConfigureTorchThreads is
// process-wide.
#ifndef SAMP_TESTS_CORE_MODEL_TORCH_REFERENCE_H_
#define SAMP_TESTS_CORE_MODEL_TORCH_REFERENCE_H_

#include <memory>
#include <string>

#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/nn/layers.h"

namespace samp::model::torch_reference {

// Sets libtorch's intra-op threads and OpenBLAS's threads (the BLAS under
// torch's matrix products). architecture.md: never both above 1. Returns a
// description, e.g. "torch 1 thread(s), OpenBLAS 2 thread(s) (SkylakeX)".
std::string ConfigureTorchThreads(int torch_threads, int blas_threads);

class TorchMotionNet {
 public:
  // Copies the network's weights and statistics into torch tensors.
  explicit TorchMotionNet(const MotionNet& net);
  ~TorchMotionNet();
  TorchMotionNet(const TorchMotionNet&) = delete;
  TorchMotionNet& operator=(const TorchMotionNet&) = delete;

  // MotionNet::Evaluate's contract (shapes are the caller's to get right),
  // under torch::NoGradGuard. y_raw is resized to state_size x batch.
  void Evaluate(const nn::Matrix& x_raw, const nn::Matrix& i_raw, const nn::Matrix& z,
                nn::Matrix* y_raw);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class TorchGoalNet {
 public:
  explicit TorchGoalNet(const GoalNet& net);
  ~TorchGoalNet();
  TorchGoalNet(const TorchGoalNet&) = delete;
  TorchGoalNet& operator=(const TorchGoalNet&) = delete;

  // GoalNet::Decode's contract.
  void Decode(const nn::Vector& grid, const nn::Matrix& z, nn::Matrix* goals);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace samp::model::torch_reference

#endif  // SAMP_TESTS_CORE_MODEL_TORCH_REFERENCE_H_
