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
Vec3 NoExit(const Vec3&) { return Vec3::Zero(); }

TEST(FootContactTest, SunkFeetComeUpToTheirFlatHeightWithTheBody) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  pose.root_position.y() -= 0.06f;  // the whole body 6 cm into the floor
  skeleton::Pose out = pose;
  for (int f = 0; f < 30; ++f) {
    out = pose;
    contact.Apply(sk, FeetDown(), /*grounded=*/true, kDt, Level, NoExit, &out);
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
    contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, Level, NoExit, &out);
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
    contact.Apply(sk, FeetDown(), /*grounded=*/false, kDt, Level, NoExit, &out);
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
    contact.Apply(sk, labels, /*grounded=*/false, kDt, far_below, NoExit, &out);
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
  contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, step, NoExit, &out);
  EXPECT_GT(At(sk, out, Joint::kLeftAnkle).y(), 0.05f + 0.8f * sk.ankle_height());
  EXPECT_GT(At(sk, out, Joint::kLeftFoot).y(), 0.05f);
  EXPECT_NEAR(At(sk, out, Joint::kRightAnkle).y(), sk.ankle_height(), 1e-3f);
}

// The network glides the whole body 1 cm a frame for 2 s with the feet
// labelled in contact (a shuffle): past max_drift the lock is dragged
// along, so the shown foot never moves further in a frame than the
// network's does and trails it by max_drift at most. (Letting go and
// locking again stepped it by a sixth of the drift every other frame.)
TEST(FootContactTest, AGlidingNetworkDragsTheLockWithoutSteps) {
  const skeleton::Skeleton sk = Body();
  FootContactOptions options;
  FootContact contact(options);
  const skeleton::Pose rest = skeleton::Pose::Rest(sk);
  float previous = 0.0f;
  for (int f = 0; f < 60; ++f) {
    skeleton::Pose out = rest;
    out.root_position.z() += 0.01f * static_cast<float>(f);
    const float network = At(sk, out, Joint::kLeftAnkle).z();
    contact.Apply(sk, FeetDown(), /*grounded=*/false, kDt, Level, NoExit, &out);
    const float z = At(sk, out, Joint::kLeftAnkle).z();
    if (f > 0) {
      EXPECT_LE(std::fabs(z - previous), 0.0105f) << "frame " << f;
    }
    EXPECT_LE(network - z, options.max_drift + 1e-3f) << "frame " << f;
    previous = z;
  }
  EXPECT_TRUE(contact.locked(0));
}

// A bed's frame under its mattress: the left ankle raised out of the frame
// (top 0.10 m) lands in the mattress (0.12 to 0.30 m) and must be asked
// again, up onto the mattress's top.
TEST(FootContactTest, AFootRaisedOutOfOneSolidIntoAnotherClearsBoth) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  skeleton::Pose pose = skeleton::Pose::Rest(sk);
  auto stacked = [](const Vec3& p) {
    if (p.x() <= 0.05f) return 0.0f;
    if (p.y() < 0.10f) return 0.10f;
    if (p.y() < 0.30f) return 0.30f;
    return 0.0f;  // above both: the floor is the surface beneath
  };
  skeleton::Pose out = pose;
  contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, stacked, NoExit, &out);
  EXPECT_GT(At(sk, out, Joint::kLeftAnkle).y(), 0.30f + 0.8f * sk.ankle_height());
}

// A ledge 0.2 m high just in front of the left ankle: the ball is too far
// below it for the ankle's pitch, so the ankle rises with it.
TEST(FootContactTest, ABallThatPitchingCannotClearLiftsTheAnkle) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  const skeleton::Pose pose = skeleton::Pose::Rest(sk);
  const float ankle_z = At(sk, pose, Joint::kLeftAnkle).z();
  auto ledge = [ankle_z](const Vec3& p) {
    return p.x() > 0.05f && p.z() > ankle_z + 0.04f ? 0.2f : 0.0f;
  };
  skeleton::Pose out = pose;
  contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, ledge, NoExit, &out);
  EXPECT_GT(At(sk, out, Joint::kLeftFoot).y(), 0.2f);
  EXPECT_NEAR(At(sk, out, Joint::kRightFoot).y(), At(sk, pose, Joint::kRightFoot).y(), 1e-3f);
}

// A slab from x = 0 to 0.3 m over the left foot, too tall to step on: its
// way out is its side (+X), and the whole foot takes it.
TEST(FootContactTest, AFootInsideASolidsSideIsMovedOutThroughIt) {
  const skeleton::Skeleton sk = Body();
  FootContact contact;
  const skeleton::Pose pose = skeleton::Pose::Rest(sk);
  auto out_of_slab = [](const Vec3& p) {
    return p.x() > 0.0f && p.x() < 0.3f ? Vec3(0.3f - p.x() + 0.01f, 0, 0) : Vec3::Zero();
  };
  skeleton::Pose out = pose;
  contact.Apply(sk, FeetUp(), /*grounded=*/false, kDt, Level, out_of_slab, &out);
  EXPECT_GE(At(sk, out, Joint::kLeftAnkle).x(), 0.3f);
  EXPECT_GE(At(sk, out, Joint::kLeftFoot).x(), 0.3f);
  EXPECT_NEAR(At(sk, out, Joint::kRightAnkle).x(), At(sk, pose, Joint::kRightAnkle).x(), 1e-3f);
}

}  // namespace
}  // namespace samp::motion
