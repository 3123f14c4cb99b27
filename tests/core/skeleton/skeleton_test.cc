#include "core/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <set>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::skeleton {
namespace {

constexpr float kPi = 3.14159265358979323846f;

Quat RandomRotation(std::mt19937& rng, float max_angle) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  std::uniform_real_distribution<float> a(-max_angle, max_angle);
  Vec3 axis(n(rng), n(rng), n(rng));
  return Quat(Eigen::AngleAxisf(a(rng), axis.normalized()));
}

Pose RandomPose(const Skeleton& sk, std::mt19937& rng, float max_angle) {
  Pose pose = Pose::Rest(sk);
  std::uniform_real_distribution<float> u(-3.0f, 3.0f);
  pose.root_position = Vec3(u(rng), 0.9f + 0.1f * u(rng), u(rng));
  for (Quat& q : pose.local_rotations) q = RandomRotation(rng, max_angle);
  return pose;
}

float AngleBetween(const Quat& a, const Quat& b) { return a.angularDistance(b); }

TEST(JointTest, NamesFollowMethodOrderAndRoundTrip) {
  EXPECT_EQ(JointName(Joint::kPelvis), "pelvis");
  EXPECT_EQ(JointName(JointAt(4)), "left_foot");
  EXPECT_EQ(JointName(JointAt(11)), "spine3");
  EXPECT_EQ(JointName(JointAt(17)), "head");
  EXPECT_EQ(JointName(JointAt(21)), "right_wrist");
  std::set<std::string> names;
  for (Joint j : AllJoints()) {
    names.insert(std::string(JointName(j)));
    absl::StatusOr<Joint> parsed = ParseJointName(JointName(j));
    ASSERT_TRUE(parsed.ok());
    EXPECT_EQ(*parsed, j);
  }
  EXPECT_EQ(names.size(), kJointCount);
  absl::StatusOr<Joint> bad = ParseJointName("left_toe");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(std::string(bad.status().message()), testing::HasSubstr("left_toe"));
}

TEST(JointTest, ParentsMatchMethodAndComeFirst) {
  const int expected[kJointCount] = {-1, 0,  1,  2,  3,  0,  5,  6,  7,  0,  9,
                                     10, 11, 12, 13, 14, 11, 16, 11, 18, 19, 20};
  for (int i = 0; i < kJointCount; ++i) {
    EXPECT_EQ(Parent(JointAt(i)), expected[i]) << JointName(JointAt(i));
    EXPECT_LT(Parent(JointAt(i)), i);
  }
}

TEST(JointTest, MirrorSwapsSidesAndIsAnInvolution) {
  EXPECT_EQ(Mirror(Joint::kLeftKnee), Joint::kRightKnee);
  EXPECT_EQ(Mirror(Joint::kRightWrist), Joint::kLeftWrist);
  EXPECT_EQ(Mirror(Joint::kNeck), Joint::kNeck);
  for (Joint j : AllJoints()) {
    EXPECT_EQ(Mirror(Mirror(j)), j);
    if (SideOf(j) == Side::kCentre) {
      EXPECT_EQ(Mirror(j), j);
    } else {
      EXPECT_NE(SideOf(Mirror(j)), SideOf(j));
      const std::string name(JointName(j));
      const std::string mirrored(JointName(Mirror(j)));
      EXPECT_EQ(name.substr(name.find('_')), mirrored.substr(mirrored.find('_')));
    }
  }
}

TEST(ProportionsTest, ValidationNamesTheField) {
  EXPECT_TRUE(ValidateProportions({}).ok());
  Proportions p;
  p.height = 2.3f;
  absl::Status s = ValidateProportions(p);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), testing::HasSubstr("proportions.height"));
  p = {};
  p.leg_ratio = 1.4f;
  EXPECT_THAT(std::string(ValidateProportions(p).message()),
              testing::HasSubstr("proportions.leg_ratio"));
  p = {};
  p.hip_width_ratio = std::nanf("");
  EXPECT_THAT(std::string(ValidateProportions(p).message()),
              testing::HasSubstr("proportions.hip_width_ratio"));
  p = {};
  p.shoulder_width_ratio = 0.5f;
  EXPECT_FALSE(Skeleton::Create(p).ok());
  p = {};
  p.height = kMinHeight;
  p.arm_ratio = kMaxRatio;
  EXPECT_TRUE(Skeleton::Create(p).ok());
}

TEST(SkeletonTest, RestPoseStandsOnTheFloorFacingPlusZWithLeftOnPlusX) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  EXPECT_NEAR(sk->RestPosition(Joint::kPelvis).y(), 0.95f, 0.02f);
  for (Joint j : AllJoints()) {
    if (SideOf(j) == Side::kLeft) {
      EXPECT_GT(sk->RestPosition(j).x(), 0.05f) << JointName(j);
    }
    if (SideOf(j) == Side::kRight) {
      EXPECT_LT(sk->RestPosition(j).x(), -0.05f) << JointName(j);
    }
    if (SideOf(j) == Side::kCentre) {
      EXPECT_EQ(sk->RestPosition(j).x(), 0.0f) << JointName(j);
    }
    const Vec3 m = sk->RestPosition(Mirror(j));
    EXPECT_TRUE(sk->RestPosition(j).isApprox(Vec3(-m.x(), m.y(), m.z()), 1e-6f));
    EXPECT_GE(sk->RestPosition(j).y(), 0.0f);
  }
  // Toes point forward (+Z), feet flat above the floor.
  EXPECT_GT(sk->RestPosition(Joint::kLeftFoot).z(), 0.1f);
  EXPECT_NEAR(sk->RestPosition(Joint::kLeftAnkle).y(), sk->ankle_height(), 1e-6f);
  EXPECT_NEAR(sk->RestPosition(Joint::kLeftFoot).y(), sk->foot_height(), 1e-6f);
  // Arms horizontal.
  EXPECT_NEAR(sk->RestPosition(Joint::kLeftWrist).y(), sk->RestPosition(Joint::kLeftShoulder).y(),
              1e-6f);
  EXPECT_GT(sk->RestPosition(Joint::kLeftWrist).x(), 0.6f);
  // Head near the top of a 1.75 m body.
  EXPECT_GT(sk->RestPosition(Joint::kHead).y(), 1.5f);
  EXPECT_LT(sk->RestPosition(Joint::kHead).y(), 1.75f);
  // The root of the rest pose is the origin facing +Z.
  const Rigid root = RootFrame(ForwardKinematics(*sk, Pose::Rest(*sk)), 0.0f);
  EXPECT_TRUE(root.translation().isZero(1e-6f));
  EXPECT_TRUE((root.linear() * Vec3::UnitZ()).isApprox(Vec3::UnitZ(), 1e-6f));
  EXPECT_TRUE((root.linear() * Vec3::UnitX()).isApprox(Vec3::UnitX(), 1e-6f));
}

TEST(SkeletonTest, BoneLengthsFollowMethodScaledByHeightAndRatios) {
  absl::StatusOr<Skeleton> base = Skeleton::Create();
  ASSERT_TRUE(base.ok());
  EXPECT_NEAR(base->BoneLength(Joint::kLeftHip), 0.11f, 0.002f);
  EXPECT_NEAR(base->BoneLength(Joint::kLeftKnee), 0.40f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kLeftAnkle), 0.43f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kLeftFoot), 0.16f, 0.001f);
  EXPECT_NEAR(base->BoneLength(Joint::kSpine1), 0.12f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kSpine2), 0.15f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kSpine3), 0.06f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kRightShoulder), 0.09f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kRightElbow), 0.27f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kRightWrist), 0.27f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kNeck), 0.17f, 1e-6f);
  EXPECT_NEAR(base->BoneLength(Joint::kHead), 0.16f, 1e-6f);
  EXPECT_EQ(base->BoneLength(Joint::kPelvis), 0.0f);

  Proportions p;
  p.height = 1.90f;
  p.leg_ratio = 1.1f;
  p.arm_ratio = 0.9f;
  absl::StatusOr<Skeleton> tall = Skeleton::Create(p);
  ASSERT_TRUE(tall.ok());
  const float s = 1.90f / 1.75f;
  EXPECT_NEAR(tall->BoneLength(Joint::kLeftKnee), 0.40f * s * 1.1f, 1e-5f);
  EXPECT_NEAR(tall->BoneLength(Joint::kLeftElbow), 0.27f * s * 0.9f, 1e-5f);
  EXPECT_NEAR(tall->BoneLength(Joint::kHead), 0.16f * s, 1e-5f);
  // Still standing on the floor.
  EXPECT_NEAR(tall->RestPosition(Joint::kLeftAnkle).y(), tall->ankle_height(), 1e-5f);
}

TEST(KinematicsTest, ForwardKinematicsPreservesBoneLengthsAndToLocalInvertsIt) {
  Proportions p;
  p.height = 1.62f;
  p.torso_ratio = 1.1f;
  absl::StatusOr<Skeleton> sk = Skeleton::Create(p);
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose pose = RandomPose(*sk, rng, kPi);
    const GlobalPose g = ForwardKinematics(*sk, pose);
    EXPECT_LT(MaxBoneLengthError(*sk, g.positions), 1e-5f);
    const Pose back = ToLocal(g);
    EXPECT_TRUE(back.root_position.isApprox(pose.root_position, 1e-6f));
    for (int i = 0; i < kJointCount; ++i) {
      EXPECT_LT(AngleBetween(back.local_rotations[i], pose.local_rotations[i]), 1e-3f);
    }
    const GlobalPose again = ForwardKinematics(*sk, back);
    for (int i = 0; i < kJointCount; ++i) {
      EXPECT_LT((again.positions[i] - g.positions[i]).norm(), 1e-5f);
    }
  }
}

TEST(KinematicsTest, ForwardKinematicsRotatesChildrenAboutTheJoint) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  Pose pose = Pose::Rest(*sk);
  // Bending the left knee 90 deg about +x sends the ankle backwards (-Z).
  pose.local_rotations[Index(Joint::kLeftKnee)] = Quat(Eigen::AngleAxisf(kPi / 2, Vec3::UnitX()));
  const GlobalPose g = ForwardKinematics(*sk, pose);
  const Vec3 shin = g.positions[Index(Joint::kLeftAnkle)] - g.positions[Index(Joint::kLeftKnee)];
  EXPECT_TRUE(shin.isApprox(Vec3(0, 0, -0.43f), 1e-5f));
  EXPECT_TRUE(g.positions[Index(Joint::kLeftKnee)].isApprox(sk->RestPosition(Joint::kLeftKnee)));
  EXPECT_TRUE(
      g.positions[Index(Joint::kRightAnkle)].isApprox(sk->RestPosition(Joint::kRightAnkle)));
  // A wrong bone length is reported.
  JointPositions stretched = g.positions;
  stretched[Index(Joint::kHead)].y() += 0.01f;
  EXPECT_NEAR(MaxBoneLengthError(*sk, stretched), 0.01f, 1e-4f);
}

TEST(KinematicsTest, ImposeBoneLengthsRestoresLengthsAndKeepsDirections) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(13);
  std::normal_distribution<float> noise(0.0f, 0.02f);
  const GlobalPose g = ForwardKinematics(*sk, RandomPose(*sk, rng, 1.0f));
  JointPositions noisy = g.positions;
  for (Vec3& p : noisy) p += Vec3(noise(rng), noise(rng), noise(rng));
  noisy[Index(Joint::kHead)] = noisy[Index(Joint::kNeck)];  // a zero-length bone
  ASSERT_GT(MaxBoneLengthError(*sk, noisy), 0.01f);
  JointPositions fixed = noisy;
  ImposeBoneLengths(*sk, &fixed);
  EXPECT_LT(MaxBoneLengthError(*sk, fixed), 1e-5f);
  EXPECT_EQ(fixed[0], noisy[0]);
  const Vec3 dir = (noisy[Index(Joint::kLeftElbow)] - noisy[Index(Joint::kLeftShoulder)]);
  const Vec3 fixed_dir = fixed[Index(Joint::kLeftElbow)] - fixed[Index(Joint::kLeftShoulder)];
  EXPECT_TRUE(fixed_dir.normalized().isApprox(dir.normalized(), 1e-5f));
  EXPECT_TRUE((fixed[Index(Joint::kHead)] - fixed[Index(Joint::kNeck)])
                  .isApprox(Vec3(0, sk->BoneLength(Joint::kHead), 0), 1e-5f));
  // Exact input is left as it is.
  JointPositions exact = g.positions;
  ImposeBoneLengths(*sk, &exact);
  for (int i = 0; i < kJointCount; ++i) EXPECT_LT((exact[i] - g.positions[i]).norm(), 1e-5f);
}

// Global rotations of `pose` with every joint's rotation turned by up to
// `max_angle` about a random axis: what MotionNet's axes look like next to
// its positions.
JointRotations PerturbedGlobalRotations(const GlobalPose& g, std::mt19937& rng, float max_angle) {
  JointRotations guess = g.rotations;
  for (Quat& q : guess) q = (q * RandomRotation(rng, max_angle)).normalized();
  return guess;
}

JointPositions FkOfGlobal(const Skeleton& sk, const JointRotations& rotations, const Vec3& pelvis) {
  return ForwardKinematics(sk, ToLocal(rotations, pelvis)).positions;
}

bool IsLeaf(int joint) {
  for (int c = 0; c < kJointCount; ++c) {
    if (Parent(JointAt(c)) == joint) return false;
  }
  return true;
}

int ChildCount(int joint) {
  int n = 0;
  for (int c = 0; c < kJointCount; ++c) n += Parent(JointAt(c)) == joint ? 1 : 0;
  return n;
}

TEST(FitRotationsTest, RecoversAForwardKinematicsPoseFromPerturbedGuesses) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(21);
  float worst = 0.0f;
  for (int trial = 0; trial < 200; ++trial) {
    const GlobalPose g = ForwardKinematics(*sk, RandomPose(*sk, rng, kPi));
    const JointRotations guess = PerturbedGlobalRotations(g, rng, 0.5f);
    const JointRotations fit = FitRotationsToPositions(*sk, g.positions, guess);
    const JointPositions fk = FkOfGlobal(*sk, fit, g.positions[0]);
    for (int i = 0; i < kJointCount; ++i) {
      worst = std::max(worst, (fk[i] - g.positions[i]).norm());
      // Leaves have nothing to aim: the guess is theirs.
      if (IsLeaf(i)) {
        EXPECT_LT(AngleBetween(fit[i], guess[i]), 1e-5f) << JointName(JointAt(i));
      }
    }
    // Consistent targets fix the several-children joints completely.
    EXPECT_LT(AngleBetween(fit[Index(Joint::kPelvis)], g.rotations[0]), 2e-3f);
    EXPECT_LT(AngleBetween(fit[Index(Joint::kSpine3)], g.rotations[Index(Joint::kSpine3)]), 2e-3f);
  }
  EXPECT_LT(worst, 1e-4f);
}

TEST(FitRotationsTest, KeepsTheGuessTwistAboutEachSingleChildBone) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const GlobalPose g = ForwardKinematics(*sk, RandomPose(*sk, rng, kPi));
    const JointRotations guess = PerturbedGlobalRotations(g, rng, 0.8f);
    const JointRotations fit = FitRotationsToPositions(*sk, g.positions, guess);
    for (int c = 1; c < kJointCount; ++c) {
      const int p = Parent(JointAt(c));
      if (ChildCount(p) != 1) continue;
      // The correction fit * guess^-1 is a pure swing: its axis is orthogonal
      // to the bone it aimed.
      const Eigen::AngleAxisf correction(fit[p] * guess[p].conjugate());
      const Vec3 bone = (g.positions[c] - g.positions[p]).normalized();
      if (correction.angle() > 1e-3f) {
        EXPECT_LT(std::abs(correction.axis().dot(bone)), 2e-3f) << JointName(JointAt(p));
      }
    }
  }
  // A guess off only by a twist about the bone is already right: kept.
  Pose pose = Pose::Rest(*sk);
  pose.local_rotations[Index(Joint::kLeftKnee)] = Quat(Eigen::AngleAxisf(1.0f, Vec3::UnitX()));
  const GlobalPose g = ForwardKinematics(*sk, pose);
  JointRotations guess = g.rotations;
  const int knee = Index(Joint::kLeftKnee);
  const Vec3 shin = (g.positions[Index(Joint::kLeftAnkle)] - g.positions[knee]).normalized();
  guess[knee] = Quat(Eigen::AngleAxisf(0.7f, shin)) * guess[knee];
  const JointRotations fit = FitRotationsToPositions(*sk, g.positions, guess);
  EXPECT_LT(AngleBetween(fit[knee], guess[knee]), 1e-5f);
  EXPECT_GT(AngleBetween(fit[knee], g.rotations[knee]), 0.69f);
}

// Targets that are not a pose of the skeleton (noisy, then bone lengths
// imposed, as the controller's are): single-child joints are aimed exactly
// from where their parent's fit put them, so a chain is never further from
// its targets than its first joint; several-children joints are the least-
// squares best and no worse than the pose the targets were made from.
TEST(FitRotationsTest, SeveralChildrenAreALeastSquaresFitAndResidualsDoNotGrowDownChains) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(33);
  std::normal_distribution<float> noise(0.0f, 0.01f);
  float worst = 0.0f;
  for (int trial = 0; trial < 200; ++trial) {
    const GlobalPose g = ForwardKinematics(*sk, RandomPose(*sk, rng, 1.0f));
    JointPositions targets = g.positions;
    for (int i = 1; i < kJointCount; ++i) targets[i] += Vec3(noise(rng), noise(rng), noise(rng));
    ImposeBoneLengths(*sk, &targets);
    const JointRotations guess = PerturbedGlobalRotations(g, rng, 0.3f);
    const JointRotations fit = FitRotationsToPositions(*sk, targets, guess);
    const JointPositions fk = FkOfGlobal(*sk, fit, targets[0]);
    EXPECT_EQ(fk[0], targets[0]);
    for (int c = 1; c < kJointCount; ++c) {
      const int p = Parent(JointAt(c));
      const float error = (fk[c] - targets[c]).norm();
      worst = std::max(worst, error);
      if (ChildCount(p) == 1) {
        EXPECT_LE(error, (fk[p] - targets[p]).norm() + 1e-5f) << JointName(JointAt(c));
      }
    }
    for (Joint parent : {Joint::kPelvis, Joint::kSpine3}) {
      const int p = Index(parent);
      auto squared_error = [&](const Quat& r) {
        float sum = 0.0f;
        for (int c = 0; c < kJointCount; ++c) {
          if (Parent(JointAt(c)) != p) continue;
          sum += (fk[p] + r * sk->RestOffset(JointAt(c)) - targets[c]).squaredNorm();
        }
        return sum;
      };
      EXPECT_LE(squared_error(fit[p]), squared_error(g.rotations[p]) + 1e-6f) << JointName(parent);
      EXPECT_LE(squared_error(fit[p]), squared_error(guess[p]) + 1e-6f) << JointName(parent);
    }
  }
  std::cout << "largest fit residual, 1 cm target noise: " << worst << " m\n";
  EXPECT_LT(worst, 0.05f);
}

TEST(FitRotationsTest, DegenerateInputKeepsTheGuessAndNeverProducesNaN) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  std::mt19937 rng(2);
  const GlobalPose g = ForwardKinematics(*sk, RandomPose(*sk, rng, kPi));
  const JointRotations guess = PerturbedGlobalRotations(g, rng, 0.5f);
  auto all_finite = [](const JointRotations& r) {
    for (const Quat& q : r) {
      if (!q.coeffs().allFinite() || std::abs(q.norm() - 1.0f) > 1e-4f) return false;
    }
    return true;
  };

  // Every joint on one point: no bone has a direction, the guess stays.
  JointPositions coincident;
  coincident.fill(Vec3(0.3f, 0.9f, -1.0f));
  JointRotations fit = FitRotationsToPositions(*sk, coincident, guess);
  ASSERT_TRUE(all_finite(fit));
  for (int i = 0; i < kJointCount; ++i) EXPECT_LT(AngleBetween(fit[i], guess[i]), 1e-4f);

  // A zero-length bone (the head on the neck) and a non-finite target.
  JointPositions targets = g.positions;
  targets[Index(Joint::kHead)] = targets[Index(Joint::kNeck)];
  targets[Index(Joint::kLeftWrist)] = Vec3(std::nanf(""), 0.0f, 0.0f);
  fit = FitRotationsToPositions(*sk, targets, guess);
  ASSERT_TRUE(all_finite(fit));
  EXPECT_LT(AngleBetween(fit[Index(Joint::kNeck)], guess[Index(Joint::kNeck)]), 1e-5f);
  EXPECT_LT(AngleBetween(fit[Index(Joint::kLeftElbow)], guess[Index(Joint::kLeftElbow)]), 1e-5f);

  // A child target straight behind its guessed bone (a half turn to aim).
  const Pose rest = Pose::Rest(*sk);
  const GlobalPose r = ForwardKinematics(*sk, rest);
  targets = r.positions;
  const int knee = Index(Joint::kLeftKnee);
  const int ankle = Index(Joint::kLeftAnkle);
  targets[ankle] = 2.0f * targets[knee] - r.positions[ankle];
  fit = FitRotationsToPositions(*sk, targets, r.rotations);
  ASSERT_TRUE(all_finite(fit));
  const JointPositions fk = FkOfGlobal(*sk, fit, targets[0]);
  EXPECT_LT((fk[ankle] - targets[ankle]).norm(), 1e-4f);

  // Zero and non-finite guesses are read as the identity.
  JointRotations bad = guess;
  bad[Index(Joint::kHead)] = Quat(0.0f, 0.0f, 0.0f, 0.0f);
  bad[Index(Joint::kPelvis)] = Quat(std::nanf(""), 0.0f, 0.0f, 0.0f);
  fit = FitRotationsToPositions(*sk, g.positions, bad);
  ASSERT_TRUE(all_finite(fit));
  EXPECT_LT(AngleBetween(fit[Index(Joint::kHead)], Quat::Identity()), 1e-6f);
  const JointPositions again = FkOfGlobal(*sk, fit, g.positions[0]);
  for (int i = 0; i < kJointCount; ++i) EXPECT_LT((again[i] - g.positions[i]).norm(), 1e-4f);
}

TEST(RotationTest, MatrixRoundTrip) {
  std::mt19937 rng(3);
  for (int i = 0; i < 100; ++i) {
    const Quat q = RandomRotation(rng, kPi);
    const Eigen::Matrix3f m = ToMatrix(q);
    EXPECT_TRUE((m * m.transpose()).isApprox(Eigen::Matrix3f::Identity(), 1e-5f));
    EXPECT_LT(AngleBetween(FromMatrix(m), q), 1e-3f);
  }
}

TEST(RotationTest, AxisPairRoundTrip) {
  std::mt19937 rng(5);
  for (int i = 0; i < 200; ++i) {
    const Quat q = RandomRotation(rng, kPi);
    const AxisPair axes = AxesFromRotation(q);
    EXPECT_NEAR(axes.forward.norm(), 1.0f, 1e-5f);
    EXPECT_NEAR(axes.forward.dot(axes.up), 0.0f, 1e-5f);
    EXPECT_LT(AngleBetween(RotationFromAxes(axes.forward, axes.up), q), 1e-3f);
  }
  const AxisPair rest = AxesFromRotation(Quat::Identity());
  EXPECT_TRUE(rest.forward.isApprox(Vec3::UnitZ()));
  EXPECT_TRUE(rest.up.isApprox(Vec3::UnitY()));
}

TEST(RotationTest, RotationFromAxesOrthonormalisesNoisyInput) {
  std::mt19937 rng(11);
  std::normal_distribution<float> noise(0.0f, 0.1f);
  std::uniform_real_distribution<float> scale(0.3f, 3.0f);
  for (int i = 0; i < 200; ++i) {
    const Quat q = RandomRotation(rng, kPi);
    const AxisPair axes = AxesFromRotation(q);
    const Vec3 f = scale(rng) * axes.forward;
    const Vec3 u = scale(rng) * (axes.up + Vec3(noise(rng), noise(rng), noise(rng)));
    const Quat r = RotationFromAxes(f, u);
    EXPECT_NEAR(r.norm(), 1.0f, 1e-5f);
    // Forward is kept exactly; up is the orthogonal part of the noisy up.
    EXPECT_TRUE((r * Vec3::UnitZ()).isApprox(axes.forward, 1e-4f));
    const Vec3 perp = (u - u.dot(axes.forward) * axes.forward).normalized();
    EXPECT_TRUE((r * Vec3::UnitY()).isApprox(perp, 1e-4f));
    EXPECT_NEAR(r.toRotationMatrix().determinant(), 1.0f, 1e-4f);
  }
}

TEST(RotationTest, RotationFromAxesHandlesDegenerateInput) {
  const float nan = std::nanf("");
  const Quat a = RotationFromAxes(Vec3::Zero(), Vec3::UnitY());
  EXPECT_TRUE((a * Vec3::UnitZ()).isApprox(Vec3::UnitZ()));
  const Quat b = RotationFromAxes(Vec3(1, 0, 0), Vec3(2, 0, 0));  // up parallel
  EXPECT_TRUE((b * Vec3::UnitZ()).isApprox(Vec3::UnitX()));
  EXPECT_TRUE((b * Vec3::UnitY()).isApprox(Vec3::UnitY()));
  const Quat c = RotationFromAxes(Vec3(0, 1, 0), Vec3::Zero());  // vertical forward, no up
  EXPECT_TRUE((c * Vec3::UnitZ()).isApprox(Vec3::UnitY()));
  EXPECT_TRUE((c * Vec3::UnitY()).isApprox(Vec3::UnitZ()));
  const Quat d = RotationFromAxes(Vec3(nan, 0, 1), Vec3(0, nan, 0));
  EXPECT_TRUE(d.coeffs().allFinite());
  EXPECT_TRUE((d * Vec3::UnitZ()).isApprox(Vec3::UnitZ()));
  const Quat e = FromMatrix(Eigen::Matrix3f::Zero());
  EXPECT_TRUE(e.coeffs().allFinite());
}

TEST(RootFrameTest, FollowsYawAndPelvisAndIgnoresTilt) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  for (float yaw : {0.3f, -1.2f, 2.9f, kPi / 2}) {
    Pose pose = Pose::Rest(*sk);
    pose.root_position = Vec3(1.5f, 0.93f, -2.0f);
    // Yaw plus a forward lean of the pelvis: the root stays horizontal.
    pose.local_rotations[0] =
        Quat(Eigen::AngleAxisf(yaw, Vec3::UnitY())) * Quat(Eigen::AngleAxisf(0.4f, Vec3::UnitX()));
    const Rigid root = RootFrame(ForwardKinematics(*sk, pose), 0.1f);
    EXPECT_TRUE(root.translation().isApprox(Vec3(1.5f, 0.1f, -2.0f), 1e-5f));
    const Vec3 f = root.linear() * Vec3::UnitZ();
    EXPECT_NEAR(f.y(), 0.0f, 1e-6f);
    EXPECT_TRUE(f.isApprox(Vec3(std::sin(yaw), 0.0f, std::cos(yaw)), 1e-4f)) << yaw;
    EXPECT_NEAR(RootYaw(root), yaw, 1e-4f);
    EXPECT_NEAR(RootYaw(geometry::YawTranslation(yaw, Vec3::Zero())), yaw, 1e-5f);
    EXPECT_TRUE((root.linear() * Vec3::UnitY()).isApprox(Vec3::UnitY(), 1e-6f));
    EXPECT_NEAR(root.linear().determinant(), 1.0f, 1e-5f);
  }
}

TEST(RootFrameTest, AveragesHipsAndShoulders) {
  absl::StatusOr<Skeleton> sk = Skeleton::Create();
  ASSERT_TRUE(sk.ok());
  Pose pose = Pose::Rest(*sk);
  // Chest turned 40 deg left relative to the hips: the root points halfway.
  pose.local_rotations[Index(Joint::kSpine1)] = Quat(Eigen::AngleAxisf(0.7f, Vec3::UnitY()));
  const Rigid root = RootFrame(ForwardKinematics(*sk, pose), 0.0f);
  const float yaw = RootYaw(root);
  EXPECT_GT(yaw, 0.2f);
  EXPECT_LT(yaw, 0.5f);
}

}  // namespace
}  // namespace samp::skeleton
