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
//   `sum_i w[o][i] * in[i]` accumulated in input order i = 0, 1, ... (by
//   input pairs with bf16, below) in one SIMD lane, with the same
//   instructions whatever the batch size, the character's column, the thread
//   split or the memory alignment: results are bit-identical per column
//   (tests/core/model/motion_net_test.cc proves it).
// - The mixture's blend (`sum_k g_k (W_k x + b_k)`, method.md) and the
//   activation are applied to each tile while it is in registers, so the K
//   expert outputs never go to memory.
//
// Instruction set: the kernel exists for x86-64-v2, -v3 and -v4, and for v4
// with AVX512_BF16 (kernel_isa.h), whatever -march the program is built
// with, and each layer is packed for the variant it is built with. Results
// are bit-identical per column within one variant, not across variants. The
// bf16 variant rounds W_k and in to bfloat16 (nearest even) and accumulates
// the products in fp32, two inputs per instruction, in input-pair order;
// b_k, g and the activation are fp32 as in the others: results differ from
// the fp32 variants' by bf16's rounding (kernel_isa.h).
//
// Layout: rows are grouped in blocks of row_block() rows (two SIMD registers
// of the variant: 8, 16 or 32; the last block is zero-padded). Block r of
// expert k is one contiguous panel of 32-bit words, words x row_block(),
// and the panels are stored block-major, expert-minor, which is the order a
// thread walks them. The fp32 variants store one input per word:
// panel[i * row_block() + j] = W_k[r * row_block() + j][i] (words =
// inputs). The bf16 variant stores an input pair p per word, words =
// ceil(inputs / 2): panel[p * row_block() + j] holds bf16(W_k[o][2p]) in its
// low 16 bits and bf16(W_k[o][2p + 1]) (0 past the last input) in its high
// 16 bits, o = r * row_block() + j, so that one register holds 16 rows' pairs
// as VDPBF16PS reads them. Biases are fp32 in every variant. Memory: about
// the size of the weights (half of it with bf16).
//
// Thread safety: immutable after construction; Apply is const and may run
// concurrently on disjoint row-block ranges of the same output.
#ifndef SAMP_CORE_MODEL_PACKED_LAYER_H_
#define SAMP_CORE_MODEL_PACKED_LAYER_H_

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#include "Eigen/Core"
#include "core/model/kernel_isa.h"
#include "core/nn/layers.h"

namespace samp::model {

class PackedLayer {
 public:
  PackedLayer() = default;
  // Packed for `isa`, which this CPU must run (KernelIsaSupported; not
  // checked here: MotionNet checks it where it can say so).
  explicit PackedLayer(const nn::Dense& layer, KernelIsa isa = DefaultKernelIsa());
  explicit PackedLayer(const nn::Mixture& layer, KernelIsa isa = DefaultKernelIsa());

  KernelIsa isa() const { return isa_; }
  int inputs() const { return inputs_; }
  int outputs() const { return outputs_; }
  int experts() const { return experts_; }  // 1 for a dense layer
  int row_blocks() const { return row_blocks_; }
  // Rows per block: two SIMD registers of floats (8 with v2's SSE, 16 with
  // v3's AVX2, 32 with v4's AVX-512, bf16 included).
  int row_block() const;
  // The most batch columns one kernel call holds in registers (6, 6, 12, 12).
  int column_block() const;

  // Floats of per-task scratch that Apply needs for `batch` columns: a
  // running blend and a tile, and with kV4Bf16 the batch's inputs as bf16
  // pairs (ceil(inputs() / 2) per column). [Limit: batch >= 0]
  int64_t ScratchFloats(int batch) const;

  // For every column b < batch and every output row o in row blocks
  // [block_begin, block_end): out[b * ld_out + o] =
  //   activation(sum_k g_kb * (sum_i W_k[o][i] * in[b * ld_in + i] + b_k[o])),
  // with g_kb = gating[b * experts() + k] for a layer built from a
  // Mixture (gating required) and K = 1, g = 1 for one built from a Dense
  // (gating = nullptr); W_k and in rounded to bf16 first with kV4Bf16. Rows
  // of other blocks are not touched. `scratch` holds
  // ScratchFloats(batch) floats (any alignment) and
  // belongs to the calling thread. Preconditions (not checked):
  // 0 <= block_begin <= block_end <= row_blocks(), ld_in >= inputs(),
  // ld_out >= outputs(), `out` does not overlap `in` or `gating`.
  void Apply(const float* in, int64_t ld_in, int batch, const float* gating,
             nn::Activation activation, float* out, int64_t ld_out, int block_begin, int block_end,
             float* scratch) const;

 private:
  // Cache-line aligned storage, so that no SIMD load of a panel straddles
  // two lines.
  template <typename T>
  struct CacheLineAllocator {
    using value_type = T;
    CacheLineAllocator() = default;
    template <typename U>
    CacheLineAllocator(const CacheLineAllocator<U>&) {}
    T* allocate(size_t n) {
      return static_cast<T*>(::operator new (n * sizeof(T), std::align_val_t{64}));
    }
    void deallocate(T* p, size_t) { ::operator delete (p, std::align_val_t{64}); }
    bool operator==(const CacheLineAllocator&) const { return true; }
    bool operator!=(const CacheLineAllocator&) const { return false; }
  };
  using Floats = std::vector<float, CacheLineAllocator<float>>;

  void Pack(const Eigen::Ref<const nn::Matrix>& stacked_weight, const nn::Matrix& biases);

  KernelIsa isa_ = KernelIsa::kV2;
  int inputs_ = 0;
  int outputs_ = 0;
  int experts_ = 0;
  int row_blocks_ = 0;
  Floats panels_;  // see the layout above; with bf16 each float's bits are a bf16 pair
  Floats biases_;  // [block][expert][row_block()]
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_PACKED_LAYER_H_
