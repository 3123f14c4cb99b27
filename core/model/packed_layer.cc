#include "core/model/packed_layer.h"

// GCC 12 reports the "undefined" source registers inside its own AVX-512
// min/max intrinsics (which Eigen's packet functions use) as maybe
// uninitialised; they are not, and the warning is noise in -march=x86-64-v4
// builds.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

#include <algorithm>
#include <array>
#include <cstring>
#include <utility>

namespace samp::model {
namespace {

namespace ei = Eigen::internal;
using Packet = ei::packet_traits<float>::type;
constexpr int kPacket = ei::packet_traits<float>::size;
constexpr int kRows = 2 * kPacket;  // kRowBlock
// Accumulators: 2 x kColumns registers, plus 2 for the weights and one for
// the broadcast input. AVX-512 has 32 vector registers, SSE and AVX 16.
#if defined(EIGEN_VECTORIZE_AVX512)
constexpr int kColumns = 12;
#else
constexpr int kColumns = 6;
#endif
static_assert(2 * kColumns + 3 <= (kPacket == 16 ? 32 : 16), "the tile must fit the registers");

// tile (kRows x NR, column stride kRows) = panel (inputs x kRows) applied to
// NR columns of `in`. Each output is one FMA (or multiply-add without FMA)
// chain over the inputs in order: the same arithmetic for every NR, which
// is what makes a column's result independent of the batch around it.
template <int NR>
void Kernel(const float* panel, int inputs, const float* in, int64_t ld_in, float* tile) {
  Packet low[NR];
  Packet high[NR];
  const float* column[NR];
  for (int j = 0; j < NR; ++j) {
    low[j] = ei::pset1<Packet>(0.0f);
    high[j] = low[j];
    column[j] = in + j * ld_in;
  }
  for (int i = 0; i < inputs; ++i) {
    const Packet w_low = ei::pload<Packet>(panel);
    const Packet w_high = ei::pload<Packet>(panel + kPacket);
    panel += kRows;
    for (int j = 0; j < NR; ++j) {
      const Packet x = ei::pset1<Packet>(column[j][i]);
      low[j] = ei::pmadd(w_low, x, low[j]);
      high[j] = ei::pmadd(w_high, x, high[j]);
    }
  }
  for (int j = 0; j < NR; ++j) {
    ei::pstore(tile + j * kRows, low[j]);
    ei::pstore(tile + j * kRows + kPacket, high[j]);
  }
}

using KernelFunction = void (*)(const float*, int, const float*, int64_t, float*);

template <int... N>
constexpr std::array<KernelFunction, sizeof...(N)> MakeKernels(std::integer_sequence<int, N...>) {
  return {&Kernel<N + 1>...};
}
// kKernels[n - 1] handles n columns.
constexpr std::array<KernelFunction, kColumns> kKernels =
    MakeKernels(std::make_integer_sequence<int, kColumns>());

inline Packet Activate(nn::Activation activation, const Packet& v) {
  switch (activation) {
    case nn::Activation::kLinear:
      return v;
    case nn::Activation::kRelu:
      return ei::pmax(v, ei::pset1<Packet>(0.0f));
    case nn::Activation::kElu: {
      // As core/nn writes it: max(x, 0) + expm1(min(x, 0)).
      const Packet zero = ei::pset1<Packet>(0.0f);
      return ei::padd(ei::pmax(v, zero), ei::pexpm1(ei::pmin(v, zero)));
    }
  }
  return v;
}

// Stores the first `rows` floats of (low, high) at `out`: whole registers
// when the block is full, through a buffer for the zero-padded last block
// (so a partial block never writes past the layer's rows).
inline void StoreRows(const Packet& low, const Packet& high, int rows, float* out) {
  if (rows == kRows) {
    ei::pstoreu(out, low);
    ei::pstoreu(out + kPacket, high);
    return;
  }
  alignas(64) float buffer[kRows];
  ei::pstore(buffer, low);
  ei::pstore(buffer + kPacket, high);
  std::memcpy(out, buffer, sizeof(float) * rows);
}

}  // namespace

const int PackedLayer::kRowBlock = kRows;
const int PackedLayer::kColumnBlock = kColumns;

PackedLayer::PackedLayer(const nn::Dense& layer) {
  nn::Matrix biases = layer.bias;  // outputs x 1: one "expert"
  Pack(layer.weight, biases);
}

PackedLayer::PackedLayer(const nn::Mixture& layer) { Pack(layer.stacked_weight, layer.biases); }

void PackedLayer::Pack(const Eigen::Ref<const nn::Matrix>& stacked_weight,
                       const nn::Matrix& biases) {
  inputs_ = static_cast<int>(stacked_weight.cols());
  outputs_ = static_cast<int>(biases.rows());
  experts_ = static_cast<int>(biases.cols());
  row_blocks_ = (outputs_ + kRows - 1) / kRows;
  panels_.assign(static_cast<size_t>(row_blocks_) * experts_ * inputs_ * kRows, 0.0f);
  biases_.assign(static_cast<size_t>(row_blocks_) * experts_ * kRows, 0.0f);
  for (int block = 0; block < row_blocks_; ++block) {
    const int first = block * kRows;
    const int rows = std::min(kRows, outputs_ - first);
    for (int k = 0; k < experts_; ++k) {
      const size_t panel_index = static_cast<size_t>(block) * experts_ + k;
      float* panel = panels_.data() + panel_index * inputs_ * kRows;
      for (int i = 0; i < inputs_; ++i) {
        const float* source = stacked_weight.col(i).data() + k * outputs_ + first;
        std::copy(source, source + rows, panel + static_cast<size_t>(i) * kRows);
      }
      for (int r = 0; r < rows; ++r) biases_[panel_index * kRows + r] = biases(first + r, k);
    }
  }
}

int64_t PackedLayer::ScratchFloats(int batch) {
  return int64_t{kRows} * (batch + kColumns) + 64 / sizeof(float);  // + the alignment
}

void PackedLayer::Apply(const float* in, int64_t ld_in, int batch, const float* gating,
                        nn::Activation activation, float* out, int64_t ld_out, int block_begin,
                        int block_end, float* scratch) const {
  // The running blend of one row block for every column (kRows x batch,
  // column stride kRows), then one tile; aligned inside the caller's buffer.
  const uintptr_t address = reinterpret_cast<uintptr_t>(scratch);
  const uintptr_t aligned = (address + 63) & ~uintptr_t{63};
  float* blend = scratch + (aligned - address) / sizeof(float);
  const bool mixture = gating != nullptr;
  float* tile = mixture ? blend + static_cast<size_t>(kRows) * batch : blend;

  for (int block = block_begin; block < block_end; ++block) {
    const int first = block * kRows;
    const int rows = std::min(kRows, outputs_ - first);
    for (int k = 0; k < experts_; ++k) {
      const size_t panel_index = static_cast<size_t>(block) * experts_ + k;
      const float* panel = panels_.data() + panel_index * inputs_ * kRows;
      const Packet bias_low = ei::pload<Packet>(biases_.data() + panel_index * kRows);
      const Packet bias_high = ei::pload<Packet>(biases_.data() + panel_index * kRows + kPacket);
      const bool last_expert = k + 1 == experts_;
      for (int c0 = 0; c0 < batch; c0 += kColumns) {
        const int columns = std::min(kColumns, batch - c0);
        kKernels[columns - 1](panel, inputs_, in + c0 * ld_in, ld_in, tile);
        for (int j = 0; j < columns; ++j) {
          const int b = c0 + j;
          Packet low = ei::padd(ei::pload<Packet>(tile + j * kRows), bias_low);
          Packet high = ei::padd(ei::pload<Packet>(tile + j * kRows + kPacket), bias_high);
          if (mixture) {
            const Packet g = ei::pset1<Packet>(gating[static_cast<int64_t>(b) * experts_ + k]);
            float* running = blend + static_cast<size_t>(b) * kRows;
            if (k == 0) {
              low = ei::pmul(g, low);
              high = ei::pmul(g, high);
            } else {
              low = ei::pmadd(g, low, ei::pload<Packet>(running));
              high = ei::pmadd(g, high, ei::pload<Packet>(running + kPacket));
            }
            if (!last_expert) {
              ei::pstore(running, low);
              ei::pstore(running + kPacket, high);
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

}  // namespace samp::model
