#include "core/model/packed_layer.h"

#include <algorithm>
#include <cstring>

#include "core/model/kernel_variants.h"

namespace samp::model {
namespace {

const kernel::Variant& VariantOf(KernelIsa isa) {
  static const kernel::Variant v2 = kernel::v2::Describe();
  static const kernel::Variant v3 = kernel::v3::Describe();
  static const kernel::Variant v4 = kernel::v4::Describe();
  static const kernel::Variant bf16 = kernel::bf16::Describe();
  switch (isa) {
    case KernelIsa::kV2:
      return v2;
    case KernelIsa::kV3:
      return v3;
    case KernelIsa::kV4:
      return v4;
    case KernelIsa::kV4Bf16:
      return bf16;
  }
  return v2;
}

// Round to nearest even, as VCVTNEPS2BF16 does the layer inputs (the two
// must agree for a weight and an input of the same value to multiply like
// fp32 numbers): denormals become a signed zero, which VDPBF16PS would read
// them as anyway, and a NaN stays a (quiet) NaN.
uint16_t ToBf16(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const uint32_t exponent = bits & 0x7f800000u;
  if (exponent == 0) return static_cast<uint16_t>((bits >> 16) & 0x8000u);
  if (exponent == 0x7f800000u && (bits & 0x007fffffu) != 0) {
    return static_cast<uint16_t>((bits >> 16) | 0x0040u);
  }
  bits += 0x7fffu + ((bits >> 16) & 1u);
  return static_cast<uint16_t>(bits >> 16);
}

int ActivationCode(nn::Activation activation) {
  switch (activation) {
    case nn::Activation::kLinear:
      return kernel::kLinearCode;
    case nn::Activation::kRelu:
      return kernel::kReluCode;
    case nn::Activation::kElu:
      return kernel::kEluCode;
  }
  return kernel::kLinearCode;
}

}  // namespace

PackedLayer::PackedLayer(const nn::Dense& layer, KernelIsa isa) : isa_(isa) {
  nn::Matrix biases = layer.bias;  // outputs x 1: one "expert"
  Pack(layer.weight, biases);
}

PackedLayer::PackedLayer(const nn::Mixture& layer, KernelIsa isa) : isa_(isa) {
  Pack(layer.stacked_weight, layer.biases);
}

int PackedLayer::row_block() const { return VariantOf(isa_).row_block; }
int PackedLayer::column_block() const { return VariantOf(isa_).column_block; }

void PackedLayer::Pack(const Eigen::Ref<const nn::Matrix>& stacked_weight,
                       const nn::Matrix& biases) {
  const int rows_per_block = row_block();
  const bool bf16_pairs = VariantOf(isa_).inputs_per_word == 2;
  inputs_ = static_cast<int>(stacked_weight.cols());
  outputs_ = static_cast<int>(biases.rows());
  experts_ = static_cast<int>(biases.cols());
  row_blocks_ = (outputs_ + rows_per_block - 1) / rows_per_block;
  const int words = bf16_pairs ? (inputs_ + 1) / 2 : inputs_;
  panels_.assign(static_cast<size_t>(row_blocks_) * experts_ * words * rows_per_block, 0.0f);
  biases_.assign(static_cast<size_t>(row_blocks_) * experts_ * rows_per_block, 0.0f);
  for (int block = 0; block < row_blocks_; ++block) {
    const int first = block * rows_per_block;
    const int rows = std::min(rows_per_block, outputs_ - first);
    for (int k = 0; k < experts_; ++k) {
      const size_t panel_index = static_cast<size_t>(block) * experts_ + k;
      float* panel = panels_.data() + panel_index * words * rows_per_block;
      for (int w = 0; w < words; ++w) {
        float* word = panel + static_cast<size_t>(w) * rows_per_block;
        if (!bf16_pairs) {
          const float* source = stacked_weight.col(w).data() + k * outputs_ + first;
          std::copy(source, source + rows, word);
          continue;
        }
        const float* even = stacked_weight.col(2 * w).data() + k * outputs_ + first;
        const float* odd = 2 * w + 1 < inputs_
                               ? stacked_weight.col(2 * w + 1).data() + k * outputs_ + first
                               : nullptr;
        for (int r = 0; r < rows; ++r) {
          const uint32_t pair =
              uint32_t{ToBf16(even[r])} | (odd == nullptr ? 0u : uint32_t{ToBf16(odd[r])} << 16);
          std::memcpy(word + r, &pair, sizeof(pair));
        }
      }
      for (int r = 0; r < rows; ++r) {
        biases_[panel_index * rows_per_block + r] = biases(first + r, k);
      }
    }
  }
}

int64_t PackedLayer::ScratchFloats(int batch) const {
  const int64_t pairs =
      VariantOf(isa_).inputs_per_word == 2 ? int64_t{batch} * ((inputs_ + 1) / 2) : 0;
  return int64_t{kernel::kMaxRowBlock} * (batch + kernel::kMaxColumnBlock) + pairs +
         kernel::kScratchAlignment / sizeof(float);
}

void PackedLayer::Apply(const float* in, int64_t ld_in, int batch, const float* gating,
                        nn::Activation activation, float* out, int64_t ld_out, int block_begin,
                        int block_end, float* scratch) const {
  const kernel::LayerView view{panels_.data(), biases_.data(), inputs_, outputs_, experts_};
  VariantOf(isa_).apply(view, in, ld_in, batch, gating, ActivationCode(activation), out, ld_out,
                        block_begin, block_end, scratch);
}

}  // namespace samp::model
