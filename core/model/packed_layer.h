// The neural engine's matrix kernel: a dense or mixture-of-experts layer
// whose weights were rearranged once, at load time, into the order the
// kernel reads them.
//
// Why not core/nn's Eigen products on the hot path:
// - Eigen packs (copies) the whole weight matrix on every product. With the
//   weights packed once, a batch of 1 streams each weight from memory exactly
//   once and a batch of 128 spends its time in the multiply-adds.
// - Eigen switches between a matrix-vector kernel (1 column) and blocked
//   matrix products whose summation order depends on the thread count, so a
//   character's result would depend on its batch. Here every output is
//   `sum_i w[o][i] * in[i]` accumulated in input order i = 0, 1, ... in one
//   SIMD lane, with the same instructions whatever the batch size, the
//   character's column, the thread split or the memory alignment: results are
//   bit-identical per column (tests/core/model/motion_net_test.cc proves it).
// - The mixture's blend (`sum_k g_k (W_k x + b_k)`, method.md) and the
//   activation are applied to each tile while it is in registers, so the K
//   expert outputs never go to memory.
//
// Layout: rows are grouped in blocks of kRowBlock (two SIMD registers; the
// last block is zero-padded). Block r of expert k is one contiguous panel of
// inputs x kRowBlock floats, panel[i * kRowBlock + j] = W_k[r * kRowBlock + j][i],
// and the panels are stored block-major, expert-minor, which is the order a
// thread walks them. Memory: about the size of the weights.
//
// Thread safety: immutable after construction; Apply is const and may run
// concurrently on disjoint row-block ranges of the same output.
#ifndef SAMP_CORE_MODEL_PACKED_LAYER_H_
#define SAMP_CORE_MODEL_PACKED_LAYER_H_

#include <cstdint>
#include <vector>

#include "Eigen/Core"
#include "core/nn/layers.h"

namespace samp::model {

class PackedLayer {
 public:
  // Rows per block: two SIMD registers of floats (32 with AVX-512, 16 with
  // AVX2, 8 with SSE).
  static const int kRowBlock;
  // The most batch columns one kernel call holds in registers.
  static const int kColumnBlock;

  PackedLayer() = default;
  explicit PackedLayer(const nn::Dense& layer);
  explicit PackedLayer(const nn::Mixture& layer);

  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  int experts() const { return experts_; }  // 1 for a dense layer
  int row_blocks() const { return row_blocks_; }

  // Floats of per-task scratch that Apply needs for `batch` columns.
  static int64_t ScratchFloats(int batch);

  // For every column b < batch and every output row o in row blocks
  // [block_begin, block_end): out[b * ld_out + o] =
  //   activation(sum_k g_kb * (sum_i W_k[o][i] * in[b * ld_in + i] + b_k[o])),
  // with g_kb = gating[b * experts() + k] for a layer built from a
  // Mixture (gating required) and K = 1, g = 1 for one built from a Dense
  // (gating = nullptr). Rows of other blocks are not
  // touched. `scratch` holds ScratchFloats(batch) floats (any alignment) and
  // belongs to the calling thread. Preconditions (not checked):
  // 0 <= block_begin <= block_end <= row_blocks(), ld_in >= inputs(),
  // ld_out >= outputs(), `out` does not overlap `in` or `gating`.
  void Apply(const float* in, int64_t ld_in, int batch, const float* gating,
             nn::Activation activation, float* out, int64_t ld_out, int block_begin, int block_end,
             float* scratch) const;

 private:
  void Pack(const Eigen::Ref<const nn::Matrix>& stacked_weight, const nn::Matrix& biases);

  int inputs_ = 0;
  int outputs_ = 0;
  int experts_ = 0;
  int row_blocks_ = 0;
  std::vector<float, Eigen::aligned_allocator<float>> panels_;  // see the layout above
  std::vector<float, Eigen::aligned_allocator<float>> biases_;  // [block][expert][kRowBlock]
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_PACKED_LAYER_H_
