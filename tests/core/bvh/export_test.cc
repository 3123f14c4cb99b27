#include "core/bvh/export.h"

#include <cmath>
#include <cstdio>
#include <random>

#include "core/bvh/bvh.h"
#include "core/bvh/retarget.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::bvh {
namespace {

using skeleton::Index;
using skeleton::Joint;

// A second of varied motion: the pelvis travels and turns, every joint
// rotates by up to ~60 degrees about a random axis.
std::vector<skeleton::Pose> RandomMotion(const skeleton::Skeleton& s, int frames) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<skeleton::Pose> poses;
  for (int f = 0; f < frames; ++f) {
    skeleton::Pose p = skeleton::Pose::Rest(s);
    p.root_position += geometry::Vec3(0.03f * f, 0.02f * unit(rng), 0.05f * f);
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      const geometry::Vec3 axis(unit(rng), unit(rng), unit(rng));
      p.local_rotations[j] =
          geometry::Quat(Eigen::AngleAxisf(1.05f * unit(rng), axis.normalized()));
    }
    poses.push_back(p);
  }
  return poses;
}

TEST(ExportBvhTest, WritesOurJointsDepthFirstWithRootPositionChannels) {
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  ASSERT_TRUE(s.ok());
  absl::StatusOr<Bvh> bvh = ExportBvh(*s, {skeleton::Pose::Rest(*s)});
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  ASSERT_EQ(bvh->joints.size(), 22u);
  EXPECT_EQ(bvh->joints[0].name, "pelvis");
  EXPECT_EQ(bvh->NumChannels(), 6 + 21 * 3);
  EXPECT_NEAR(bvh->frame_time, 1.0 / 30.0, 1e-12);
  EXPECT_TRUE(ValidateBvh(*bvh).ok());
  // The BVH's rest pose is our rest pose.
  const BvhGlobalPose rest = EvaluateFrame(*bvh, 0);
  for (int i = 0; i < 22; ++i) {
    absl::StatusOr<Joint> j = skeleton::ParseJointName(bvh->joints[i].name);
    ASSERT_TRUE(j.ok());
    EXPECT_LT((rest.positions[i] - s->RestPosition(*j)).norm(), 1e-6) << bvh->joints[i].name;
  }
}

TEST(ExportBvhTest, ExportThenImportReproducesJointPositionsWithinAMillimetre) {
  skeleton::Proportions proportions;
  proportions.height = 1.62f;
  proportions.arm_ratio = 1.1f;
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create(proportions);
  ASSERT_TRUE(s.ok());
  const std::vector<skeleton::Pose> poses = RandomMotion(*s, 30);
  for (RotationOrder order : {RotationOrder::kZXY, RotationOrder::kXYZ}) {
    ExportOptions options;
    options.rotation_order = order;
    absl::StatusOr<Bvh> bvh = ExportBvh(*s, poses, options);
    ASSERT_TRUE(bvh.ok()) << bvh.status();
    absl::StatusOr<std::string> text = WriteBvh(*bvh);
    ASSERT_TRUE(text.ok()) << text.status();
    absl::StatusOr<Bvh> back = ParseBvh(*text);
    ASSERT_TRUE(back.ok()) << back.status();
    RetargetOptions retarget;
    retarget.metres_per_unit = 1.0f;
    absl::StatusOr<RetargetedMotion> motion = Retarget(*back, SampMapping(), *s, retarget);
    ASSERT_TRUE(motion.ok()) << motion.status();
    ASSERT_EQ(motion->frames.size(), poses.size());
    float worst_position = 0.0f;
    float worst_angle = 0.0f;  // radians
    for (size_t f = 0; f < poses.size(); ++f) {
      const skeleton::GlobalPose expected = skeleton::ForwardKinematics(*s, poses[f]);
      for (int j = 0; j < skeleton::kJointCount; ++j) {
        worst_position = std::max(worst_position,
                                  (motion->frames[f].positions[j] - expected.positions[j]).norm());
        worst_angle = std::max(
            worst_angle, motion->frames[f].rotations[j].angularDistance(expected.rotations[j]));
      }
    }
    EXPECT_LT(worst_position, 1e-3f);
    EXPECT_LT(worst_angle, 0.01f * M_PI / 180);
    std::printf("worst position error %.3g m, rotation error %.3g deg\n", worst_position,
                worst_angle * 180 / M_PI);
  }
}

TEST(ExportBvhTest, RejectsBadInput) {
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create();
  ASSERT_TRUE(s.ok());
  ExportOptions options;
  options.frame_rate = 0.0;
  EXPECT_THAT(ExportBvh(*s, {}, options).status().message(), ::testing::HasSubstr("frame_rate"));
  skeleton::Pose bad = skeleton::Pose::Rest(*s);
  bad.root_position.x() = std::nanf("");
  EXPECT_THAT(ExportBvh(*s, {skeleton::Pose::Rest(*s), bad}).status().message(),
              ::testing::HasSubstr("poses[1].root_position"));
}

TEST(ExportClipBvhTest, ReproducesTheClipsJointsAtItsFrameRate) {
  skeleton::Proportions proportions;
  proportions.height = 1.84f;
  proportions.leg_ratio = 1.08f;
  absl::StatusOr<skeleton::Skeleton> s = skeleton::Skeleton::Create(proportions);
  ASSERT_TRUE(s.ok());
  clip::Clip clip;
  clip.proportions = proportions;
  clip.frame_rate = 30.0f;
  for (const skeleton::Pose& pose : RandomMotion(*s, 20)) {
    clip::Frame frame;
    frame.joints = skeleton::ForwardKinematics(*s, pose);
    frame.root = skeleton::RootFrame(frame.joints, 0.0f);
    clip.frames.push_back(frame);
  }
  absl::StatusOr<Bvh> bvh = ExportClipBvh(clip);
  ASSERT_TRUE(bvh.ok()) << bvh.status();
  EXPECT_EQ(bvh->num_frames, 20);
  absl::StatusOr<Bvh> back = ParseBvh(*WriteBvh(*bvh));
  ASSERT_TRUE(back.ok()) << back.status();
  RetargetOptions options;
  options.metres_per_unit = 1.0f;
  absl::StatusOr<RetargetedMotion> motion = Retarget(*back, SampMapping(), *s, options);
  ASSERT_TRUE(motion.ok()) << motion.status();
  ASSERT_EQ(motion->frames.size(), clip.frames.size());
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      EXPECT_LT((motion->frames[f].positions[j] - clip.frames[f].joints.positions[j]).norm(),
                1e-3f);
    }
  }
  clip.frame_rate = -1.0f;
  EXPECT_FALSE(ExportClipBvh(clip).ok());
}

}  // namespace
}  // namespace samp::bvh
