#include "core/model/packed_layer.h"

#include <algorithm>
#include <array>
#include <cmath>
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

// Runs the whole layer on one thread into a fresh outputs x batch matrix.
Matrix ApplyAll(const PackedLayer& layer, const Matrix& in, const Matrix* gating,
                Activation activation) {
  Matrix out = Matrix::Constant(layer.outputs(), in.cols(), -123.0f);
  std::vector<float> scratch(PackedLayer::ScratchFloats(static_cast<int>(in.cols())));
  layer.Apply(in.data(), in.rows(), static_cast<int>(in.cols()),
              gating == nullptr ? nullptr : gating->data(), activation, out.data(), out.rows(), 0,
              layer.row_blocks(), scratch.data());
  return out;
}

float RelativeError(const Matrix& got, const Matrix& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-30f);
}

TEST(PackedLayerTest, DenseMatchesHandComputedValues) {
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
  const PackedLayer layer(dense);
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

TEST(PackedLayerTest, MixtureMatchesHandComputedBlend) {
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
  const PackedLayer layer(mixture);
  EXPECT_EQ(layer.experts(), 2);
  const Matrix out = ApplyAll(layer, in, &gating, Activation::kLinear);
  EXPECT_FLOAT_EQ(out(0, 0), 0.25f * 18.0f + 0.75f * -13.0f);
}

TEST(PackedLayerTest, MixtureEqualsCoreNnStackedForOddSizes) {
  SeededRandom random(7);
  // Sizes that leave partial row blocks and partial column groups.
  for (const auto& [experts, outputs, inputs, batch] :
       std::vector<std::array<int, 4>>{{3, 37, 29, 1}, {5, 70, 17, 13}, {1, 9, 40, 27}}) {
    nn::Mixture mixture;
    mixture.stacked_weight = RandomMatrix(random, Eigen::Index{experts} * outputs, inputs);
    mixture.biases = RandomMatrix(random, outputs, experts);
    const Matrix in = RandomMatrix(random, inputs, batch);
    Matrix gating = 3.0f * RandomMatrix(random, experts, batch);
    nn::SoftmaxColumns(gating);
    nn::MixtureScratch scratch;
    Matrix want;
    nn::ApplyStacked(mixture, in, gating, &scratch, &want);
    nn::Activate(Activation::kElu, want);
    const Matrix got = ApplyAll(PackedLayer(mixture), in, &gating, Activation::kElu);
    EXPECT_LT(RelativeError(got, want), 1e-5f) << experts << " " << outputs << " " << inputs;
  }
}

TEST(PackedLayerTest, BlockRangesWriteOnlyTheirRowsAndLeaveOtherMemoryAlone) {
  SeededRandom random(11);
  nn::Dense dense;
  const int outputs = 2 * PackedLayer::kRowBlock + 3;  // two full blocks and a partial one
  dense.weight = RandomMatrix(random, outputs, 19);
  dense.bias = RandomMatrix(random, outputs, 1);
  const PackedLayer layer(dense);
  ASSERT_EQ(layer.row_blocks(), 3);
  const Matrix in = RandomMatrix(random, 19, 5);
  const Matrix want = ApplyAll(layer, in, nullptr, Activation::kLinear);
  // Output rows sit inside a taller buffer (as in the engine's [z; h]
  // matrices): rows above and below must survive, also for the partial block.
  const int top = 4;
  const int bottom = 6;
  Matrix buffer = Matrix::Constant(top + outputs + bottom, in.cols(), 42.0f);
  std::vector<float> scratch(PackedLayer::ScratchFloats(5) + 3);
  for (int block = 2; block >= 0; --block) {  // any order, any split
    layer.Apply(in.data(), in.rows(), 5, nullptr, Activation::kLinear, buffer.data() + top,
                buffer.rows(), block, block + 1, scratch.data() + 3 /* unaligned */);
  }
  EXPECT_TRUE((buffer.topRows(top).array() == 42.0f).all());
  EXPECT_TRUE((buffer.bottomRows(bottom).array() == 42.0f).all());
  EXPECT_TRUE((buffer.middleRows(top, outputs).array() == want.array()).all());
}

TEST(PackedLayerTest, ColumnsAreBitIdenticalAloneAndInsideABatch) {
  SeededRandom random(3);
  nn::Mixture mixture;
  const int experts = 4;
  const int outputs = 45;
  const int inputs = 33;
  const int batch = 2 * PackedLayer::kColumnBlock + 5;
  mixture.stacked_weight = RandomMatrix(random, Eigen::Index{experts} * outputs, inputs);
  mixture.biases = RandomMatrix(random, outputs, experts);
  const Matrix in = RandomMatrix(random, inputs, batch);
  Matrix gating = RandomMatrix(random, experts, batch);
  nn::SoftmaxColumns(gating);
  const PackedLayer layer(mixture);
  const Matrix all = ApplyAll(layer, in, &gating, Activation::kElu);
  for (int b = 0; b < batch; ++b) {
    const Matrix in_b = in.col(b);
    const Matrix gating_b = gating.col(b);
    const Matrix alone = ApplyAll(layer, in_b, &gating_b, Activation::kElu);
    EXPECT_TRUE((alone.col(0).array() == all.col(b).array()).all()) << "column " << b;
  }
}

}  // namespace
}  // namespace samp::model
