// The default models in models/ (their cards: models/*.md) load with this
// build's engine and feature layout and give sane output: a file that a
// layout change, a bad retraining or a broken copy made unusable fails here,
// not in the service.
#include <cmath>
#include <string>

#include "core/base/seeded_random.h"
#include "core/model/feature_layout.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "gtest/gtest.h"

namespace samp::model {
namespace {

const std::string kModels = SAMP_SOURCE_DIR "/models/";

TEST(ShippedModelsTest, MotionNetLoadsAndPredictsAFrameNearTheData) {
  auto net = MotionNet::Load(kModels + "motionnet.safetensors");
  ASSERT_TRUE(net.ok()) << net.status();
  const MotionNetArchitecture& a = (*net)->architecture();
  EXPECT_EQ(a.state_size, FeatureLayout::kMotionSize);
  EXPECT_EQ(a.interaction_size, FeatureLayout::kInteractionSize);
  // The average training frame in, z = 0: the prediction must lie within a
  // few deviations of the average output (a broken or foreign file does not).
  const MotionNetNormalization& n = (*net)->normalization();
  nn::Matrix x = n.x_mean, i = n.i_mean, z = nn::Matrix::Zero(a.latent_size, 1);
  MotionNetScratch scratch;
  nn::Matrix y;
  ASSERT_TRUE((*net)->Evaluate(x, i, z, &scratch, &y).ok());
  ASSERT_TRUE(y.allFinite());
  const nn::Vector deviations = ((y.col(0) - n.y_mean).array() / n.y_std.array()).abs();
  EXPECT_LT(deviations.maxCoeff(), 5.0f);
}

TEST(ShippedModelsTest, GoalNetLoadsAndSamplesGoalsNearTheObject) {
  auto net = GoalNet::Load(kModels + "goalnet.safetensors");
  ASSERT_TRUE(net.ok()) << net.status();
  const GoalNetNormalization& n = (*net)->normalization();
  base::SeededRandom random(1);
  GoalNetScratch scratch;
  nn::Matrix goals;
  ASSERT_TRUE((*net)->SampleGoals(n.i_mean, 10, &random, &scratch, &goals).ok());
  ASSERT_EQ(goals.cols(), 10);
  for (int g = 0; g < goals.cols(); ++g) {
    SCOPED_TRACE(g);
    ASSERT_TRUE(goals.col(g).allFinite());
    // Relative to the object's centre: within 2 m. The mean grid is no one
    // object, so the decoded forward is an average of directions (about 0.4
    // long; the runtime normalises it): defined, and not beyond unit length.
    EXPECT_LT(goals.col(g).head<3>().norm(), 2.0f);
    EXPECT_GT(goals.col(g).tail<3>().norm(), 0.2f);
    EXPECT_LT(goals.col(g).tail<3>().norm(), 1.5f);
  }
}

}  // namespace
}  // namespace samp::model
