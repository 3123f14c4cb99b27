#include "studio/checks.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/studio/synthetic_clips.h"

namespace samp::studio {
namespace {

using skeleton::Index;
using skeleton::Joint;
using skeleton::Skeleton;
using skeleton::Vec3;
using testing::CleanWalk;
using testing::ClipFromPoses;
using testing::GlidingRestPose;

constexpr int kFrames = 60;  // two gait cycles at 30 fps

Skeleton Body() { return *Skeleton::Create(); }

void TranslateFrame(clip::Frame* frame, const Vec3& offset) {
  for (Vec3& p : frame->joints.positions) p += offset;
}

TEST(FootSkatingTest, SlidingFeetSkateInEveryFrame) {
  const Skeleton sk = Body();
  const FootSkating s = MeasureFootSkating(GlidingRestPose(sk, 1.0f, kFrames), sk, {});
  EXPECT_EQ(s.frames_with_velocity, kFrames - 1);
  EXPECT_EQ(s.skating_frames, kFrames - 1);
  EXPECT_GT(s.Share(), kMaxSkatingShare);
  EXPECT_FALSE(s.Passes());
}

TEST(FootSkatingTest, SlowGlideBelowTheSpeedThresholdDoesNotSkate) {
  const Skeleton sk = Body();
  EXPECT_EQ(MeasureFootSkating(GlidingRestPose(sk, 0.4f, kFrames), sk, {}).skating_frames, 0);
}

TEST(FootSkatingTest, LiftedGlideDoesNotSkate) {
  const Skeleton sk = Body();
  clip::Clip clip = GlidingRestPose(sk, 1.0f, kFrames);
  for (clip::Frame& f : clip.frames) TranslateFrame(&f, Vec3(0.0f, 0.06f, 0.0f));
  EXPECT_EQ(MeasureFootSkating(clip, sk, {}).skating_frames, 0);
}

TEST(FootSkatingTest, PlantedStepsDoNotSkate) {
  const Skeleton sk = Body();
  const clip::Clip clip = CleanWalk(sk, kFrames);
  // The feet really travel: the walk is not standing still.
  for (Joint foot : {Joint::kLeftFoot, Joint::kRightFoot}) {
    EXPECT_GT(clip.frames.back().joints.positions[Index(foot)].z() -
                  clip.frames.front().joints.positions[Index(foot)].z(),
              1.0f);
  }
  const FootSkating s = MeasureFootSkating(clip, sk, {});
  EXPECT_EQ(s.frames_with_velocity, kFrames - 1);
  EXPECT_EQ(s.skating_frames, 0);
  EXPECT_TRUE(s.Passes());
}

TEST(BoneLengthErrorTest, KinematicClipIsExact) {
  const Skeleton sk = Body();
  EXPECT_LT(MeasureBoneLengthError(CleanWalk(sk, kFrames), sk).max_error_m, 1e-5);
}

TEST(BoneLengthErrorTest, StretchedShinIsFound) {
  const Skeleton sk = Body();
  clip::Clip clip = GlidingRestPose(sk, 1.0f, kFrames);
  // Lengthen the (vertical) left shin by 2 mm in frame 17: ankle and foot
  // move down together.
  for (Joint j : {Joint::kLeftAnkle, Joint::kLeftFoot}) {
    clip.frames[17].joints.positions[Index(j)].y() -= 0.002f;
  }
  const BoneLengthError e = MeasureBoneLengthError(clip, sk);
  EXPECT_NEAR(e.max_error_m, 0.002, 2e-4);
  EXPECT_EQ(e.worst_frame, 17);
  EXPECT_FALSE(e.Passes());
}

TEST(FeetBelowFloorTest, RestFeetAreOnTheFloor) {
  const Skeleton sk = Body();
  const FeetBelowFloor f = MeasureFeetBelowFloor(GlidingRestPose(sk, 1.0f, kFrames), sk, {});
  EXPECT_EQ(f.frames_beyond_tolerance, 0);
  EXPECT_LT(f.deepest_m, 1e-5);
  EXPECT_TRUE(MeasureFeetBelowFloor(CleanWalk(sk, kFrames), sk, {}).Passes());
}

TEST(FeetBelowFloorTest, FootPushedThreeCentimetresDownIsFound) {
  const Skeleton sk = Body();
  clip::Clip clip = GlidingRestPose(sk, 1.0f, kFrames);
  TranslateFrame(&clip.frames[10], Vec3(0.0f, -0.03f, 0.0f));
  const FeetBelowFloor f = MeasureFeetBelowFloor(clip, sk, {});
  EXPECT_EQ(f.frames_beyond_tolerance, 1);
  EXPECT_NEAR(f.deepest_m, 0.03, 1e-4);
  EXPECT_FALSE(f.Passes());
}

TEST(FeetBelowFloorTest, HalfCentimetreIsWithinTolerance) {
  const Skeleton sk = Body();
  clip::Clip clip = GlidingRestPose(sk, 1.0f, kFrames);
  TranslateFrame(&clip.frames[10], Vec3(0.0f, -0.005f, 0.0f));
  const FeetBelowFloor f = MeasureFeetBelowFloor(clip, sk, {});
  EXPECT_EQ(f.frames_beyond_tolerance, 0);
  EXPECT_NEAR(f.deepest_m, 0.005, 1e-4);
}

TEST(FeetBelowFloorTest, FloorHeightIsAnOption) {
  const Skeleton sk = Body();
  CheckOptions options;
  options.floor_height = 0.1f;
  EXPECT_EQ(
      MeasureFeetBelowFloor(GlidingRestPose(sk, 1.0f, 5), sk, options).frames_beyond_tolerance, 5);
}

TEST(JointLimitViolationsTest, CleanWalkIsInsideTheLimits) {
  const Skeleton sk = Body();
  const JointLimitViolations v = MeasureJointLimitViolations(CleanWalk(sk, kFrames), {});
  EXPECT_EQ(v.violations, 0) << "worst " << v.worst_deg << " deg at "
                             << skeleton::JointName(v.worst_joint) << " frame " << v.worst_frame;
}

TEST(JointLimitViolationsTest, HyperextendedKneeIsFound) {
  const Skeleton sk = Body();
  const clip::Clip clip = ClipFromPoses(sk, 10, [&sk](float t) {
    skeleton::Pose pose = skeleton::Pose::Rest(sk);
    if (t > 0.1f) {
      // Negative flexion: the shin swings forward past straight.
      pose.local_rotations[Index(Joint::kLeftKnee)] =
          skeleton::Quat(Eigen::AngleAxisf(-20.0f * 3.14159265f / 180.0f, Vec3::UnitX()));
    }
    return pose;
  });
  const JointLimitViolations v = MeasureJointLimitViolations(clip, {});
  EXPECT_EQ(v.violations, 6);  // frames 4..9 (t = 4/30 s on)
  EXPECT_EQ(v.worst_joint, Joint::kLeftKnee);
  EXPECT_NEAR(v.worst_deg, 20.0, 0.5);
  EXPECT_FALSE(v.Passes());
}

clip::Clip PelvisPath(int frames, const std::function<float(float)>& z_of_t) {
  const Skeleton sk = Body();
  return ClipFromPoses(sk, frames, [&sk, &z_of_t](float t) {
    skeleton::Pose pose = skeleton::Pose::Rest(sk);
    pose.root_position.z() += z_of_t(t);
    return pose;
  });
}

TEST(PelvisJerkTest, ConstantVelocityHasNoJerk) {
  const PelvisJerk j = MeasurePelvisJerk(PelvisPath(10, [](float t) { return 0.3f * t; }));
  EXPECT_EQ(j.samples, 7);
  EXPECT_LT(j.max, 0.01);
}

TEST(PelvisJerkTest, CubicHasItsThirdDerivative) {
  // z = a t^3: jerk 6a everywhere, and the third difference is exact.
  const PelvisJerk j = MeasurePelvisJerk(PelvisPath(10, [](float t) { return 2.0f * t * t * t; }));
  EXPECT_NEAR(j.mean, 12.0, 0.05);
  EXPECT_NEAR(j.max, 12.0, 0.05);
}

TEST(PelvisJerkTest, TooShortClipHasNoSamples) {
  const PelvisJerk j = MeasurePelvisJerk(PelvisPath(3, [](float t) { return t; }));
  EXPECT_EQ(j.samples, 0);
  EXPECT_EQ(j.mean, 0.0);
}

TEST(CheckClipTest, CleanWalkPassesEveryTarget) {
  const Skeleton sk = Body();
  absl::StatusOr<ClipReport> r = CheckClip(CleanWalk(sk, kFrames));
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->frames, kFrames);
  EXPECT_TRUE(r->Passes());
  EXPECT_GT(r->jerk.samples, 0);
}

TEST(CheckClipTest, RejectsBadFrameRate) {
  const Skeleton sk = Body();
  clip::Clip clip = CleanWalk(sk, 5);
  clip.frame_rate = 0.0f;
  EXPECT_THAT(CheckClip(clip).status().message(), ::testing::HasSubstr("clip.frame_rate"));
}

TEST(CombineReportsTest, PoolsCountsAndTakesMaxima) {
  const Skeleton sk = Body();
  const ClipReport clean = *CheckClip(CleanWalk(sk, kFrames));
  const ClipReport sliding = *CheckClip(GlidingRestPose(sk, 1.0f, 31));
  const ClipReport all = CombineReports({clean, sliding});
  EXPECT_EQ(all.frames, kFrames + 31);
  EXPECT_EQ(all.skating.frames_with_velocity, kFrames - 1 + 30);
  EXPECT_EQ(all.skating.skating_frames, 30);
  EXPECT_FALSE(all.Passes());
  EXPECT_EQ(all.jerk.max, std::max(clean.jerk.max, sliding.jerk.max));
}

TEST(LocalPoseFeaturesTest, RestPoseRelativeToItsRoot) {
  const Skeleton sk = Body();
  const clip::Clip clip = GlidingRestPose(sk, 1.0f, 3);
  const PoseFeatures x = LocalPoseFeatures(clip, 1, 0.0f);
  const int pelvis = Index(Joint::kPelvis) * 12;
  EXPECT_NEAR(x[pelvis + 0], 0.0f, 1e-5);
  EXPECT_NEAR(x[pelvis + 1], sk.RestPosition(Joint::kPelvis).y(), 1e-5);
  EXPECT_NEAR(x[pelvis + 2], 0.0f, 1e-5);
  EXPECT_NEAR(x[pelvis + 5], 1.0f, 1e-5);   // forward axis +Z
  EXPECT_NEAR(x[pelvis + 7], 1.0f, 1e-5);   // up axis +Y
  EXPECT_NEAR(x[pelvis + 11], 1.0f, 1e-4);  // 1 m/s forward
  // Frame 0 borrows frame 1's velocity.
  EXPECT_NEAR(LocalPoseFeatures(clip, 0, 0.0f)[pelvis + 11], 1.0f, 1e-4);
}

TEST(DiversityTest, IdenticalClipsHaveZeroApd) {
  const Skeleton sk = Body();
  const clip::Clip a = CleanWalk(sk, kFrames);
  const clip::Clip b = CleanWalk(sk, kFrames);
  absl::StatusOr<Diversity> d = MeasureDiversity({&a, &b, &a});
  ASSERT_TRUE(d.ok()) << d.status();
  EXPECT_EQ(d->clips, 3);
  EXPECT_EQ(d->common_frames, kFrames);
  EXPECT_EQ(d->apd, 0.0);
}

TEST(DiversityTest, IsRelativeToTheRoot) {
  const Skeleton sk = Body();
  const clip::Clip a = CleanWalk(sk, kFrames);
  clip::Clip moved = a;
  const geometry::Rigid turn = geometry::YawTranslation(1.2f, Vec3(3.0f, 0.0f, -2.0f));
  for (clip::Frame& f : moved.frames) {
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      f.joints.positions[j] = turn * f.joints.positions[j];
      f.joints.rotations[j] = skeleton::Quat(turn.linear()) * f.joints.rotations[j];
    }
  }
  EXPECT_LT(MeasureDiversity({&a, &moved})->apd, 1e-4);
}

TEST(DiversityTest, GrowsWithTheDifference) {
  const Skeleton sk = Body();
  const clip::Clip a = CleanWalk(sk, kFrames);
  const clip::Clip b = CleanWalk(sk, kFrames, 20.0f);
  const clip::Clip c = CleanWalk(sk, kFrames, 40.0f);
  const double ab = MeasureDiversity({&a, &b})->apd;
  const double ac = MeasureDiversity({&a, &c})->apd;
  EXPECT_GT(ab, 0.1);
  EXPECT_GT(ac, ab);
  // Eq. 6's normalisation: of the 6 ordered pairs of {a, a, b}, 4 differ.
  EXPECT_NEAR(MeasureDiversity({&a, &a, &b})->apd, ab * 4.0 / 6.0, 1e-6);
}

TEST(DiversityTest, UsesTheShortestClip) {
  const Skeleton sk = Body();
  const clip::Clip a = CleanWalk(sk, kFrames);
  const clip::Clip b = CleanWalk(sk, 20);
  EXPECT_EQ(MeasureDiversity({&a, &b})->common_frames, 20);
  EXPECT_EQ(MeasureDiversity({&a, &b})->apd, 0.0);
}

TEST(DiversityTest, RejectsFewerThanTwoClipsAndMixedRates) {
  const Skeleton sk = Body();
  const clip::Clip a = CleanWalk(sk, 10);
  EXPECT_THAT(MeasureDiversity({&a}).status().message(), ::testing::HasSubstr("at least 2"));
  clip::Clip b = a;
  b.frame_rate = 60.0f;
  EXPECT_THAT(MeasureDiversity({&a, &b}).status().message(),
              ::testing::HasSubstr("clips[1].frame_rate"));
}

}  // namespace
}  // namespace samp::studio
