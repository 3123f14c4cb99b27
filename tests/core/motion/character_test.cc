// Character on the demo room with the shipped models: commands, errors,
// continuity and the tasks of issue 7.
#include "core/motion/character.h"

#include <cmath>
#include <memory>

#include "core/motion/batch.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/motion/demo_world.h"

namespace samp::motion {
namespace {

using ::testing::HasSubstr;

class CharacterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto& world = testing::DemoWorld();
    if (!world.ok() && world.status().code() == absl::StatusCode::kNotFound) {
      GTEST_SKIP() << world.status();
    }
    ASSERT_TRUE(world.ok()) << world.status();
    world_ = *world;
  }

  std::unique_ptr<Character> Make(const Vec3& start, float heading, uint64_t seed) {
    CharacterOptions options;
    options.start_position = start;
    options.start_heading = heading;
    options.seed = seed;
    auto c = Character::Create(world_, options);
    EXPECT_TRUE(c.ok()) << c.status();
    return c.ok() ? *std::move(c) : nullptr;
  }

  std::shared_ptr<const World> world_;
  model::MotionNetScratch scratch_;
};

bool Finite(const CharacterFrame& f) {
  for (const Vec3& p : f.global_positions) {
    if (!p.allFinite()) return false;
  }
  return f.root.matrix().allFinite();
}

TEST_F(CharacterTest, StandsIdleInPlace) {
  auto c = Make(Vec3(0, 0, 0), 0.0f, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->phase(), Phase::kIdle);
  const Vec3 start = c->current().root.translation();
  for (int f = 0; f < 90; ++f) {
    auto frame = c->Step(&scratch_);
    ASSERT_TRUE(frame.ok()) << frame.status();
    ASSERT_TRUE(Finite(*frame));
    EXPECT_NEAR(frame->time, (f + 1) * kFrameSeconds, 1e-9);
  }
  EXPECT_LT((c->current().root.translation() - start).norm(), 0.5f);
  EXPECT_NEAR(c->current().root.translation().y(), 0.0f, 1e-4f);
  EXPECT_GT(c->current().global_positions[0].y(), 0.75f);
}

}  // namespace
}  // namespace samp::motion
