// Our decoders against libtorch evaluating the same weights (built only
// where libtorch is installed).
#include <algorithm>

#include "core/base/seeded_random.h"
#include "core/model/goal_net.h"
#include "core/model/latent.h"
#include "core/model/motion_net.h"
#include "core/model/task_runner.h"
#include "gtest/gtest.h"
#include "tests/core/model/odd_architecture.h"
#include "tests/core/model/torch_reference.h"

namespace samp::model {
namespace {

using nn::Matrix;
using ::samp::base::SeededRandom;

float RelativeError(const Matrix& got, const Matrix& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-30f);
}

Matrix RandomMatrix(SeededRandom& random, int rows, int cols, float bound) {
  Matrix m(rows, cols);
  for (int c = 0; c < cols; ++c) {
    for (int r = 0; r < rows; ++r) m(r, c) = random.Uniform(-bound, bound);
  }
  return m;
}

class TorchComparisonTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { torch_reference::ConfigureTorchThreads(1, 1); }
};

void ExpectMotionNetMatchesTorch(const MotionNetArchitecture& a, int batch) {
  auto net = MotionNet::Random(a, 17);
  ASSERT_TRUE(net.ok()) << net.status();
  SeededRandom random(18);
  const Matrix x = RandomMatrix(random, a.state_size, batch, 2.0f);
  const Matrix i = RandomMatrix(random, a.interaction_size, batch, 2.0f);
  Matrix z(a.latent_size, batch);
  for (int b = 0; b < batch; ++b) DrawLatent(kMotionNetLatentSigma, &random, z.col(b));

  MotionNetScratch scratch;
  Matrix ours;
  ThreadTeam team(2);
  ASSERT_TRUE((*net)->Evaluate(x, i, z, &scratch, &ours, &team).ok());
  torch_reference::TorchMotionNet torch_net(**net);
  Matrix theirs;
  torch_net.Evaluate(x, i, z, &theirs);
  ASSERT_EQ(theirs.rows(), ours.rows());
  ASSERT_EQ(theirs.cols(), ours.cols());
  EXPECT_LT(RelativeError(ours, theirs), 1e-4f);
  // Not trivially equal because both are constant: the characters differ.
  EXPECT_GT((ours.col(0) - ours.col(1)).cwiseAbs().maxCoeff(), 1e-3f);
}

TEST_F(TorchComparisonTest, FullSizeMotionNetEqualsLibtorch) {
  ExpectMotionNetMatchesTorch(MotionNetArchitecture(), 7);
}

TEST_F(TorchComparisonTest, OddSizedMotionNetEqualsLibtorch) {
  ExpectMotionNetMatchesTorch(testing::OddArchitecture(), 30);
}

TEST_F(TorchComparisonTest, GoalNetEqualsLibtorch) {
  auto net = GoalNet::Random(GoalNetArchitecture(), 19);
  ASSERT_TRUE(net.ok()) << net.status();
  SeededRandom random(20);
  const nn::Vector grid = RandomMatrix(random, 2048, 1, 1.5f);
  Matrix z(3, 100);
  for (int g = 0; g < 100; ++g) DrawLatent(kGoalNetLatentSigma, &random, z.col(g));
  GoalNetScratch scratch;
  Matrix ours, theirs;
  ASSERT_TRUE((*net)->Decode(grid, z, &scratch, &ours).ok());
  torch_reference::TorchGoalNet torch_net(**net);
  torch_net.Decode(grid, z, &theirs);
  EXPECT_LT(RelativeError(ours, theirs), 1e-4f);
}

}  // namespace
}  // namespace samp::model
