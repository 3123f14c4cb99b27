#include "core/motion/foot_contact.h"

#include <cmath>

#include "gtest/gtest.h"

namespace samp::motion {
namespace {

using skeleton::Joint;

constexpr float kDt = 1.0f / 30.0f;

skeleton::Skeleton Body() { return *skeleton::Skeleton::Create(); }

Vec3 At(const skeleton::Skeleton& sk, const skeleton::Pose& pose, Joint joint) {
  return skeleton::ForwardKinematics(sk, pose).positions[skeleton::Index(joint)];
}

clip::ContactLabels FeetDown() { return {0, 0, 0, 1, 1}; }
clip::ContactLabels FeetUp() { return {0, 0, 0, 0, 0}; }

float Level(const Vec3&) { return 0.0f; }

TEST(FootContactTest, SunkFeetComeUpToTheirFlatHeightWithTheBody) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  pose.root_position.y() -= 0.06f;  // the whole body 6 cm into the floor
  skeleton::Pose out = pose;
  for (int f = 0; f < 30; ++f) {
    out = pose;
    contact.Apply(sk, FeetDown(), /*grounded=*/true, kDt, Level, &out);
  }
  EXPECT_NEAR(contact.lift(), 0.06f, 0.005f);
  EXPECT_NEAR(At(sk, out, Joint::kLeftAnkle).y(), sk.ankle_height(), 0.005f);
  EXPECT_NEAR(At(sk, out, Joint::kRightAnkle).y(), sk.ankle_height(), 0.005f);
  EXPECT_GT(At(sk, out, Joint::kLeftFoot).y(), 0.0f);
}

TEST(FootContactTest, SeatedTheBodyStaysButNoFootJointGoesUnderTheFloor) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  pose.root_position.y() -= 0.10f;
  const float pelvis = pose.root_position.y();
  skeleton::Pose out = pose;
  for (int f = 0; f < 10; ++f) {
    out = pose;
    contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, Level, &out);
  }
  EXPECT_NEAR(out.root_position.y(), pelvis, 1e-6f);
  const skeleton::GlobalPose g = skeleton::ForwardKinematics(sk, out);
  for (Joint j : {Joint::kLeftAnkle, Joint::kRightAnkle, Joint::kLeftFoot, Joint::kRightFoot}) {
    EXPECT_GT(g.positions[skeleton::Index(j)].y(), -0.01f) << skeleton::JointName(j);
  }
}

// The network's foot slides 1 cm a frame while labelled in contact (the
// body 5 cm into the floor after the landing, so the surface lifts the
// ankles and the knees bend, leaving the legs room to reach back):
// the streamed ankle and ball stay where the foot landed once the lock has
// blended in, and the body above it moves on.
TEST(FootContactTest, ALockedFootStaysWhereItLandedWhileTheNetworkSlidesIt) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  const skeleton::Pose rest = skeleton::Pose::Rest(sk);
  Vec3 landed_ankle = Vec3::Zero(), landed_ball = Vec3::Zero();
  for (int f = 0; f < 12; ++f) {
    skeleton::Pose out = rest;
    out.root_position.z() += 0.01f * static_cast<float>(f);
    if (f > 0) out.root_position.y() -= 0.05f;
    contact.Apply(sk, FeetDown(), /*grounded=*/false, kDt, Level, &out);
    const Vec3 ankle = At(sk, out, Joint::kLeftAnkle);
    const Vec3 ball = At(sk, out, Joint::kLeftFoot);
    if (f == 0) {
      landed_ankle = ankle;
      landed_ball = ball;
    }
    if (f >= 3) {
      EXPECT_LT(std::hypot(ankle.x() - landed_ankle.x(), ankle.z() - landed_ankle.z()), 1e-3f)
          << "frame " << f;
      EXPECT_LT(std::hypot(ball.x() - landed_ball.x(), ball.z() - landed_ball.z()), 2e-3f)
          << "frame " << f;
    }
  }
  EXPECT_TRUE(contact.locked(0));
  EXPECT_TRUE(contact.locked(1));
}

// Lifting the foot (label off) blends the foot back to the network's over
// blend_out_frames: no frame jumps further than its share of the gap plus
// the motion itself, and the foot ends where the network has it.
TEST(FootContactTest, ReleasingALockBlendsOutWithoutAPop) {
  const skeleton::Skeleton sk = Body();
  FootContactOptions options;
  FootContact contact(options);
  const skeleton::Pose rest = skeleton::Pose::Rest(sk);
  auto far_below = [](const Vec3&) { return -1.0f; };
  float previous = 0.0f, network = 0.0f;
  for (int f = 0; f < 20; ++f) {
    skeleton::Pose out = rest;
    out.root_position.z() += 0.01f * static_cast<float>(f);
    if (f > 0) out.root_position.y() -= 0.05f;
    network = At(sk, out, Joint::kLeftAnkle).z();
    const clip::ContactLabels labels = f < 10 ? FeetDown() : FeetUp();
    contact.Apply(sk, labels, /*grounded=*/false, kDt, far_below, &out);
    const float z = At(sk, out, Joint::kLeftAnkle).z();
    if (f > 0) {
      // The lock holds the foot up to 1 cm a frame behind the network's.
      const float gap = 0.01f * static_cast<float>(f);
      EXPECT_LT(std::fabs(z - previous),
                gap / static_cast<float>(options.blend_out_frames) + 0.011f)
          << "frame " << f;
    }
    previous = z;
  }
  EXPECT_FALSE(contact.locked(0));
  EXPECT_NEAR(previous, network, 1e-3f);
}

TEST(FootContactTest, AFootInsideFurnitureStandsOnItsTop) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  // A step 5 cm high under the left foot only (left is +X).
  auto step = [](const Vec3& p) { return p.x() > 0.05f ? 0.05f : 0.0f; };
  skeleton::Pose out = pose;
  contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, step, &out);
  EXPECT_GT(At(sk, out, Joint::kLeftAnkle).y(), 0.05f + 0.8f * sk.ankle_height());
  EXPECT_GT(At(sk, out, Joint::kLeftFoot).y(), 0.05f);
  EXPECT_NEAR(At(sk, out, Joint::kRightAnkle).y(), sk.ankle_height(), 1e-3f);
}

}  // namespace
}  // namespace samp::motion
