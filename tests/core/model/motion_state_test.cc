#include "core/model/motion_state.h"

#include <cmath>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/model/test_clips.h"

namespace samp::model {
namespace {

using geometry::Quat;
using L = FeatureLayout;
using skeleton::Index;
using skeleton::Joint;
using ::testing::HasSubstr;

constexpr float kPi = 3.14159265358979f;

skeleton::Skeleton Body() { return *skeleton::Skeleton::Create(); }

MotionState StateAt(const clip::Clip& clip, size_t frame) {
  absl::StatusOr<MotionState> s = StateFromClip(clip, frame);
  EXPECT_TRUE(s.ok()) << s.status();
  return *s;
}

void ExpectNear(const Vec3& a, const Vec3& b, float tol, const std::string& what) {
  EXPECT_LT((a - b).norm(), tol) << what << ": " << a.transpose() << " vs " << b.transpose();
}

void ExpectFeaturesNear(absl::Span<const float> a, absl::Span<const float> b, float tol) {
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a[i], b[i], tol) << MotionFeatureName(static_cast<int>(i));
  }
}

// Root axes by hand from a yaw (RootYaw's convention: forward (sin, 0, cos),
// left = up x forward = (cos, 0, -sin)).
Vec3 ForwardOf(float yaw) { return Vec3(std::sin(yaw), 0.0f, std::cos(yaw)); }
Vec3 LeftOf(float yaw) { return Vec3(std::cos(yaw), 0.0f, -std::sin(yaw)); }

float YawAt(int frame) { return testing::kYaw0 + testing::kYawPerFrame * frame; }
// The yawing clip's root position by hand.
Vec3 RootAt(int frame) {
  Vec3 p = testing::kStart + testing::kVelocity * (frame / 30.0f);
  p.y() = 0.0f;
  return p;
}

// ---------------------------------------------------------------------------
// Encode / decode

TEST(MotionStateTest, EncodeDecodeRoundTripRecoversTheState) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 90);
  for (size_t t : {size_t{0}, size_t{17}, size_t{45}, size_t{89}}) {
    const MotionState state = StateAt(clip, t);
    const Rigid& root = clip.frames[t].root;
    const MotionFeatures x = EncodeState(state, root);
    const MotionState back = DecodeState(x, root);
    for (int j = 0; j < skeleton::kJointCount; ++j) {
      const std::string name(skeleton::JointName(skeleton::JointAt(j)));
      ExpectNear(back.pose.positions[j], state.pose.positions[j], 1e-5f, "position " + name);
      EXPECT_LT(back.pose.rotations[j].angularDistance(state.pose.rotations[j]), 1e-5f) << name;
      ExpectNear(back.velocities[j], state.velocities[j], 1e-4f, "velocity " + name);
      ExpectNear(back.future_positions[j], state.future_positions[j], 1e-5f, "future " + name);
    }
    for (int k = 0; k < L::kWindowSamples; ++k) {
      ExpectNear(back.trajectory[k].position, state.trajectory[k].position, 1e-5f, "trajectory");
      ExpectNear(back.trajectory[k].direction, state.trajectory[k].direction, 1e-6f, "direction");
      EXPECT_EQ(back.trajectory[k].actions, state.trajectory[k].actions);
      ExpectNear(back.goals[k].position, state.goals[k].position, 1e-5f, "goal");
      ExpectNear(back.goals[k].forward, state.goals[k].forward, 1e-6f, "goal forward");
      EXPECT_EQ(back.goals[k].action, state.goals[k].action);
    }
    EXPECT_EQ(back.contacts, state.contacts);
    // And the decoded state encodes to the same features.
    ExpectFeaturesNear(EncodeState(back, root), x, 1e-5f);
  }
}

TEST(MotionStateTest, FeaturesDoNotDependOnWhereTheCharacterIsInTheWorld) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  const MotionState state = StateAt(clip, 30);
  const Rigid& root = clip.frames[30].root;
  // Move and turn the whole world; the root-relative features stay.
  const Rigid world = geometry::YawTranslation(1.1f, Vec3(-5.0f, 0.0f, 2.5f));
  MotionState moved = state;
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    moved.pose.positions[j] = world * state.pose.positions[j];
    moved.pose.rotations[j] = Quat(world.linear()) * state.pose.rotations[j];
    moved.velocities[j] = world.linear() * state.velocities[j];
    moved.future_positions[j] = world * state.future_positions[j];
  }
  for (int k = 0; k < L::kWindowSamples; ++k) {
    moved.trajectory[k].position = world * state.trajectory[k].position;
    moved.trajectory[k].direction = world.linear() * state.trajectory[k].direction;
    moved.goals[k].position = world * state.goals[k].position;
    moved.goals[k].forward = world.linear() * state.goals[k].forward;
  }
  ExpectFeaturesNear(EncodeState(moved, world * root), EncodeState(state, root), 2e-5f);
}

TEST(MotionStateTest, DecodingNonsenseGivesAFiniteState) {
  MotionFeatures zeros{};
  const MotionState s = DecodeState(zeros, geometry::YawTranslation(0.5f, Vec3(1, 0, 2)));
  for (int j = 0; j < skeleton::kJointCount; ++j) {
    EXPECT_TRUE(s.pose.rotations[j].coeffs().allFinite());
    EXPECT_NEAR(s.pose.rotations[j].norm(), 1.0f, 1e-5f);
  }
  for (int k = 0; k < L::kWindowSamples; ++k) {
    EXPECT_NEAR(s.trajectory[k].direction.norm(), 1.0f, 1e-5f);
    EXPECT_NEAR(s.goals[k].forward.norm(), 1.0f, 1e-5f);
  }
}

// ---------------------------------------------------------------------------
// X from a clip, against hand computation

TEST(MotionStateTest, PoseBlockOfARotatingRestPoseIsTheRestPoseAroundTheRoot) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::YawingRestPose(body, 120);
  const int t = 50;
  std::array<float, L::kMotionSize> x, y;
  ASSERT_TRUE(EncodeTrainingPair(clip, t, absl::MakeSpan(x), absl::MakeSpan(y)).ok());

  const Vec3 pelvis_rest = body.RestPosition(Joint::kPelvis);
  for (Joint j : {Joint::kPelvis, Joint::kLeftWrist, Joint::kRightAnkle, Joint::kHead}) {
    // Root-relative position: the rest position with the pelvis above the origin.
    const Vec3 expected = body.RestPosition(j) - Vec3(pelvis_rest.x(), 0.0f, pelvis_rest.z());
    const int at = L::kPose.At(Index(j), L::kPosePosition);
    EXPECT_NEAR(x[at + 0], expected.x(), 2e-5f) << skeleton::JointName(j);
    EXPECT_NEAR(x[at + 1], expected.y(), 2e-5f) << skeleton::JointName(j);
    EXPECT_NEAR(x[at + 2], expected.z(), 2e-5f) << skeleton::JointName(j);
    // Every joint turns with the pelvis: its axes in the root are the world's.
    const int f = L::kPose.At(Index(j), L::kPoseForward);
    EXPECT_NEAR(x[f + 0], 0.0f, 1e-5f);
    EXPECT_NEAR(x[f + 2], 1.0f, 1e-5f);
    const int u = L::kPose.At(Index(j), L::kPoseUp);
    EXPECT_NEAR(x[u + 1], 1.0f, 1e-5f);
  }
  // The pelvis stands exactly over its root.
  EXPECT_EQ(x[L::kPose.At(0, L::kPosePosition + 0)], 0.0f);
  EXPECT_EQ(x[L::kPose.At(0, L::kPosePosition + 2)], 0.0f);

  // Pelvis velocity: the clip's constant world velocity, in the root frame.
  const int v = L::kPose.At(0, L::kPoseVelocity);
  EXPECT_NEAR(x[v + 0], testing::kVelocity.dot(LeftOf(YawAt(t))), 1e-3f);
  EXPECT_NEAR(x[v + 1], 0.0f, 1e-3f);
  EXPECT_NEAR(x[v + 2], testing::kVelocity.dot(ForwardOf(YawAt(t))), 1e-3f);

  // The future pose is the rest pose around its own (future) root too.
  const Vec3 wrist =
      body.RestPosition(Joint::kLeftWrist) - Vec3(pelvis_rest.x(), 0, pelvis_rest.z());
  const int fw = L::kFuturePose.At(Index(Joint::kLeftWrist));
  EXPECT_NEAR(x[fw + 0], wrist.x(), 2e-5f);
  EXPECT_NEAR(x[fw + 1], wrist.y(), 2e-5f);
  EXPECT_NEAR(x[fw + 2], wrist.z(), 2e-5f);
}

TEST(MotionStateTest, TrajectoryGoalAndGoalTrajectoryBlocksMatchHandComputation) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::YawingRestPose(body, 120);
  const int t = 50;
  const MotionFeatures x = EncodeState(StateAt(clip, t), clip.frames[t].root);
  const Vec3 left = LeftOf(YawAt(t));
  const Vec3 forward = ForwardOf(YawAt(t));

  for (int k : {0, 3, 6, 9, 12}) {
    const int f = t + 5 * (k - 6);
    const Vec3 d = RootAt(f) - RootAt(t);
    const float* s = &x[L::kTrajectory.At(k)];
    EXPECT_NEAR(s[L::kTrajectoryPosition + 0], d.dot(left), 1e-5f) << "sample " << k;
    EXPECT_NEAR(s[L::kTrajectoryPosition + 1], d.dot(forward), 1e-5f) << "sample " << k;
    // The heading turned by yaw(f) - yaw(t) towards +X (the character's left).
    EXPECT_NEAR(s[L::kTrajectoryDirection + 0], std::sin(YawAt(f) - YawAt(t)), 1e-5f);
    EXPECT_NEAR(s[L::kTrajectoryDirection + 1], std::cos(YawAt(f) - YawAt(t)), 1e-5f);
    EXPECT_EQ(s[L::kTrajectoryActions + 1], 1.0f);  // walk

    // Goal-relative trajectory: the goal frame faces +X, so its x axis
    // (up x forward) is -Z.
    const Vec3 g = RootAt(f) - testing::kGoalPosition;
    const float* gt = &x[L::kGoalTrajectory.At(k)];
    EXPECT_NEAR(gt[L::kGoalTrajectoryPosition + 0], -g.z(), 1e-5f);
    EXPECT_NEAR(gt[L::kGoalTrajectoryPosition + 1], g.x(), 1e-5f);
    EXPECT_NEAR(gt[L::kGoalTrajectoryDirection + 0], -std::cos(YawAt(f)), 1e-5f);
    EXPECT_NEAR(gt[L::kGoalTrajectoryDirection + 1], std::sin(YawAt(f)), 1e-5f);

    // Goal block: the fixed goal seen from the current root; its sit weight
    // is that of frame f.
    const Vec3 q = testing::kGoalPosition - RootAt(t);
    const float* goal = &x[L::kGoal.At(k)];
    EXPECT_NEAR(goal[L::kGoalPosition + 0], q.dot(left), 1e-5f);
    EXPECT_NEAR(goal[L::kGoalPosition + 1], 0.5f, 1e-6f);
    EXPECT_NEAR(goal[L::kGoalPosition + 2], q.dot(forward), 1e-5f);
    EXPECT_NEAR(goal[L::kGoalForward + 0], testing::kGoalForward.dot(left), 1e-6f);
    EXPECT_NEAR(goal[L::kGoalForward + 2], testing::kGoalForward.dot(forward), 1e-6f);
    EXPECT_FLOAT_EQ(goal[L::kGoalActions + 3], f / 120.0f);
  }
  for (int c = 0; c < clip::kContactCount; ++c) {
    EXPECT_FLOAT_EQ(x[L::kContactBlock.At(c)], 0.1f * (c + 1));
  }
}

TEST(MotionStateTest, WindowIsClampedAtTheClipEnds) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::YawingRestPose(body, 40);
  const MotionState first = StateAt(clip, 0);
  for (int k = 0; k <= 6; ++k) {
    ExpectNear(first.trajectory[k].position, clip.frames[0].root.translation(), 1e-6f, "past");
  }
  ExpectNear(first.trajectory[7].position, clip.frames[5].root.translation(), 1e-6f, "future");
  // The first frame's velocity is the forward difference.
  ExpectNear(first.velocities[0], testing::kVelocity, 1e-3f, "velocity");

  const MotionState last = StateAt(clip, 39);
  for (int k = 6; k < L::kWindowSamples; ++k) {
    ExpectNear(last.trajectory[k].position, clip.frames[39].root.translation(), 1e-6f, "future");
  }
  ExpectNear(last.trajectory[5].position, clip.frames[34].root.translation(), 1e-6f, "past");
  ExpectNear(last.future_positions[17], clip.frames[39].joints.positions[17], 1e-6f, "head");
}

TEST(MotionStateTest, WindowIsInSecondsAtOtherFrameRates) {
  const skeleton::Skeleton body = Body();
  clip::Clip clip = testing::YawingRestPose(body, 80);
  clip.frame_rate = 60.0f;
  const MotionState s = StateAt(clip, 40);
  ExpectNear(s.trajectory[5].position, clip.frames[30].root.translation(), 1e-6f, "1/6 s back");
  ExpectNear(s.future_positions[0], clip.frames[79].joints.positions[0], 1e-6f, "+1 s clamped");
  // Velocities are per second: the frames were made 1/30 s of motion apart,
  // so at 60 fps the body moves twice as fast.
  ExpectNear(s.velocities[0], testing::kVelocity * 2.0f, 1e-3f, "velocity at 60 fps");
}

TEST(MotionStateTest, StateFromClipErrors) {
  const skeleton::Skeleton body = Body();
  clip::Clip clip = testing::YawingRestPose(body, 10);
  EXPECT_EQ(StateFromClip(clip, 10).status().code(), absl::StatusCode::kOutOfRange);
  clip.frame_rate = 25.0f;
  const absl::Status s = StateFromClip(clip, 0).status();
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(std::string(s.message()), HasSubstr("clip.frame_rate"));
  clip.frame_rate = std::nanf("");
  EXPECT_EQ(StateFromClip(clip, 0).status().code(), absl::StatusCode::kInvalidArgument);

  clip.frame_rate = 30.0f;
  std::array<float, L::kMotionSize> x, y;
  EXPECT_EQ(EncodeTrainingPair(clip, 9, absl::MakeSpan(x), absl::MakeSpan(y)).code(),
            absl::StatusCode::kOutOfRange);
  std::vector<float> small(10);
  EXPECT_EQ(EncodeTrainingPair(clip, 0, absl::MakeSpan(small), absl::MakeSpan(y)).code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(MotionStateTest, OutputTrajectorySampleSixIsTheNextRoot) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  std::array<float, L::kMotionSize> x, y;
  ASSERT_TRUE(EncodeTrainingPair(clip, 20, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
  const Rigid expected = clip.frames[20].root.inverse() * clip.frames[21].root;
  const Rigid got = TrajectoryRoot(y, L::kCurrentSample);
  EXPECT_TRUE(got.matrix().isApprox(expected.matrix(), 1e-5f)) << got.matrix() << "\n"
                                                               << expected.matrix();
  // And X's sample 6 is the current root itself.
  EXPECT_TRUE(TrajectoryRoot(x, L::kCurrentSample).matrix().isIdentity(1e-6f));
}

// ---------------------------------------------------------------------------
// Re-expression (scheduled sampling)

TEST(MotionStateTest, ReexpressedGroundTruthEqualsTheNextFrameBuiltFromTheClip) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 90);
  for (size_t t : {size_t{0}, size_t{10}, size_t{44}, size_t{87}}) {
    std::array<float, L::kMotionSize> x, y, x_next, y_next, reexpressed;
    ASSERT_TRUE(EncodeTrainingPair(clip, t, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
    ASSERT_TRUE(
        EncodeTrainingPair(clip, t + 1, absl::MakeSpan(x_next), absl::MakeSpan(y_next)).ok());
    ReexpressPrediction(y, y, absl::MakeSpan(reexpressed));
    SCOPED_TRACE(::testing::Message() << "frame " << t);
    ExpectFeaturesNear(reexpressed, x_next, 2e-5f);
  }
}

TEST(MotionStateTest, ReexpressionResetsTheGoalToGroundTruth) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  std::array<float, L::kMotionSize> x, y, x_next, y_next, reexpressed;
  ASSERT_TRUE(EncodeTrainingPair(clip, 30, absl::MakeSpan(x), absl::MakeSpan(y)).ok());
  ASSERT_TRUE(EncodeTrainingPair(clip, 31, absl::MakeSpan(x_next), absl::MakeSpan(y_next)).ok());
  // A prediction right about the body and wrong about the goal.
  std::array<float, L::kMotionSize> predicted = y;
  for (int i = L::kGoalTrajectory.offset; i < L::kGoal.end(); ++i) predicted[i] += 0.7f;
  ReexpressPrediction(predicted, y, absl::MakeSpan(reexpressed));
  ExpectFeaturesNear(reexpressed, x_next, 2e-5f);
}

// Where the authors' code went wrong: a prediction that moves and turns the
// root must be re-expressed with the right handedness.
TEST(MotionStateTest, ReexpressionFollowsThePredictedRootWithTheRightHandedness) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  std::array<float, L::kMotionSize> x, y;
  ASSERT_TRUE(EncodeTrainingPair(clip, 30, absl::MakeSpan(x), absl::MakeSpan(y)).ok());

  // The predicted next root: 0.1 m to the character's left (+X), turned by
  // 30 degrees towards its left; a future sample 1 m straight ahead of the
  // current root.
  const float a = 30.0f * kPi / 180.0f;
  std::array<float, L::kMotionSize> predicted = y;
  float* s6 = &predicted[L::kTrajectory.At(6)];
  s6[L::kTrajectoryPosition + 0] = 0.1f;
  s6[L::kTrajectoryPosition + 1] = 0.0f;
  s6[L::kTrajectoryDirection + 0] = std::sin(a);
  s6[L::kTrajectoryDirection + 1] = std::cos(a);
  float* s9 = &predicted[L::kTrajectory.At(9)];
  s9[L::kTrajectoryPosition + 0] = 0.0f;
  s9[L::kTrajectoryPosition + 1] = 1.0f;
  std::array<float, L::kMotionSize> out;
  ReexpressPrediction(predicted, y, absl::MakeSpan(out));

  // In the new root the old point (0, 0, 1) is at R(-a) * ((0, 0, 1) - (0.1, 0, 0)).
  const Vec3 p(-0.1f, 0.0f, 1.0f);
  const float* o9 = &out[L::kTrajectory.At(9)];
  EXPECT_NEAR(o9[L::kTrajectoryPosition + 0], std::cos(a) * p.x() - std::sin(a) * p.z(), 1e-5f);
  EXPECT_NEAR(o9[L::kTrajectoryPosition + 1], std::sin(a) * p.x() + std::cos(a) * p.z(), 1e-5f);
  const float* o6 = &out[L::kTrajectory.At(6)];
  EXPECT_NEAR(o6[L::kTrajectoryPosition + 0], 0.0f, 1e-6f);
  EXPECT_NEAR(o6[L::kTrajectoryPosition + 1], 0.0f, 1e-6f);
  EXPECT_NEAR(o6[L::kTrajectoryDirection + 0], 0.0f, 1e-6f);
  EXPECT_NEAR(o6[L::kTrajectoryDirection + 1], 1.0f, 1e-6f);

  // The same computation in world coordinates, with the real current root.
  const Rigid& root = clip.frames[30].root;
  MotionState state = DecodeState(predicted, root);
  state.goals = DecodeState(y, root).goals;
  const MotionFeatures world = EncodeState(state, TrajectoryFrame(state.trajectory[6]));
  ExpectFeaturesNear(out, world, 2e-5f);
}

TEST(MotionStateTest, ChangeReferenceRootEqualsEncodingInTheOtherRoot) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  const MotionState state = StateAt(clip, 40);
  const Rigid& a = clip.frames[40].root;
  const Rigid& b = clip.frames[10].root;
  std::array<float, L::kMotionSize> moved;
  ChangeReferenceRoot(EncodeState(state, a), a, b, absl::MakeSpan(moved));
  ExpectFeaturesNear(moved, EncodeState(state, b), 2e-5f);
  MotionFeatures in_place = EncodeState(state, a);
  ChangeReferenceRoot(in_place, a, b, absl::MakeSpan(in_place));
  ExpectFeaturesNear(in_place, moved, 0.0f);
}

TEST(MotionStateTest, GoalTrajectoryDecodesToTheTrajectory) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 60);
  const MotionState state = StateAt(clip, 25);
  const Rigid& root = clip.frames[25].root;
  const MotionFeatures x = EncodeState(state, root);
  const Trajectory decoded = DecodeGoalTrajectory(x, GoalFrame(state.goals[6], root));
  for (int k = 0; k < L::kWindowSamples; ++k) {
    Vec3 expected = state.trajectory[k].position;
    expected.y() = decoded[k].position.y();  // heights are not features
    ExpectNear(decoded[k].position, expected, 1e-5f, "position");
    ExpectNear(decoded[k].direction, state.trajectory[k].direction, 1e-5f, "direction");
    EXPECT_EQ(decoded[k].actions, state.trajectory[k].actions);
  }
}

TEST(MotionStateTest, GoalFrameFallsBackToTheRootForAVerticalGoal) {
  clip::Goal goal;
  goal.position = Vec3(1, 0.5f, 2);
  goal.forward = Vec3(0, 1, 0);
  const Rigid root = geometry::YawTranslation(0.7f, Vec3(3, 0, 3));
  const Rigid frame = GoalFrame(goal, root);
  EXPECT_TRUE(frame.linear().isApprox(root.linear(), 1e-6f));
  EXPECT_TRUE(frame.translation().isApprox(goal.position));
  goal.forward = Vec3(0, 0, -1);
  EXPECT_NEAR(skeleton::RootYaw(GoalFrame(goal, root)), kPi, 1e-6f);
}

TEST(MotionStateTest, TrajectoryFrameOfAClipRootIsThatRoot) {
  const skeleton::Skeleton body = Body();
  const clip::Clip clip = testing::TurningWalk(body, 30);
  const Rigid& root = clip.frames[12].root;
  TrajectorySample s;
  s.position = root.translation();
  s.direction = root.linear().col(2);
  EXPECT_TRUE(TrajectoryFrame(s).isApprox(root, 1e-6f));
}

// ---------------------------------------------------------------------------
// Interaction and GoalNet helpers

TEST(MotionStateTest, ReexpressInteractionMovesCellCentresKeepsOccupancy) {
  std::array<float, L::kInteractionSize> grid, out;
  for (int c = 0; c < L::kGridCells; ++c) {
    float* cell = &grid[L::kInteraction.At(c)];
    cell[0] = 0.01f * c;
    cell[1] = 0.5f;
    cell[2] = -0.02f * c;
    cell[3] = (c % 7) / 7.0f;
  }
  const Rigid from = geometry::YawTranslation(0.3f, Vec3(1, 0, 2));
  const Rigid to = geometry::YawTranslation(-0.9f, Vec3(-2, 0, 0.5f));
  ReexpressInteraction(grid, from, to, absl::MakeSpan(out));
  for (int c : {0, 100, 511}) {
    const float* in_cell = &grid[L::kInteraction.At(c)];
    const float* out_cell = &out[L::kInteraction.At(c)];
    const Vec3 world = from * Vec3(in_cell[0], in_cell[1], in_cell[2]);
    ExpectNear(to * Vec3(out_cell[0], out_cell[1], out_cell[2]), world, 1e-5f, "cell");
    EXPECT_EQ(out_cell[3], in_cell[3]);
  }
  // In place, and the identity change leaves it alone.
  std::array<float, L::kInteractionSize> same = grid;
  ReexpressInteraction(same, from, from, absl::MakeSpan(same));
  for (int i = 0; i < L::kInteractionSize; ++i) EXPECT_NEAR(same[i], grid[i], 1e-6f);

  FillEmptyInteraction(absl::MakeSpan(out));
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

TEST(MotionStateTest, GoalNetGoalIsRelativeToTheObjectCentre) {
  const Rigid object = geometry::YawTranslation(kPi / 2, Vec3(2, 0.4f, -1));
  // Facing +Z in the world = the object's -X after a quarter turn about +Y.
  std::array<float, 6> goal;
  EncodeGoalNetGoal(Vec3(2, 0.9f, 0), Vec3(0, 0, 1), object, absl::MakeSpan(goal));
  EXPECT_NEAR(goal[0], -1.0f, 1e-6f);
  EXPECT_NEAR(goal[1], 0.5f, 1e-6f);
  EXPECT_NEAR(goal[2], 0.0f, 1e-6f);
  EXPECT_NEAR(goal[3], -1.0f, 1e-6f);
  EXPECT_NEAR(goal[5], 0.0f, 1e-6f);
  const GoalPose back = DecodeGoalNetGoal(goal, object);
  ExpectNear(back.position, Vec3(2, 0.9f, 0), 1e-6f, "position");
  ExpectNear(back.forward, Vec3(0, 0, 1), 1e-6f, "forward");
}

}  // namespace
}  // namespace samp::model
