// Private to core/model: the interface between PackedLayer and the four
// compilations of kernel_impl.cc (one per KernelIsa, each with its own
// -march and its own namespace).
//
// Why this header holds only plain declarations: a translation unit built
// with -march=x86-64-v4 may emit an out-of-line copy of any inline function
// it uses (an Eigen packet function, std::min, a member defined in a class),
// and the linker keeps one copy of each inline function for the whole
// program, possibly the AVX-512 one, which the portable code would then call
// on a CPU without AVX-512. So the kernel TUs include nothing but this header
// and <immintrin.h> (whose intrinsics are always inlined and never emitted),
// keep their helpers in an anonymous namespace, and export only the
// functions below, whose names differ per variant.
#ifndef SAMP_CORE_MODEL_KERNEL_VARIANTS_H_
#define SAMP_CORE_MODEL_KERNEL_VARIANTS_H_

#include <stdint.h>

namespace samp::model::kernel {

// A packed layer as the kernel reads it (packed_layer.h's layout with
// kRowBlock = `row_block`). `panels` and `biases` need no alignment.
struct LayerView {
  const float* panels;  // 32-bit words: floats, or bf16 pairs (inputs_per_word 2)
  const float* biases;
  int inputs;
  int outputs;
  int experts;
};

// nn::Activation's values, repeated here so the kernel TUs need not include
// core/nn (whose headers hold inline functions and Eigen).
enum ActivationCode : int { kLinearCode = 0, kReluCode = 1, kEluCode = 2 };

// PackedLayer::Apply for one variant; the same contract.
using ApplyFunction = void (*)(const LayerView& layer, const float* in, int64_t ld_in, int batch,
                               const float* gating, int activation, float* out, int64_t ld_out,
                               int block_begin, int block_end, float* scratch);

struct Variant {
  int row_block;     // rows per block: two SIMD registers
  int column_block;  // batch columns one kernel call holds in registers
  // Inputs per 32-bit panel word: 1 (a float) or 2 (a bf16 pair, the even
  // input in the low half; an odd last input paired with 0).
  int inputs_per_word;
  ApplyFunction apply;
};

// The most any variant needs for its blend and tile (ScratchFloats uses the
// bound for all). A variant with inputs_per_word 2 also keeps the batch's
// inputs there as bf16 pairs, after the tile: (inputs + 1) / 2 words per
// column.
constexpr int kMaxRowBlock = 32;
constexpr int kMaxColumnBlock = 12;
constexpr int kScratchAlignment = 64;  // bytes; the kernels align their scratch themselves

// Each defined in kernel_impl.cc compiled with the matching -march.
namespace v2 {
Variant Describe();
}
namespace v3 {
Variant Describe();
}
namespace v4 {
Variant Describe();
}
namespace bf16 {  // -march=x86-64-v4 -mavx512bf16
Variant Describe();
}

}  // namespace samp::model::kernel

#endif  // SAMP_CORE_MODEL_KERNEL_VARIANTS_H_
