#include "core/model/packed_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "core/base/seeded_random.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::model {
namespace {

using nn::Activation;
using nn::Matrix;
using ::samp::base::SeededRandom;

Matrix RandomMatrix(SeededRandom& random, Eigen::Index rows, Eigen::Index cols) {
  Matrix m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = random.Uniform(-1.0f, 1.0f);
  }
  return m;
}

// A random mixture layer: expert weights, then biases.
nn::Mixture RandomMixture(SeededRandom& random, int experts, int outputs, int inputs) {
  nn::Mixture mixture;
  mixture.stacked_weight = RandomMatrix(random, Eigen::Index{experts} * outputs, inputs);
  mixture.biases = RandomMatrix(random, outputs, experts);
  return mixture;
}

// Gating weights (experts x batch, each column summing to 1): the softmax
// of `scale` times random logits.
Matrix RandomGating(SeededRandom& random, int experts, int batch, float scale = 1.0f) {
  Matrix gating = scale * RandomMatrix(random, experts, batch);
  nn::SoftmaxColumns(gating);
  return gating;
}

// Runs the whole layer on one thread into a fresh outputs x batch matrix.
Matrix ApplyAll(const PackedLayer& layer, const Matrix& in, const Matrix* gating,
                Activation activation) {
  Matrix out = Matrix::Constant(layer.outputs(), in.cols(), -123.0f);
  std::vector<float> scratch(layer.ScratchFloats(static_cast<int>(in.cols())));
  layer.Apply(in.data(), in.rows(), static_cast<int>(in.cols()),
              gating == nullptr ? nullptr : gating->data(), activation, out.data(), out.rows(), 0,
              layer.row_blocks(), scratch.data());
  return out;
}

float RelativeError(const Matrix& got, const Matrix& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-30f);
}

// The largest error RelativeError may show against core/nn's fp32 layers.
// bf16 keeps 8 significant bits of each weight and input (relative rounding
// up to 2^-9): on MixtureEqualsCoreNnStackedForOddSizes' three layers it
// measured 2.55e-3, 1.87e-3 and 1.33e-3; the bound sits a little above.
float ReferenceTolerance(KernelIsa isa) { return isa == KernelIsa::kV4Bf16 ? 3e-3f : 1e-5f; }

// Round to nearest even to bfloat16, returned as the float it stands for
// (bf16 is a float's top 16 bits); what the bf16 variant does to weights
// and inputs. Denormals become zero, as the hardware treats them.
float RoundToBf16(float x) {
  uint32_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  if ((bits & 0x7f800000u) == 0) {
    bits &= 0x80000000u;
  } else {
    bits = (bits + 0x7fffu + ((bits >> 16) & 1u)) & 0xffff0000u;
  }
  float rounded;
  std::memcpy(&rounded, &bits, sizeof(rounded));
  return rounded;
}

// Every test below runs once per kernel variant; a variant this CPU cannot
// run is skipped (and says so).
class PackedLayerTest : public ::testing::TestWithParam<KernelIsa> {
 protected:
  void SetUp() override {
    if (!KernelIsaSupported(GetParam())) {
      GTEST_SKIP() << "this CPU does not run kernel " << KernelIsaName(GetParam());
    }
  }
  KernelIsa isa() const { return GetParam(); }
};

TEST_P(PackedLayerTest, DenseMatchesHandComputedValues) {
  nn::Dense dense;
  dense.weight.resize(2, 3);
  dense.weight << 1, 2, 3,  //
      -1, 0.5f, 0;
  dense.bias.resize(2);
  dense.bias << 0.5f, -4;
  Matrix in(3, 2);
  in << 1, -1,  //
      2, 0,     //
      3, 1;
  const PackedLayer layer(dense, isa());
  EXPECT_EQ(layer.inputs(), 3);
  EXPECT_EQ(layer.outputs(), 2);
  EXPECT_EQ(layer.experts(), 1);
  EXPECT_EQ(layer.row_blocks(), 1);
  const Matrix linear = ApplyAll(layer, in, nullptr, Activation::kLinear);
  // Column 0: [1+4+9+0.5, -1+1+0-4] = [14.5, -4]; column 1: [-1+0+3+0.5, 1+0+0-4].
  EXPECT_FLOAT_EQ(linear(0, 0), 14.5f);
  EXPECT_FLOAT_EQ(linear(1, 0), -4.0f);
  EXPECT_FLOAT_EQ(linear(0, 1), 2.5f);
  EXPECT_FLOAT_EQ(linear(1, 1), -3.0f);
  const Matrix relu = ApplyAll(layer, in, nullptr, Activation::kRelu);
  EXPECT_FLOAT_EQ(relu(1, 0), 0.0f);
  EXPECT_FLOAT_EQ(relu(0, 0), 14.5f);
  const Matrix elu = ApplyAll(layer, in, nullptr, Activation::kElu);
  EXPECT_NEAR(elu(1, 0), std::expm1(-4.0f), 1e-6f);
  EXPECT_NEAR(elu(1, 1), std::expm1(-3.0f), 1e-6f);
  EXPECT_FLOAT_EQ(elu(0, 1), 2.5f);
}

TEST_P(PackedLayerTest, MixtureMatchesHandComputedBlend) {
  // Two experts, one output, two inputs: y = g0 (W0 x + b0) + g1 (W1 x + b1).
  nn::Mixture mixture;
  mixture.stacked_weight.resize(2, 2);
  mixture.stacked_weight << 1, 2,  // expert 0
      -3, 1;                       // expert 1
  mixture.biases.resize(1, 2);
  mixture.biases << 10, -10;
  Matrix in(2, 1);
  in << 2, 3;  // W0 x = 8, W1 x = -3
  Matrix gating(2, 1);
  gating << 0.25f, 0.75f;
  const PackedLayer layer(mixture, isa());
  EXPECT_EQ(layer.experts(), 2);
  const Matrix out = ApplyAll(layer, in, &gating, Activation::kLinear);
  EXPECT_FLOAT_EQ(out(0, 0), 0.25f * 18.0f + 0.75f * -13.0f);
}

TEST_P(PackedLayerTest, MixtureEqualsCoreNnStackedForOddSizes) {
  SeededRandom random(7);
  // Sizes that leave partial row blocks and partial column groups.
  for (const auto& [experts, outputs, inputs, batch] :
       std::vector<std::array<int, 4>>{{3, 37, 29, 1}, {5, 70, 17, 13}, {1, 9, 40, 27}}) {
    const nn::Mixture mixture = RandomMixture(random, experts, outputs, inputs);
    const Matrix in = RandomMatrix(random, inputs, batch);
    const Matrix gating = RandomGating(random, experts, batch, 3.0f);
    nn::MixtureScratch scratch;
    Matrix want;
    nn::ApplyStacked(mixture, in, gating, &scratch, &want);
    nn::Activate(Activation::kElu, want);
    const Matrix got = ApplyAll(PackedLayer(mixture, isa()), in, &gating, Activation::kElu);
    EXPECT_LT(RelativeError(got, want), ReferenceTolerance(isa()))
        << experts << " " << outputs << " " << inputs;
  }
}

TEST_P(PackedLayerTest, BlockRangesWriteOnlyTheirRowsAndLeaveOtherMemoryAlone) {
  SeededRandom random(11);
  nn::Dense dense;
  const int row_block = PackedLayer(dense, isa()).row_block();
  const int outputs = 2 * row_block + 3;  // two full blocks and a partial one
  dense.weight = RandomMatrix(random, outputs, 19);
  dense.bias = RandomMatrix(random, outputs, 1);
  const PackedLayer layer(dense, isa());
  ASSERT_EQ(layer.row_blocks(), 3);
  const Matrix in = RandomMatrix(random, 19, 5);
  const Matrix want = ApplyAll(layer, in, nullptr, Activation::kLinear);
  // Output rows sit inside a taller buffer (as in the engine's [z; h]
  // matrices): rows above and below must survive, also for the partial block.
  const int top = 4;
  const int bottom = 6;
  Matrix buffer = Matrix::Constant(top + outputs + bottom, in.cols(), 42.0f);
  std::vector<float> scratch(layer.ScratchFloats(5) + 3);
  for (int block = 2; block >= 0; --block) {  // any order, any split
    layer.Apply(in.data(), in.rows(), 5, nullptr, Activation::kLinear, buffer.data() + top,
                buffer.rows(), block, block + 1, scratch.data() + 3 /* unaligned */);
  }
  EXPECT_TRUE((buffer.topRows(top).array() == 42.0f).all());
  EXPECT_TRUE((buffer.bottomRows(bottom).array() == 42.0f).all());
  EXPECT_TRUE((buffer.middleRows(top, outputs).array() == want.array()).all());
}

// ScratchFloats covers everything Apply keeps there (the bf16 variant's
// converted inputs included), whatever the buffer's alignment: the floats
// after it survive.
TEST_P(PackedLayerTest, ApplyStaysInsideScratchFloats) {
  SeededRandom random(5);
  const int experts = 3;
  const int outputs = 41;
  const int inputs = 67;
  const nn::Mixture mixture = RandomMixture(random, experts, outputs, inputs);
  const PackedLayer layer(mixture, isa());
  const int batch = 2 * layer.column_block() + 5;
  const Matrix in = RandomMatrix(random, inputs, batch);
  const Matrix gating = RandomGating(random, experts, batch);
  const int64_t need = layer.ScratchFloats(batch);
  constexpr int kGuard = 64;
  for (int offset = 0; offset < 16; ++offset) {
    std::vector<float> buffer(offset + need + kGuard, 7.0f);
    Matrix out(outputs, batch);
    layer.Apply(in.data(), in.rows(), batch, gating.data(), Activation::kElu, out.data(),
                out.rows(), 0, layer.row_blocks(), buffer.data() + offset);
    for (int g = 0; g < kGuard; ++g) {
      ASSERT_EQ(buffer[offset + need + g], 7.0f) << "offset " << offset << ", guard float " << g;
    }
  }
}

TEST_P(PackedLayerTest, ColumnsAreBitIdenticalAloneAndInsideABatch) {
  SeededRandom random(3);
  const int experts = 4;
  const int outputs = 45;
  const int inputs = 33;
  const nn::Mixture mixture = RandomMixture(random, experts, outputs, inputs);
  const int batch = 2 * PackedLayer(mixture, isa()).column_block() + 5;
  const Matrix in = RandomMatrix(random, inputs, batch);
  const Matrix gating = RandomGating(random, experts, batch);
  const PackedLayer layer(mixture, isa());
  const Matrix all = ApplyAll(layer, in, &gating, Activation::kElu);
  for (int b = 0; b < batch; ++b) {
    const Matrix in_b = in.col(b);
    const Matrix gating_b = gating.col(b);
    const Matrix alone = ApplyAll(layer, in_b, &gating_b, Activation::kElu);
    EXPECT_TRUE((alone.col(0).array() == all.col(b).array()).all()) << "column " << b;
  }
}

TEST_P(PackedLayerTest, HasTheVariantsRowAndColumnBlocks) {
  nn::Dense dense;
  dense.weight = Matrix::Ones(70, 3);
  dense.bias = Matrix::Zero(70, 1);
  const PackedLayer layer(dense, isa());
  EXPECT_EQ(layer.isa(), isa());
  const bool avx512 = isa() == KernelIsa::kV4 || isa() == KernelIsa::kV4Bf16;
  const int simd_floats = avx512 ? 16 : isa() == KernelIsa::kV3 ? 8 : 4;
  EXPECT_EQ(layer.row_block(), 2 * simd_floats);
  EXPECT_EQ(layer.row_blocks(), (70 + layer.row_block() - 1) / layer.row_block());
  EXPECT_EQ(layer.column_block(), avx512 ? 12 : 6);
}

// The kernel's own expm1 (no library call may be compiled into the kernel's
// translation units) against std::expm1 over ELU's whole negative range,
// tiny inputs included, where expm1(x) ~ x must keep its relative accuracy.
// The bf16 variant gets inputs that bf16 holds exactly, so that its layer
// passes x through unchanged too (1 x 1 is exact in any format).
TEST_P(PackedLayerTest, EluAgreesWithStdExpm1ToOneUlp) {
  std::vector<float> xs;
  for (float x = -30.0f; x < 3.0f; x += 0.00731f) xs.push_back(x);
  for (float x = -1e-3f; x > -1e-30f; x *= 0.37f) xs.push_back(x);
  xs.push_back(0.0f);
  xs.push_back(-std::numeric_limits<float>::denorm_min());
  xs.push_back(-88.0f);
  xs.push_back(-1e30f);
  if (isa() == KernelIsa::kV4Bf16) {
    for (float& x : xs) x = RoundToBf16(x);
  }
  // A 1 x 1 identity layer, every x its own column.
  nn::Dense dense;
  dense.weight = Matrix::Ones(1, 1);
  dense.bias = Matrix::Zero(1, 1);
  const PackedLayer layer(dense, isa());
  Matrix in(1, static_cast<Eigen::Index>(xs.size()));
  for (size_t c = 0; c < xs.size(); ++c) in(0, static_cast<Eigen::Index>(c)) = xs[c];
  const Matrix out = ApplyAll(layer, in, nullptr, Activation::kElu);
  double worst_ulp = 0.0;
  float worst_x = 0.0f;
  for (size_t c = 0; c < xs.size(); ++c) {
    const float x = xs[c];
    const double want = x > 0 ? double{x} : std::expm1(double{x});
    const float got = out(0, static_cast<Eigen::Index>(c));
    const double ulp = std::max(double{std::numeric_limits<float>::denorm_min()},
                                std::abs(want) * std::numeric_limits<float>::epsilon());
    const double error = std::abs(got - want) / ulp;
    if (error > worst_ulp) {
      worst_ulp = error;
      worst_x = x;
    }
  }
  EXPECT_LE(worst_ulp, 1.0) << "at x = " << worst_x;
}

// The bf16 variant's own arithmetic, on values where rounding to nearest
// even shows: 1 + 2^-8 lies halfway between the bf16 values 1 and 1 + 2^-7
// and goes to 1 (even); 1 + 3 * 2^-8 lies halfway between 1 + 2^-7 and
// 1 + 2^-6 and goes to 1 + 2^-6. Three inputs also leave the last pair
// half empty. The bias, 2^-20, stays fp32 (bf16 has no room for it next to
// 3). fp32 would give 3 + 5 * 2^-8 + 2^-20.
TEST(PackedLayerBf16Test, RoundsWeightsAndInputsToNearestEvenButNotTheBias) {
  if (!KernelIsaSupported(KernelIsa::kV4Bf16)) GTEST_SKIP() << "this CPU does not run bf16";
  const float half_up = 1.0f + std::ldexp(1.0f, -8);
  const float three_halves_up = 1.0f + 3.0f * std::ldexp(1.0f, -8);
  const float bias = std::ldexp(1.0f, -20);
  const float want = 3.0f + std::ldexp(1.0f, -6) + bias;
  nn::Dense rounded_weights;
  rounded_weights.weight.resize(1, 3);
  rounded_weights.weight << half_up, three_halves_up, half_up;
  rounded_weights.bias = Matrix::Constant(1, 1, bias);
  const Matrix ones = Matrix::Ones(3, 1);
  EXPECT_EQ(ApplyAll(PackedLayer(rounded_weights, KernelIsa::kV4Bf16), ones, nullptr,
                     Activation::kLinear)(0, 0),
            want);
  nn::Dense exact_weights;
  exact_weights.weight = Matrix::Ones(1, 3);
  exact_weights.bias = rounded_weights.bias;
  Matrix in(3, 1);
  in << half_up, three_halves_up, half_up;
  EXPECT_EQ(ApplyAll(PackedLayer(exact_weights, KernelIsa::kV4Bf16), in, nullptr,
                     Activation::kLinear)(0, 0),
            want);
  // The fp32 variants keep every bit.
  EXPECT_EQ(ApplyAll(PackedLayer(rounded_weights, BestKernelIsa()), ones, nullptr,
                     Activation::kLinear)(0, 0),
            3.0f + 5.0f * std::ldexp(1.0f, -8) + bias);
}

// Weights are rounded by PackedLayer's code at pack time, inputs by the
// kernel's conversion instruction at every call: the two must round alike,
// or a weight and an input of the same value would not multiply alike. Both
// are compared with the test's own rounding over values of every exponent,
// halfway cases, denormals (zero) and the top of the range (infinity).
TEST(PackedLayerBf16Test, WeightsAndInputsRoundAlike) {
  if (!KernelIsaSupported(KernelIsa::kV4Bf16)) GTEST_SKIP() << "this CPU does not run bf16";
  SeededRandom random(17);
  std::vector<float> xs = {0.0f,
                           -0.0f,
                           1.0f + std::ldexp(1.0f, -8),
                           1.0f + 3.0f * std::ldexp(1.0f, -8),
                           -(1.0f + std::ldexp(1.0f, -8)),
                           std::numeric_limits<float>::denorm_min(),
                           -1e-39f,
                           std::numeric_limits<float>::min(),
                           std::numeric_limits<float>::max(),
                           -std::numeric_limits<float>::max()};
  for (int n = 0; n < 2000; ++n) {
    xs.push_back(
        std::ldexp(random.Uniform(-1.0f, 1.0f), static_cast<int>(random.Uniform(-120, 120))));
  }
  const Eigen::Index count = static_cast<Eigen::Index>(xs.size());
  nn::Dense weights;  // output o = xs[o] * 1
  weights.weight.resize(count, 1);
  for (Eigen::Index o = 0; o < count; ++o) weights.weight(o, 0) = xs[o];
  weights.bias = Matrix::Zero(count, 1);
  const Matrix from_weights = ApplyAll(PackedLayer(weights, KernelIsa::kV4Bf16), Matrix::Ones(1, 1),
                                       nullptr, Activation::kLinear);
  nn::Dense identity;  // column c = 1 * xs[c]
  identity.weight = Matrix::Ones(1, 1);
  identity.bias = Matrix::Zero(1, 1);
  Matrix in(1, count);
  for (Eigen::Index c = 0; c < count; ++c) in(0, c) = xs[c];
  const Matrix from_inputs =
      ApplyAll(PackedLayer(identity, KernelIsa::kV4Bf16), in, nullptr, Activation::kLinear);
  for (Eigen::Index i = 0; i < count; ++i) {
    const float want = RoundToBf16(xs[i]);
    ASSERT_EQ(from_weights(i, 0), want) << "weight " << xs[i];
    ASSERT_EQ(from_inputs(0, i), want) << "input " << xs[i];
  }
}

std::string VariantName(const ::testing::TestParamInfo<KernelIsa>& info) {
  return std::string(KernelIsaName(info.param));
}

INSTANTIATE_TEST_SUITE_P(Variants, PackedLayerTest,
                         ::testing::Values(KernelIsa::kV2, KernelIsa::kV3, KernelIsa::kV4,
                                           KernelIsa::kV4Bf16),
                         VariantName);

// ---------------------------------------------------------------------------
// Choosing the variant

TEST(KernelIsaTest, NamesRoundTripAndUnknownNamesAreRefusedByName) {
  for (KernelIsa isa : {KernelIsa::kV2, KernelIsa::kV3, KernelIsa::kV4, KernelIsa::kV4Bf16}) {
    const absl::StatusOr<KernelIsa> parsed = ParseKernelIsa(KernelIsaName(isa));
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    EXPECT_EQ(*parsed, isa);
  }
  const absl::StatusOr<KernelIsa> bad = ParseKernelIsa("avx512");
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(bad.status().message()), ::testing::HasSubstr("\"avx512\""));
}

// The best is the last exact variant: bf16, when listed, comes after it and
// is never the best (it changes results).
TEST(KernelIsaTest, SupportedVariantsStartWithV2AndTheBestIsTheLastExactOne) {
  const std::vector<KernelIsa> supported = SupportedKernelIsas();
  ASSERT_FALSE(supported.empty());
  EXPECT_EQ(supported.front(), KernelIsa::kV2);
  std::vector<KernelIsa> exact = supported;
  if (KernelIsaSupported(KernelIsa::kV4Bf16)) {
    EXPECT_EQ(supported.back(), KernelIsa::kV4Bf16);
    exact.pop_back();
  }
  EXPECT_THAT(exact, ::testing::Not(::testing::Contains(KernelIsa::kV4Bf16)));
  EXPECT_EQ(BestKernelIsa(), exact.back());
  EXPECT_NE(BestKernelIsa(), KernelIsa::kV4Bf16);
  // x86-64-v4 includes v3, and bf16 needs v4.
  if (KernelIsaSupported(KernelIsa::kV4)) {
    EXPECT_TRUE(KernelIsaSupported(KernelIsa::kV3));
  }
  if (KernelIsaSupported(KernelIsa::kV4Bf16)) {
    EXPECT_TRUE(KernelIsaSupported(KernelIsa::kV4));
  }
}

// CTest runs this file's KernelIsaTest cases a second time with
// SAMP_KERNEL=v2 (tests/core/model/CMakeLists.txt).
TEST(KernelIsaTest, DefaultIsSampKernelWhenSetElseTheBest) {
  const char* forced = std::getenv("SAMP_KERNEL");
  if (forced == nullptr || *forced == '\0') {
    EXPECT_EQ(DefaultKernelIsa(), BestKernelIsa());
  } else {
    EXPECT_EQ(KernelIsaName(DefaultKernelIsa()), forced);
  }
  nn::Dense dense;
  dense.weight = Matrix::Ones(2, 2);
  dense.bias = Matrix::Zero(2, 1);
  EXPECT_EQ(PackedLayer(dense).isa(), DefaultKernelIsa());
}

TEST(KernelIsaDeathTest, AnUnknownSampKernelStopsTheProcessNamingTheVariable) {
  // A fresh process, so that DefaultKernelIsa reads the variable set here.
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_DEATH(
      {
        setenv("SAMP_KERNEL", "v9", 1);
        DefaultKernelIsa();
      },
      "SAMP_KERNEL: kernel variant \"v9\" is none of v2, v3, v4, bf16");
}

}  // namespace
}  // namespace samp::model
