#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "core/skeleton/skeleton.h"
#include "gtest/gtest.h"

namespace samp::skeleton {
namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kRad = kPi / 180.0f;

Quat About(const Vec3& axis, float degrees) {
  return Quat(Eigen::AngleAxisf(degrees * kRad, axis.normalized()));
}

// Mirror image through the x = 0 plane (left <-> right).
Quat MirrorRotation(const Quat& q) { return Quat(q.w(), q.x(), -q.y(), -q.z()); }

Vec3 At(const GlobalPose& g, Joint j) { return g.positions[Index(j)]; }

float FlexionDeg(const GlobalPose& g, const LimbJoints& lj) {
  const Vec3 a = At(g, lj.middle) - At(g, lj.first);
  const Vec3 b = At(g, lj.end) - At(g, lj.middle);
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) / kRad;
}

class IkTest : public testing::Test {
 protected:
  void SetUp() override {
    absl::StatusOr<Skeleton> sk = Skeleton::Create();
    ASSERT_TRUE(sk.ok());
    skeleton_ = *sk;
  }
  std::optional<Skeleton> skeleton_;
};

TEST_F(IkTest, ReachesReachableTargetsKeepingBonesAndEndRotation) {
  const Skeleton& sk = *skeleton_;
  std::mt19937 rng(17);
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> t(0.0f, 1.0f);
  for (Limb limb : {Limb::kLeftLeg, Limb::kRightLeg, Limb::kLeftArm, Limb::kRightArm}) {
    const LimbJoints lj = JointsOf(limb);
    const float l1 = sk.BoneLength(lj.middle);
    const float l2 = sk.BoneLength(lj.end);
    const float lo = std::sqrt(l1 * l1 + l2 * l2 - 2 * l1 * l2 * std::cos(30 * kRad)) + 0.01f;
    const float hi = (l1 + l2) * 0.995f;
    for (int trial = 0; trial < 100; ++trial) {
      Pose pose = Pose::Rest(sk);
      pose.local_rotations[0] = About(Vec3(n(rng), n(rng), n(rng)), 60 * n(rng));
      pose.local_rotations[Index(lj.end)] = About(Vec3(n(rng), n(rng), n(rng)), 30 * n(rng));
      const GlobalPose before = ForwardKinematics(sk, pose);
      const Vec3 dir = Vec3(n(rng), n(rng), n(rng)).normalized();
      const Vec3 target = At(before, lj.first) + dir * (lo + (hi - lo) * t(rng));
      const Vec3 pole(n(rng), n(rng), n(rng));
      EXPECT_TRUE(SolveTwoBoneIk(sk, limb, target, pole, &pose));
      const GlobalPose after = ForwardKinematics(sk, pose);
      EXPECT_LT((At(after, lj.end) - target).norm(), 1e-4f);
      EXPECT_LT(MaxBoneLengthError(sk, after.positions), 1e-5f);
      EXPECT_LT(after.rotations[Index(lj.end)].angularDistance(before.rotations[Index(lj.end)]),
                1e-3f);
      EXPECT_TRUE(At(after, lj.first).isApprox(At(before, lj.first), 1e-6f));
      // The middle joint is a pure hinge inside its limit.
      EXPECT_LT(LimitViolation(lj.middle, pose.local_rotations[Index(lj.middle)]), 1e-2f);
    }
  }
}

TEST_F(IkTest, BendsTowardsThePole) {
  const Skeleton& sk = *skeleton_;
  const LimbJoints lj = JointsOf(Limb::kLeftLeg);
  const Vec3 hip = sk.RestPosition(Joint::kLeftHip);
  const Vec3 target = hip + Vec3(0.05f, -0.7f, 0.2f);
  for (const Vec3& pole : {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 0, 0)}) {
    Pose pose = Pose::Rest(sk);
    ASSERT_TRUE(SolveTwoBoneIk(sk, Limb::kLeftLeg, target, pole, &pose));
    const GlobalPose g = ForwardKinematics(sk, pose);
    const Vec3 line = (target - hip).normalized();
    Vec3 knee = At(g, lj.middle) - hip;
    knee -= knee.dot(line) * line;
    Vec3 pole_perp = pole - pole.dot(line) * line;
    EXPECT_GT(knee.normalized().dot(pole_perp.normalized()), 0.999f) << pole.transpose();
  }
}

TEST_F(IkTest, ClampsUnreachableTargetsWithoutLockingTheKnee) {
  const Skeleton& sk = *skeleton_;
  const LimbJoints lj = JointsOf(Limb::kRightLeg);
  const Vec3 hip = sk.RestPosition(Joint::kRightHip);
  const Vec3 far = hip + Vec3(0.0f, -2.0f, 0.5f);
  Pose pose = Pose::Rest(sk);
  EXPECT_FALSE(SolveTwoBoneIk(sk, Limb::kRightLeg, far, Vec3::UnitZ(), &pose));
  GlobalPose g = ForwardKinematics(sk, pose);
  const float full = sk.BoneLength(lj.middle) + sk.BoneLength(lj.end);
  EXPECT_NEAR((At(g, lj.end) - hip).norm(), full * (1 - 1e-3f), 1e-4f);
  EXPECT_GT((At(g, lj.end) - hip).normalized().dot((far - hip).normalized()), 0.9999f);
  EXPECT_GT(FlexionDeg(g, lj), 4.0f);
  EXPECT_LT(FlexionDeg(g, lj), 6.0f);

  // Too close to the hip: the knee folds no further than its 150 deg limit.
  const Vec3 near = hip + Vec3(0.0f, -0.05f, 0.0f);
  pose = Pose::Rest(sk);
  EXPECT_FALSE(SolveTwoBoneIk(sk, Limb::kRightLeg, near, Vec3::UnitZ(), &pose));
  g = ForwardKinematics(sk, pose);
  EXPECT_NEAR(FlexionDeg(g, lj), 150.0f, 0.05f);
  EXPECT_LT(LimitViolation(lj.middle, pose.local_rotations[Index(lj.middle)]), 1e-2f);
}

TEST_F(IkTest, TypicalLegTargetsStayWithinJointLimits) {
  const Skeleton& sk = *skeleton_;
  for (float yaw : {0.0f, 1.0f, -2.5f}) {
    const Quat facing = About(Vec3::UnitY(), yaw / kRad);
    // Walking lowers the pelvis a little below its straight-legged rest height.
    for (float bob : {-0.1f, -0.05f}) {
      for (float stride : {-0.25f, -0.1f, 0.0f, 0.15f, 0.25f}) {
        for (float lift : {0.0f, 0.1f, 0.2f}) {
          for (Limb limb : {Limb::kLeftLeg, Limb::kRightLeg}) {
            Pose pose = Pose::Rest(sk);
            pose.root_position.y() += bob;
            pose.local_rotations[0] = facing;
            const LimbJoints lj = JointsOf(limb);
            const Vec3 rest_ankle = sk.RestPosition(lj.end);
            const Vec3 target_local(rest_ankle.x(), rest_ankle.y() + lift, stride);
            const Vec3 target = facing * target_local;
            ASSERT_TRUE(SolveTwoBoneIk(sk, limb, target, facing * Vec3::UnitZ(), &pose))
                << stride << " " << lift;
            // The ankle is not checked: IK keeps the foot flat, and a foot behind
            // the body lifts its heel in a real gait.
            for (Joint j : {lj.first, lj.middle}) {
              EXPECT_LT(LimitViolation(j, pose.local_rotations[Index(j)]), 1e-2f)
                  << JointName(j) << " stride " << stride << " lift " << lift << " yaw " << yaw;
            }
          }
        }
      }
    }
  }
}

TEST_F(IkTest, ArmElbowPointsBackWithABackwardPole) {
  const Skeleton& sk = *skeleton_;
  const LimbJoints lj = JointsOf(Limb::kLeftArm);
  const Vec3 shoulder = sk.RestPosition(Joint::kLeftShoulder);
  const Vec3 target = shoulder + Vec3(0.05f, -0.2f, 0.3f);  // hand in front
  Pose pose = Pose::Rest(sk);
  ASSERT_TRUE(SolveTwoBoneIk(sk, Limb::kLeftArm, target, Vec3(0, -1, -1), &pose));
  const GlobalPose g = ForwardKinematics(sk, pose);
  EXPECT_LT((At(g, lj.end) - target).norm(), 1e-4f);
  // The elbow hangs below the shoulder, on the back-and-down side of the
  // shoulder-to-hand line.
  EXPECT_LT(At(g, lj.middle).y(), shoulder.y());
  const Vec3 line = (target - shoulder).normalized();
  Vec3 elbow = At(g, lj.middle) - shoulder;
  elbow -= elbow.dot(line) * line;
  EXPECT_GT(elbow.dot(Vec3(0, -1, -1)), 0.0f);
  EXPECT_LT(LimitViolation(lj.middle, pose.local_rotations[Index(lj.middle)]), 1e-2f);
}

TEST(JointLimitTest, RestPoseIsInsideEveryLimit) {
  for (Joint j : AllJoints()) EXPECT_EQ(LimitViolation(j, Quat::Identity()), 0.0f) << JointName(j);
}

TEST(JointLimitTest, DetectsAHyperextendedKnee) {
  for (Joint knee : {Joint::kLeftKnee, Joint::kRightKnee}) {
    EXPECT_EQ(LimitViolation(knee, About(Vec3::UnitX(), 90)), 0.0f);
    EXPECT_NEAR(LimitViolation(knee, About(Vec3::UnitX(), -20)), 20.0f, 0.01f);
    EXPECT_NEAR(LimitViolation(knee, About(Vec3::UnitX(), 170)), 20.0f, 0.01f);
    EXPECT_NEAR(LimitViolation(knee, About(Vec3::UnitZ(), 30)), 27.0f, 0.01f);
    EXPECT_NEAR(LimitViolation(knee, About(Vec3::UnitY(), 25)), 20.0f, 0.01f);
  }
}

TEST(JointLimitTest, HipFlexesForwardFarAndBackwardLittle) {
  EXPECT_EQ(LimitViolation(Joint::kLeftHip, About(Vec3::UnitX(), -100)), 0.0f);
  EXPECT_EQ(LimitViolation(Joint::kRightHip, About(Vec3::UnitX(), -100)), 0.0f);
  EXPECT_NEAR(LimitViolation(Joint::kLeftHip, About(Vec3::UnitX(), 60)), 30.0f, 0.01f);
  // Abduction moves the left leg to +x, the right leg to -x.
  EXPECT_EQ(LimitViolation(Joint::kLeftHip, About(Vec3::UnitZ(), 45)), 0.0f);
  EXPECT_EQ(LimitViolation(Joint::kRightHip, About(Vec3::UnitZ(), -45)), 0.0f);
  EXPECT_NEAR(LimitViolation(Joint::kRightHip, About(Vec3::UnitZ(), 45)), 15.0f, 0.01f);
}

TEST(JointLimitTest, ElbowsFoldForwardOnly) {
  EXPECT_EQ(LimitViolation(Joint::kLeftElbow, About(-Vec3::UnitY(), 120)), 0.0f);
  EXPECT_EQ(LimitViolation(Joint::kRightElbow, About(Vec3::UnitY(), 120)), 0.0f);
  EXPECT_NEAR(LimitViolation(Joint::kLeftElbow, About(Vec3::UnitY(), 30)), 30.0f, 0.01f);
  // Pronation is allowed; so the twist about the forearm is.
  EXPECT_EQ(LimitViolation(Joint::kRightElbow, About(Vec3::UnitX(), 70)), 0.0f);
}

TEST(JointLimitTest, RightSideMirrorsLeftSide) {
  std::mt19937 rng(23);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (Joint j : AllJoints()) {
    if (SideOf(j) != Side::kLeft) continue;
    for (int trial = 0; trial < 50; ++trial) {
      const Quat q = About(Vec3(n(rng), n(rng), n(rng)), 80 * n(rng));
      EXPECT_NEAR(LimitViolation(j, q), LimitViolation(Mirror(j), MirrorRotation(q)), 0.05f)
          << JointName(j);
    }
  }
}

TEST(JointLimitTest, ClampingLandsInsideAndKeepsValidRotations) {
  std::mt19937 rng(29);
  std::normal_distribution<float> n(0.0f, 1.0f);
  for (Joint j : AllJoints()) {
    for (int trial = 0; trial < 50; ++trial) {
      const Quat q = About(Vec3(n(rng), n(rng), n(rng)), 60 * n(rng));
      const Quat c = ClampToLimits(j, q);
      EXPECT_NEAR(c.norm(), 1.0f, 1e-5f);
      EXPECT_LT(LimitViolation(j, c), 0.05f) << JointName(j);
      if (LimitViolation(j, q) == 0.0f) {
        EXPECT_LT(c.angularDistance(q), 1e-3f) << JointName(j);
      }
    }
  }
  const Quat hyper = About(Vec3::UnitX(), -20);
  EXPECT_LT(ClampToLimits(Joint::kLeftKnee, hyper).angularDistance(Quat::Identity()), 1e-3f);
}

}  // namespace
}  // namespace samp::skeleton
