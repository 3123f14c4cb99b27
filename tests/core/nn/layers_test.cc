#include "core/nn/layers.h"

#include <cmath>
#include <limits>

#include "core/base/seeded_random.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::nn {
namespace {

using ::samp::base::SeededRandom;
using ::testing::HasSubstr;

Matrix RandomMatrix(SeededRandom& random, Eigen::Index rows, Eigen::Index cols) {
  Matrix m(rows, cols);
  for (Eigen::Index j = 0; j < cols; ++j) {
    for (Eigen::Index i = 0; i < rows; ++i) m(i, j) = random.Uniform(-1.0f, 1.0f);
  }
  return m;
}

Mixture RandomMixture(SeededRandom& random, int experts, int inputs, int outputs) {
  Mixture layer;
  layer.stacked_weight = RandomMatrix(random, Eigen::Index{experts} * outputs, inputs);
  layer.biases = RandomMatrix(random, outputs, experts);
  return layer;
}

// Gating weights as the network produces them: a softmax of logits.
Matrix RandomGating(SeededRandom& random, int experts, Eigen::Index batch) {
  Matrix gating = 3.0f * RandomMatrix(random, experts, batch);
  SoftmaxColumns(gating);
  return gating;
}

TEST(ActivationTest, NamesRoundTripThroughParse) {
  for (Activation activation : {Activation::kLinear, Activation::kElu, Activation::kRelu}) {
    absl::StatusOr<Activation> parsed = ParseActivation(ActivationName(activation));
    ASSERT_TRUE(parsed.ok()) << parsed.status();
    EXPECT_EQ(*parsed, activation);
  }
  EXPECT_EQ(ActivationName(Activation::kElu), "elu");
}

TEST(ActivationTest, ParseRejectsUnknownNameAndNamesIt) {
  absl::StatusOr<Activation> parsed = ParseActivation("tanh");
  ASSERT_FALSE(parsed.ok());
  EXPECT_EQ(parsed.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(parsed.status().message(), HasSubstr("\"tanh\""));
  EXPECT_FALSE(ParseActivation("ELU").ok());
}

TEST(ActivationTest, EluIsIdentityAboveZeroAndExpm1AtOrBelow) {
  Matrix values(6, 1);
  values << -20.0f, -2.0f, -1e-3f, 0.0f, 1e-3f, 3.5f;
  Activate(Activation::kElu, values);
  EXPECT_NEAR(values(0), -1.0f, 1e-7f);
  EXPECT_NEAR(values(1), -0.864664717f, 1e-6f);     // e^-2 - 1
  EXPECT_NEAR(values(2), -9.995001666e-4f, 1e-9f);  // expm1, not exp - 1
  EXPECT_EQ(values(3), 0.0f);
  EXPECT_EQ(values(4), 1e-3f);
  EXPECT_EQ(values(5), 3.5f);
}

TEST(ActivationTest, ReluClampsNegativesAndKeepsPositives) {
  Matrix values(2, 2);
  values << -1.5f, 0.0f, 2.25f, -1e-20f;
  Activate(Activation::kRelu, values);
  EXPECT_EQ(values(0, 0), 0.0f);
  EXPECT_EQ(values(0, 1), 0.0f);
  EXPECT_EQ(values(1, 0), 2.25f);
  EXPECT_EQ(values(1, 1), 0.0f);
}

TEST(ActivationTest, LinearLeavesValuesUnchanged) {
  Matrix values(1, 3);
  values << -4.0f, 0.0f, 7.0f;
  const Matrix before = values;
  Activate(Activation::kLinear, values);
  EXPECT_EQ(values, before);
}

TEST(ActivationTest, ActsOnlyOnTheGivenBlock) {
  Matrix values = Matrix::Constant(4, 3, -1.0f);
  Activate(Activation::kRelu, values.topRows(2));
  EXPECT_EQ(values.topRows(2), Matrix::Zero(2, 3));
  EXPECT_EQ(values.bottomRows(2), Matrix::Constant(2, 3, -1.0f));
}

TEST(SoftmaxColumnsTest, MatchesHandComputedValues) {
  Matrix logits(3, 1);
  logits << 0.0f, std::log(2.0f), std::log(3.0f);
  SoftmaxColumns(logits);
  EXPECT_NEAR(logits(0), 1.0f / 6.0f, 1e-6f);
  EXPECT_NEAR(logits(1), 2.0f / 6.0f, 1e-6f);
  EXPECT_NEAR(logits(2), 3.0f / 6.0f, 1e-6f);
}

TEST(SoftmaxColumnsTest, HugeLogitsDoNotOverflow) {
  Matrix logits(3, 2);
  logits.col(0) << 1000.0f, 1000.0f, 0.0f;
  logits.col(1) << -3e38f, 3e38f, 88.0f;
  SoftmaxColumns(logits);
  EXPECT_TRUE(logits.allFinite());
  EXPECT_NEAR(logits(0, 0), 0.5f, 1e-6f);
  EXPECT_NEAR(logits(1, 0), 0.5f, 1e-6f);
  EXPECT_EQ(logits(2, 0), 0.0f);
  EXPECT_EQ(logits(0, 1), 0.0f);
  EXPECT_EQ(logits(1, 1), 1.0f);
  EXPECT_EQ(logits(2, 1), 0.0f);
}

TEST(SoftmaxColumnsTest, EachColumnIsNormalisedOnItsOwn) {
  SeededRandom random(7);
  Matrix logits = 10.0f * RandomMatrix(random, 5, 4);
  SoftmaxColumns(logits);
  for (Eigen::Index b = 0; b < logits.cols(); ++b) {
    EXPECT_NEAR(logits.col(b).sum(), 1.0f, 1e-6f);
    EXPECT_GE(logits.col(b).minCoeff(), 0.0f);
  }
}

TEST(DenseTest, MatchesHandComputedProduct) {
  Dense layer;
  layer.weight.resize(2, 3);
  layer.weight << 1.0f, 2.0f, 3.0f,  //
      -1.0f, 0.5f, 0.0f;
  layer.bias.resize(2);
  layer.bias << 0.25f, -2.0f;
  Matrix in(3, 2);
  in.col(0) << 1.0f, 1.0f, 1.0f;
  in.col(1) << 2.0f, -1.0f, 0.5f;
  Matrix out;
  Apply(layer, in, &out);
  ASSERT_EQ(out.rows(), 2);
  ASSERT_EQ(out.cols(), 2);
  EXPECT_FLOAT_EQ(out(0, 0), 6.25f);  // 1 + 2 + 3 + 0.25
  EXPECT_FLOAT_EQ(out(1, 0), -2.5f);  // -1 + 0.5 - 2
  EXPECT_FLOAT_EQ(out(0, 1), 1.75f);  // 2 - 2 + 1.5 + 0.25
  EXPECT_FLOAT_EQ(out(1, 1), -4.5f);  // -2 - 0.5 - 2
  EXPECT_EQ(layer.inputs(), 3);
  EXPECT_EQ(layer.outputs(), 2);
}

TEST(DenseTest, AcceptsABlockOfColumnsAsInput) {
  Dense layer;
  layer.weight = Matrix::Identity(2, 2);
  layer.bias = Vector::Zero(2);
  Matrix in(2, 4);
  in << 1, 2, 3, 4, 5, 6, 7, 8;
  Matrix out;
  Apply(layer, in.middleCols(1, 2), &out);
  EXPECT_EQ(out, in.middleCols(1, 2));
}

TEST(MixtureTest, BlendsExpertsByGatingWeights) {
  // Two experts, 1 output, 2 inputs.
  Mixture layer;
  layer.stacked_weight.resize(2, 2);
  layer.stacked_weight << 1.0f, 2.0f,  // W_0
      -3.0f, 4.0f;                     // W_1
  layer.biases.resize(1, 2);
  layer.biases << 10.0f, 20.0f;
  Matrix in(2, 2);
  in.col(0) << 1.0f, 1.0f;
  in.col(1) << 2.0f, 0.0f;
  Matrix gating(2, 2);
  gating.col(0) << 0.25f, 0.75f;
  gating.col(1) << 1.0f, 0.0f;
  // Column 0: W = 0.25 W_0 + 0.75 W_1 = [-2, 3.5], b = 17.5 -> 1.5 + 17.5 = 19.
  // Column 1: W = W_0, b = 10 -> 2 + 10 = 12.
  MixtureScratch scratch;
  Matrix stacked, blended;
  ApplyStacked(layer, in, gating, &scratch, &stacked);
  ApplyBlended(layer, in, gating, &scratch, &blended);
  ASSERT_EQ(stacked.rows(), 1);
  ASSERT_EQ(stacked.cols(), 2);
  EXPECT_FLOAT_EQ(stacked(0, 0), 19.0f);
  EXPECT_FLOAT_EQ(stacked(0, 1), 12.0f);
  EXPECT_FLOAT_EQ(blended(0, 0), 19.0f);
  EXPECT_FLOAT_EQ(blended(0, 1), 12.0f);
  EXPECT_EQ(layer.experts(), 2);
  EXPECT_EQ(layer.inputs(), 2);
  EXPECT_EQ(layer.outputs(), 1);
}

TEST(MixtureTest, StackedEqualsPerCharacterBlendingOnRandomLayers) {
  SeededRandom random(2024);
  for (int trial = 0; trial < 8; ++trial) {
    const int experts = random.UniformInt(1, 12);
    const int inputs = random.UniformInt(1, 70);
    const int outputs = random.UniformInt(1, 50);
    const Mixture layer = RandomMixture(random, experts, inputs, outputs);
    for (int batch : {1, 3, 17}) {
      const Matrix in = RandomMatrix(random, inputs, batch);
      const Matrix gating = RandomGating(random, experts, batch);
      MixtureScratch scratch;
      Matrix stacked, blended;
      ApplyStacked(layer, in, gating, &scratch, &stacked);
      ApplyBlended(layer, in, gating, &scratch, &blended);
      ASSERT_EQ(stacked.rows(), outputs);
      ASSERT_EQ(stacked.cols(), batch);
      ASSERT_EQ(blended.rows(), outputs);
      ASSERT_EQ(blended.cols(), batch);
      for (int b = 0; b < batch; ++b) {
        // An independent double-precision evaluation of sum_k w_k (W_k x + b_k).
        Eigen::VectorXd expected = Eigen::VectorXd::Zero(outputs);
        for (int k = 0; k < experts; ++k) {
          expected +=
              static_cast<double>(gating(k, b)) *
              (layer.stacked_weight.middleRows(Eigen::Index{k} * outputs, outputs).cast<double>() *
                   in.col(b).cast<double>() +
               layer.biases.col(k).cast<double>());
        }
        const double scale = std::max(expected.norm(), 1e-3);
        EXPECT_LE((stacked.col(b).cast<double>() - expected).norm(), 1e-5 * scale)
            << "experts " << experts << " inputs " << inputs << " outputs " << outputs << " batch "
            << batch << " column " << b;
        EXPECT_LE((blended.col(b).cast<double>() - expected).norm(), 1e-5 * scale);
        EXPECT_LE((stacked.col(b) - blended.col(b)).norm(), 1e-5 * blended.col(b).norm() + 1e-6);
      }
    }
  }
}

TEST(MixtureTest, SteadyStateReusesOutputAndScratchStorage) {
  SeededRandom random(5);
  const Mixture layer = RandomMixture(random, 4, 33, 21);
  const Matrix in = RandomMatrix(random, 33, 9);
  const Matrix gating = RandomGating(random, 4, 9);
  MixtureScratch scratch;
  Matrix out;

  ApplyStacked(layer, in, gating, &scratch, &out);
  const float* out_data = out.data();
  const float* expert_data = scratch.expert_outputs.data();
  const Matrix first = out;
  for (int frame = 0; frame < 3; ++frame) {
    ApplyStacked(layer, in, gating, &scratch, &out);
    EXPECT_EQ(out.data(), out_data);
    EXPECT_EQ(scratch.expert_outputs.data(), expert_data);
    EXPECT_EQ(out, first);  // nothing accumulates across calls
  }

  Matrix blended;
  ApplyBlended(layer, in, gating, &scratch, &blended);
  const float* blended_data = blended.data();
  const float* weight_data = scratch.blended_weight.data();
  const float* bias_data = scratch.blended_bias.data();
  const Matrix first_blended = blended;
  for (int frame = 0; frame < 3; ++frame) {
    ApplyBlended(layer, in, gating, &scratch, &blended);
    EXPECT_EQ(blended.data(), blended_data);
    EXPECT_EQ(scratch.blended_weight.data(), weight_data);
    EXPECT_EQ(scratch.blended_bias.data(), bias_data);
    EXPECT_EQ(blended, first_blended);
  }
}

TEST(DenseTest, SteadyStateReusesOutputStorage) {
  SeededRandom random(6);
  Dense layer;
  layer.weight = RandomMatrix(random, 12, 7);
  layer.bias = RandomMatrix(random, 12, 1);
  const Matrix in = RandomMatrix(random, 7, 5);
  Matrix out;
  Apply(layer, in, &out);
  const float* data = out.data();
  const Matrix first = out;
  Apply(layer, in, &out);
  EXPECT_EQ(out.data(), data);
  EXPECT_EQ(out, first);
}

TEST(MixtureDeathTest, SizeMismatchAbortsNamingTheArgument) {
  SeededRandom random(8);
  const Mixture layer = RandomMixture(random, 3, 5, 4);
  MixtureScratch scratch;
  Matrix out;
  const Matrix wrong_in = RandomMatrix(random, 6, 2);
  const Matrix gating = RandomGating(random, 3, 2);
  EXPECT_DEATH(ApplyStacked(layer, wrong_in, gating, &scratch, &out), "in.rows\\(\\) is 6");
  const Matrix in = RandomMatrix(random, 5, 2);
  const Matrix wrong_gating = RandomGating(random, 2, 2);
  EXPECT_DEATH(ApplyBlended(layer, in, wrong_gating, &scratch, &out), "gating.rows\\(\\) is 2");
  Dense dense;
  dense.weight = Matrix::Zero(2, 3);
  dense.bias = Vector::Zero(2);
  EXPECT_DEATH(Apply(dense, in, &out), "in.rows\\(\\) is 5");
}

}  // namespace
}  // namespace samp::nn
