// The packed kernel, compiled once per KernelIsa (core/model/CMakeLists.txt):
// with -march=x86-64-v2, -v3, -v4 and -v4 -mavx512bf16, SAMP_KERNEL_NAMESPACE
// set to v2, v3, v4 and bf16, and -ffp-contract=off so that the compiler
// fuses no multiply and add by itself (the FMAs and bf16 dot products below
// are the only ones, the same in every column). The bf16 compilation differs
// only in the weights' and inputs' type and the instruction that multiplies
// them (Kernel and ToBf16Pairs below); the blend, the bias and the
// activations are this file's fp32 code, as in v4.
//
// Nothing here may be an inline function shared with the rest of the
// program (kernel_variants.h says why): no Eigen, no std::, no library
// header but <immintrin.h>; helpers live in the anonymous namespace.
// GCC 12 reports the "undefined" source registers inside its own AVX-512
// min/max intrinsics as maybe uninitialised; they are not read.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <immintrin.h>

#include "core/model/kernel_variants.h"

#ifndef SAMP_KERNEL_NAMESPACE
#error "kernel_impl.cc is compiled with -DSAMP_KERNEL_NAMESPACE=v2|v3|v4|bf16"
#endif

namespace samp::model::kernel::SAMP_KERNEL_NAMESPACE {
namespace {

// One SIMD register of floats and the handful of operations the kernel uses.
#if defined(__AVX512F__)
using Packet = __m512;
using IntPacket = __m512i;
constexpr int kPacket = 16;
// 32 vector registers: 2 x 12 accumulators, 2 weights, 1 broadcast input.
constexpr int kColumns = 12;
inline Packet Load(const float* p) { return _mm512_loadu_ps(p); }
inline Packet LoadAligned(const float* p) { return _mm512_load_ps(p); }
inline void StoreAligned(float* p, Packet v) { _mm512_store_ps(p, v); }
inline void Store(float* p, Packet v) { _mm512_storeu_ps(p, v); }
inline Packet Set1(float x) { return _mm512_set1_ps(x); }
inline Packet Add(Packet a, Packet b) { return _mm512_add_ps(a, b); }
inline Packet Sub(Packet a, Packet b) { return _mm512_sub_ps(a, b); }
inline Packet Mul(Packet a, Packet b) { return _mm512_mul_ps(a, b); }
inline Packet MulAdd(Packet a, Packet b, Packet c) { return _mm512_fmadd_ps(a, b, c); }
inline Packet Max(Packet a, Packet b) { return _mm512_max_ps(a, b); }
inline Packet Min(Packet a, Packet b) { return _mm512_min_ps(a, b); }
inline IntPacket RoundToInt(Packet v) { return _mm512_cvtps_epi32(v); }
inline Packet ToFloat(IntPacket v) { return _mm512_cvtepi32_ps(v); }
// 2^k for integer k in the normal range, built from its exponent bits.
inline Packet Pow2(IntPacket k) {
  return _mm512_castsi512_ps(_mm512_slli_epi32(_mm512_add_epi32(k, _mm512_set1_epi32(127)), 23));
}
#elif defined(__AVX2__) && defined(__FMA__)
using Packet = __m256;
using IntPacket = __m256i;
constexpr int kPacket = 8;
// 16 vector registers: 2 x 6 accumulators, 2 weights, 1 broadcast input.
constexpr int kColumns = 6;
inline Packet Load(const float* p) { return _mm256_loadu_ps(p); }
inline Packet LoadAligned(const float* p) { return _mm256_load_ps(p); }
inline void StoreAligned(float* p, Packet v) { _mm256_store_ps(p, v); }
inline void Store(float* p, Packet v) { _mm256_storeu_ps(p, v); }
inline Packet Set1(float x) { return _mm256_set1_ps(x); }
inline Packet Add(Packet a, Packet b) { return _mm256_add_ps(a, b); }
inline Packet Sub(Packet a, Packet b) { return _mm256_sub_ps(a, b); }
inline Packet Mul(Packet a, Packet b) { return _mm256_mul_ps(a, b); }
inline Packet MulAdd(Packet a, Packet b, Packet c) { return _mm256_fmadd_ps(a, b, c); }
inline Packet Max(Packet a, Packet b) { return _mm256_max_ps(a, b); }
inline Packet Min(Packet a, Packet b) { return _mm256_min_ps(a, b); }
inline IntPacket RoundToInt(Packet v) { return _mm256_cvtps_epi32(v); }
inline Packet ToFloat(IntPacket v) { return _mm256_cvtepi32_ps(v); }
inline Packet Pow2(IntPacket k) {
  return _mm256_castsi256_ps(_mm256_slli_epi32(_mm256_add_epi32(k, _mm256_set1_epi32(127)), 23));
}
#elif defined(__SSE4_1__)
using Packet = __m128;
using IntPacket = __m128i;
constexpr int kPacket = 4;
constexpr int kColumns = 6;
inline Packet Load(const float* p) { return _mm_loadu_ps(p); }
inline Packet LoadAligned(const float* p) { return _mm_load_ps(p); }
inline void StoreAligned(float* p, Packet v) { _mm_store_ps(p, v); }
inline void Store(float* p, Packet v) { _mm_storeu_ps(p, v); }
inline Packet Set1(float x) { return _mm_set1_ps(x); }
inline Packet Add(Packet a, Packet b) { return _mm_add_ps(a, b); }
inline Packet Sub(Packet a, Packet b) { return _mm_sub_ps(a, b); }
inline Packet Mul(Packet a, Packet b) { return _mm_mul_ps(a, b); }
// No FMA before x86-64-v3: the product is rounded, then added.
inline Packet MulAdd(Packet a, Packet b, Packet c) { return _mm_add_ps(_mm_mul_ps(a, b), c); }
inline Packet Max(Packet a, Packet b) { return _mm_max_ps(a, b); }
inline Packet Min(Packet a, Packet b) { return _mm_min_ps(a, b); }
inline IntPacket RoundToInt(Packet v) { return _mm_cvtps_epi32(v); }
inline Packet ToFloat(IntPacket v) { return _mm_cvtepi32_ps(v); }
inline Packet Pow2(IntPacket k) {
  return _mm_castsi128_ps(_mm_slli_epi32(_mm_add_epi32(k, _mm_set1_epi32(127)), 23));
}
#else
#error "kernel_impl.cc needs at least SSE4.1 (x86-64-v2)"
#endif

constexpr int kRows = 2 * kPacket;  // the row block
static_assert(2 * kColumns + 3 <= (kPacket == 16 ? 32 : 16), "the tile must fit the registers");
static_assert(kRows <= kMaxRowBlock && kColumns <= kMaxColumnBlock, "scratch bound too small");

#if defined(__AVX512BF16__)
// A panel word and a kernel input are a bf16 pair (packed_layer.h's layout):
// VDPBF16PS multiplies the pairs' halves and adds both products to the fp32
// lane (rounding to nearest even, denormal inputs and results as zero,
// whatever MXCSR says), so one instruction covers two inputs of 16 rows.
using Word = int32_t;
using WeightPacket = __m512bh;
constexpr int kInputsPerWord = 2;
inline WeightPacket LoadWeights(const float* p) { return (__m512bh)_mm512_loadu_si512(p); }
inline WeightPacket Broadcast(Word pair) { return (__m512bh)_mm512_set1_epi32(pair); }
inline Packet Accumulate(Packet sum, WeightPacket w, WeightPacket x) {
  return _mm512_dpbf16_ps(sum, w, x);
}
#else
using Word = float;
using WeightPacket = Packet;
constexpr int kInputsPerWord = 1;
inline WeightPacket LoadWeights(const float* p) { return Load(p); }
inline WeightPacket Broadcast(Word x) { return Set1(x); }
inline Packet Accumulate(Packet sum, WeightPacket w, WeightPacket x) { return MulAdd(w, x, sum); }
#endif

// tile (kRows x NR, column stride kRows) = panel (words x kRows) applied to
// NR columns of `in` (`words` per column, column stride ld_in). Each output
// is one multiply-add chain over the inputs in order: the same arithmetic
// for every NR, which is what makes a column's result independent of the
// batch around it.
template <int NR>
void Kernel(const float* panel, int words, const Word* in, int64_t ld_in, float* tile) {
  Packet low[NR];
  Packet high[NR];
  const Word* column[NR];
  for (int j = 0; j < NR; ++j) {
    low[j] = Set1(0.0f);
    high[j] = low[j];
    column[j] = in + j * ld_in;
  }
  for (int i = 0; i < words; ++i) {
    const WeightPacket w_low = LoadWeights(panel);
    const WeightPacket w_high = LoadWeights(panel + kPacket);
    panel += kRows;
    for (int j = 0; j < NR; ++j) {
      const WeightPacket x = Broadcast(column[j][i]);
      low[j] = Accumulate(low[j], w_low, x);
      high[j] = Accumulate(high[j], w_high, x);
    }
  }
  for (int j = 0; j < NR; ++j) {
    StoreAligned(tile + j * kRows, low[j]);
    StoreAligned(tile + j * kRows + kPacket, high[j]);
  }
}

#if defined(__AVX512BF16__)
// pairs[b * words + p] = (bf16(in[b * ld_in + 2p]), bf16(in[b * ld_in + 2p + 1]))
// for every column b < batch, the even input in the low half, rounded to
// nearest even (as PackedLayer rounds the weights); an odd last input is
// paired with 0. The tail's masked loads stay inside the column, so its
// words do not depend on the memory after it.
void ToBf16Pairs(const float* in, int64_t ld_in, int inputs, int batch, Word* pairs) {
  const int words = (inputs + 1) / 2;
  const int whole = inputs - inputs % (2 * kPacket);  // inputs in whole 32-float steps
  const int left = inputs - whole;
  const __mmask16 low_mask = left >= kPacket ? 0xffff : (1u << left) - 1;
  const __mmask16 high_mask = left <= kPacket ? 0 : (1u << (left - kPacket)) - 1;
  const __mmask16 word_mask = (1u << ((left + 1) / 2)) - 1;
  for (int b = 0; b < batch; ++b) {
    const float* column = in + b * ld_in;
    Word* out = pairs + static_cast<int64_t>(b) * words;
    // The second operand becomes the low 16 bf16 values: inputs i..i+15.
    for (int i = 0; i < whole; i += 2 * kPacket) {
      const __m512bh converted =
          _mm512_cvtne2ps_pbh(_mm512_loadu_ps(column + i + kPacket), _mm512_loadu_ps(column + i));
      _mm512_storeu_si512(out + i / 2, (__m512i)converted);
    }
    if (left > 0) {
      const __m512bh converted =
          _mm512_cvtne2ps_pbh(_mm512_maskz_loadu_ps(high_mask, column + whole + kPacket),
                              _mm512_maskz_loadu_ps(low_mask, column + whole));
      _mm512_mask_storeu_epi32(out + whole / 2, word_mask, (__m512i)converted);
    }
  }
}
#endif

using KernelFunction = void (*)(const float*, int, const Word*, int64_t, float*);
// kKernels[n - 1] handles n columns.
constexpr KernelFunction kKernels[kColumns] = {
    &Kernel<1>, &Kernel<2>, &Kernel<3>, &Kernel<4>,  &Kernel<5>,  &Kernel<6>,
#if defined(__AVX512F__)
    &Kernel<7>, &Kernel<8>, &Kernel<9>, &Kernel<10>, &Kernel<11>, &Kernel<12>,
#endif
};

// expm1(x) for x <= 0, within one ulp of the exact value
// (tests/core/model/packed_layer_test.cc compares it with std::expm1).
// x = k ln2 + r with |r| <= ln2 / 2, expm1(x) = 2^k expm1(r) + (2^k - 1):
// for k = 0 that is expm1(r) itself, so small |x| keeps its relative
// accuracy, and 2^k - 1 is exact for the k that x >= -20 allows. Below -20,
// expm1 is -1 to float precision.
inline Packet Expm1NonPositive(Packet x) {
  x = Max(x, Set1(-20.0f));
  const IntPacket k = RoundToInt(Mul(x, Set1(1.44269504088896341f)));
  const Packet kf = ToFloat(k);
  // ln2 in two parts (Cody and Waite): kf * 0.693359375 is exact for |k| < 2^15.
  const Packet r = Sub(Sub(x, Mul(kf, Set1(0.693359375f))), Mul(kf, Set1(-2.12194440e-4f)));
  // expm1(r) = r + r^2 (1/2 + r/6 + ... + r^6/8!), Taylor to degree 8: the
  // remainder is below 1e-9 |r| on the interval.
  Packet p = Set1(1.0f / 40320.0f);
  p = MulAdd(p, r, Set1(1.0f / 5040.0f));
  p = MulAdd(p, r, Set1(1.0f / 720.0f));
  p = MulAdd(p, r, Set1(1.0f / 120.0f));
  p = MulAdd(p, r, Set1(1.0f / 24.0f));
  p = MulAdd(p, r, Set1(1.0f / 6.0f));
  p = MulAdd(p, r, Set1(0.5f));
  const Packet expm1_r = MulAdd(Mul(p, r), r, r);
  const Packet scale = Pow2(k);
  return MulAdd(scale, expm1_r, Sub(scale, Set1(1.0f)));
}

inline Packet Activate(int activation, Packet v) {
  switch (activation) {
    case kReluCode:
      return Max(v, Set1(0.0f));
    case kEluCode:
      // As core/nn writes it: max(x, 0) + expm1(min(x, 0)).
      return Add(Max(v, Set1(0.0f)), Expm1NonPositive(Min(v, Set1(0.0f))));
    default:
      return v;
  }
}

// Stores the first `rows` floats of (low, high) at `out`: whole registers
// when the block is full, one float at a time for the zero-padded last block
// (so a partial block never writes past the layer's rows).
inline void StoreRows(Packet low, Packet high, int rows, float* out) {
  if (rows == kRows) {
    Store(out, low);
    Store(out + kPacket, high);
    return;
  }
  alignas(64) float buffer[kRows];
  StoreAligned(buffer, low);
  StoreAligned(buffer + kPacket, high);
  for (int r = 0; r < rows; ++r) out[r] = buffer[r];
}

void Apply(const LayerView& layer, const float* in, int64_t ld_in, int batch, const float* gating,
           int activation, float* out, int64_t ld_out, int block_begin, int block_end,
           float* scratch) {
  // The running blend of one row block for every column (kRows x batch,
  // column stride kRows), then one tile, then (bf16) the inputs as pairs;
  // aligned inside the caller's buffer.
  const uintptr_t address = reinterpret_cast<uintptr_t>(scratch);
  const uintptr_t aligned =
      (address + kScratchAlignment - 1) & ~static_cast<uintptr_t>(kScratchAlignment - 1);
  float* blend = scratch + (aligned - address) / sizeof(float);
  const bool mixture = gating != nullptr;
  float* tile = mixture ? blend + static_cast<int64_t>(kRows) * batch : blend;
  const int experts = layer.experts;
  const int inputs = layer.inputs;
  const int words = (inputs + kInputsPerWord - 1) / kInputsPerWord;
#if defined(__AVX512BF16__)
  // Converted once per call, not per row block or expert: every panel of
  // the call reads the same columns.
  Word* pairs = reinterpret_cast<Word*>(blend + static_cast<int64_t>(kRows) * (batch + kColumns));
  ToBf16Pairs(in, ld_in, inputs, batch, pairs);
  const Word* kernel_in = pairs;
  const int64_t kernel_ld = words;
#else
  const Word* kernel_in = in;
  const int64_t kernel_ld = ld_in;
#endif

  for (int block = block_begin; block < block_end; ++block) {
    const int first = block * kRows;
    const int rows = layer.outputs - first < kRows ? layer.outputs - first : kRows;
    for (int k = 0; k < experts; ++k) {
      const int64_t panel_index = static_cast<int64_t>(block) * experts + k;
      const float* panel = layer.panels + panel_index * words * kRows;
      const Packet bias_low = Load(layer.biases + panel_index * kRows);
      const Packet bias_high = Load(layer.biases + panel_index * kRows + kPacket);
      const bool last_expert = k + 1 == experts;
      for (int c0 = 0; c0 < batch; c0 += kColumns) {
        const int columns = batch - c0 < kColumns ? batch - c0 : kColumns;
        kKernels[columns - 1](panel, words, kernel_in + c0 * kernel_ld, kernel_ld, tile);
        for (int j = 0; j < columns; ++j) {
          const int b = c0 + j;
          Packet low = Add(LoadAligned(tile + j * kRows), bias_low);
          Packet high = Add(LoadAligned(tile + j * kRows + kPacket), bias_high);
          if (mixture) {
            const Packet g = Set1(gating[static_cast<int64_t>(b) * experts + k]);
            float* running = blend + static_cast<int64_t>(b) * kRows;
            if (k == 0) {
              low = Mul(g, low);
              high = Mul(g, high);
            } else {
              low = MulAdd(g, low, LoadAligned(running));
              high = MulAdd(g, high, LoadAligned(running + kPacket));
            }
            if (!last_expert) {
              StoreAligned(running, low);
              StoreAligned(running + kPacket, high);
              continue;
            }
          }
          StoreRows(Activate(activation, low), Activate(activation, high), rows,
                    out + b * ld_out + first);
        }
      }
    }
  }
}

}  // namespace

Variant Describe() { return Variant{kRows, kColumns, kInputsPerWord, &Apply}; }

}  // namespace samp::model::kernel::SAMP_KERNEL_NAMESPACE
