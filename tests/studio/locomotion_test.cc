// The procedural locomotion of studio/locomotion.h: quality targets of
// issue 3 on generated clips, and the behaviour each stage promises.
#include "studio/locomotion.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "studio/augment.h"
#include "studio/checks.h"
#include "studio/labels.h"
#include "studio/style.h"

namespace samp::studio {
namespace {

constexpr float kPi = 3.14159265f;
using geometry::Vec3;

LocomotionScript WalkScript() {
  LocomotionScript s;
  s.moves = {IdleMove(1.0f), FollowMove({{0, 4}, {3, 7}, {3, 10}, {-1, 11}}, Gait::kWalk),
             IdleMove(1.5f)};
  s.sequence_id = "test-walk";
  return s;
}
LocomotionScript RunScript() {
  LocomotionScript s;
  s.moves = {IdleMove(1.0f), FollowMove({{0, 8}, {5, 14}, {5, 22}}, Gait::kRun), IdleMove(1.5f)};
  s.sequence_id = "test-run";
  return s;
}
LocomotionScript TurnScript() {
  LocomotionScript s;
  s.moves = {IdleMove(1.0f),     TurnMove(kPi), IdleMove(0.5f), FollowMove({{0, -2}}, Gait::kWalk),
             TurnMove(-kPi / 2), IdleMove(1.0f)};
  s.sequence_id = "test-turn";
  return s;
}
LocomotionScript MixedScript() {
  LocomotionScript s;
  s.moves = {IdleMove(1.0f), FollowMove({{0, 4}}, Gait::kWalk),
             FollowMove({{0, 14}, {4, 20}}, Gait::kRun), FollowMove({{6, 24}}, Gait::kWalk),
             IdleMove(1.5f)};
  s.sequence_id = "test-mixed";
  return s;
}

clip::Clip Record(const LocomotionScript& script, uint64_t seed) {
  absl::StatusOr<clip::Clip> clip = Locomote(script, DrawStyle(seed));
  EXPECT_TRUE(clip.ok()) << clip.status();
  return clip.ok() ? *std::move(clip) : clip::Clip{};
}

void ExpectQualityTargets(const clip::Clip& clip) {
  absl::StatusOr<ClipReport> r = CheckClip(clip);
  ASSERT_TRUE(r.ok()) << r.status();
  std::printf(
      "%s: %lld frames, skating %.2f %%, bones %.4f mm, below floor %lld (%.2f cm), "
      "limits %lld (worst %.2f deg at %s frame %lld), jerk mean %.2f max %.2f\n",
      clip.sequence_id.c_str(), static_cast<long long>(r->frames), 100 * r->skating.Share(),
      1e3 * r->bones.max_error_m, static_cast<long long>(r->below_floor.frames_beyond_tolerance),
      100 * r->below_floor.deepest_m, static_cast<long long>(r->limits.violations),
      r->limits.worst_deg, std::string(skeleton::JointName(r->limits.worst_joint)).c_str(),
      static_cast<long long>(r->limits.worst_frame), r->jerk.mean, r->jerk.max);
  EXPECT_TRUE(r->skating.Passes());
  EXPECT_TRUE(r->bones.Passes());
  EXPECT_TRUE(r->below_floor.Passes());
  EXPECT_TRUE(r->limits.Passes());
  EXPECT_TRUE(r->goals.Passes()) << r->goals.reached << " of " << r->goals.interactions
                                 << " interactions reach their goal";
}

TEST(LocomotionTest, WalkMeetsQualityTargets) {
  for (uint64_t seed : {1, 2, 3}) ExpectQualityTargets(Record(WalkScript(), seed));
}
TEST(LocomotionTest, RunMeetsQualityTargets) {
  for (uint64_t seed : {1, 2, 3}) ExpectQualityTargets(Record(RunScript(), seed));
}
TEST(LocomotionTest, TurnOnTheSpotMeetsQualityTargets) {
  for (uint64_t seed : {1, 2}) ExpectQualityTargets(Record(TurnScript(), seed));
}
TEST(LocomotionTest, MixedGaitsMeetQualityTargets) {
  for (uint64_t seed : {1, 2}) ExpectQualityTargets(Record(MixedScript(), seed));
}

TEST(LocomotionTest, SameSeedGivesIdenticalBytesAndOtherSeedsDiffer) {
  const absl::StatusOr<std::string> a = clip::WriteClip(Record(WalkScript(), 7));
  const absl::StatusOr<std::string> b = clip::WriteClip(Record(WalkScript(), 7));
  const absl::StatusOr<std::string> c = clip::WriteClip(Record(WalkScript(), 8));
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(*a, *b);
  EXPECT_NE(*a, *c);
}

TEST(LocomotionTest, FollowsTheRouteAndStopsAtItsEnd) {
  const clip::Clip clip = Record(WalkScript(), 3);
  ASSERT_FALSE(clip.frames.empty());
  const Vec3 end = clip.frames.back().root.translation();
  EXPECT_NEAR(end.x(), -1.0f, 0.05f);
  EXPECT_NEAR(end.z(), 11.0f, 0.05f);
  // Every route corner is passed within the corner rounding (0.25 m) plus
  // the sway of the pelvis (a fast walker's, up to about 9 cm).
  for (const Vec2& corner : {Vec2(0, 4), Vec2(3, 7), Vec2(3, 10)}) {
    float nearest = 1e9f;
    for (const clip::Frame& f : clip.frames) {
      const Vec3 p = f.root.translation();
      nearest = std::min(nearest, (Vec2(p.x(), p.z()) - corner).norm());
    }
    EXPECT_LT(nearest, 0.34f) << corner.transpose();
  }
}

// Horizontal root speed from frame t - 1 to t + 1, m/s.
float RootSpeed(const clip::Clip& clip, size_t t) {
  const Vec3 d = clip.frames[t + 1].root.translation() - clip.frames[t - 1].root.translation();
  return std::hypot(d.x(), d.z()) * clip.frame_rate / 2.0f;
}

TEST(LocomotionTest, CruisesAtTheStylesWalkingAndRunningSpeeds) {
  for (uint64_t seed : {1, 2, 3, 4}) {
    const LocomotionStyle style = DrawStyle(seed);
    for (const auto& [script, cruise] :
         {std::pair{WalkScript(), style.walk_speed}, std::pair{RunScript(), style.run_speed}}) {
      absl::StatusOr<clip::Clip> clip = Locomote(script, style);
      ASSERT_TRUE(clip.ok());
      // The median speed over the moving frames is the cruise (the pelvis
      // sways, so frames differ a little).
      std::vector<float> speeds;
      for (size_t t = 1; t + 1 < clip->frames.size(); ++t) {
        const float v = RootSpeed(*clip, t);
        if (v > 0.5f * cruise) speeds.push_back(v);
      }
      ASSERT_FALSE(speeds.empty());
      std::nth_element(speeds.begin(), speeds.begin() + speeds.size() / 2, speeds.end());
      EXPECT_NEAR(speeds[speeds.size() / 2], cruise, 0.12f * cruise) << script.sequence_id;
    }
  }
}

TEST(LocomotionTest, TurnsOnTheSpotWithoutTravelling) {
  LocomotionScript script;
  script.moves = {IdleMove(0.5f), TurnMove(kPi * 0.9f), IdleMove(1.0f)};
  const clip::Clip clip = Record(script, 4);
  const float start = skeleton::RootYaw(clip.frames.front().root);
  const float end = skeleton::RootYaw(clip.frames.back().root);
  EXPECT_NEAR(std::remainder(end - start, 2 * kPi), kPi * 0.9f, 0.1f);
  float farthest = 0.0f;
  for (const clip::Frame& f : clip.frames) {
    farthest = std::max(farthest, f.root.translation().norm());
  }
  EXPECT_LT(farthest, 0.12f);  // sway and weight shift only
  // It stepped: the feet were re-planted under the turned body.
  const Vec3 left_start =
      clip.frames.front().joints.positions[skeleton::Index(skeleton::Joint::kLeftFoot)];
  const Vec3 left_end =
      clip.frames.back().joints.positions[skeleton::Index(skeleton::Joint::kLeftFoot)];
  EXPECT_GT((left_end - left_start).norm(), 0.1f);
}

TEST(LocomotionTest, IdleShiftsWeightWithBothFeetPlanted) {
  LocomotionScript script;
  script.moves = {IdleMove(8.0f)};
  const clip::Clip clip = Record(script, 5);
  float min_x = 1e9f, max_x = -1e9f;
  for (const clip::Frame& f : clip.frames) {
    const float x = f.joints.positions[0].x();
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    EXPECT_EQ(f.actions[static_cast<int>(clip::Action::kIdle)], 1.0f);
    EXPECT_EQ(f.contacts[static_cast<int>(clip::ContactPoint::kLeftAnkle)], 1.0f);
    EXPECT_EQ(f.contacts[static_cast<int>(clip::ContactPoint::kRightAnkle)], 1.0f);
  }
  EXPECT_GT(max_x - min_x, 0.01f);
  const Vec3 foot_start =
      clip.frames.front().joints.positions[skeleton::Index(skeleton::Joint::kRightFoot)];
  const Vec3 foot_end =
      clip.frames.back().joints.positions[skeleton::Index(skeleton::Joint::kRightFoot)];
  EXPECT_LT((foot_end - foot_start).norm(), 1e-4f);
}

TEST(LocomotionTest, LabelsFollowMethodMd) {
  const clip::Clip clip = Record(MixedScript(), 6);
  const size_t ahead = 30;  // 1 s at 30 fps
  bool saw_walk = false, saw_run = false, saw_blend = false, saw_flight = false;
  for (size_t t = 0; t < clip.frames.size(); ++t) {
    const clip::Frame& f = clip.frames[t];
    float sum = 0.0f;
    for (float w : f.actions) sum += w;
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    saw_walk |= f.actions[static_cast<int>(clip::Action::kWalk)] == 1.0f;
    saw_run |= f.actions[static_cast<int>(clip::Action::kRun)] == 1.0f;
    saw_blend |= f.actions[static_cast<int>(clip::Action::kWalk)] > 0.2f &&
                 f.actions[static_cast<int>(clip::Action::kRun)] > 0.2f;
    saw_flight |= f.contacts[3] == 0.0f && f.contacts[4] == 0.0f;
    EXPECT_EQ(f.contacts[static_cast<int>(clip::ContactPoint::kPelvis)], 0.0f);
    // The goal is the root 1 s ahead (the last root beyond the end).
    const clip::Frame& future = clip.frames[std::min(t + ahead, clip.frames.size() - 1)];
    EXPECT_TRUE(f.goal.position.isApprox(future.root.translation(), 1e-5f));
    EXPECT_EQ(f.goal.action, future.actions);
    EXPECT_FALSE(f.target.has_value());
  }
  EXPECT_TRUE(saw_walk);
  EXPECT_TRUE(saw_run);
  EXPECT_TRUE(saw_blend);   // soft weights over the walk-run transition
  EXPECT_TRUE(saw_flight);  // running has flight phases
}

TEST(LocomotionTest, SoftActionWeightsBlendLinearlyOverTheWindow) {
  std::vector<clip::Action> hard(30, clip::Action::kIdle);
  for (size_t t = 15; t < hard.size(); ++t) hard[t] = clip::Action::kWalk;
  // 0.2 s at 30 fps: a 7-frame moving average centred on each frame.
  const std::vector<clip::ActionWeights> soft = SoftActionWeights(hard, 30.0f, 0.2f);
  EXPECT_FLOAT_EQ(soft[0][0], 1.0f);
  EXPECT_FLOAT_EQ(soft[15][1], 4.0f / 7.0f);
  EXPECT_FLOAT_EQ(soft[14][1], 3.0f / 7.0f);
  EXPECT_FLOAT_EQ(soft[29][1], 1.0f);
}

TEST(LocomotionTest, RejectsBadScriptsNamingTheField) {
  LocomotionScript script = WalkScript();
  script.moves[1].speed = 5.0f;
  absl::Status s = ValidateScript(script);
  EXPECT_EQ(s.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(s.message(), ::testing::HasSubstr("script.moves[1].speed"));
  script = WalkScript();
  script.moves[1].route[2].x() = std::nanf("");
  EXPECT_THAT(ValidateScript(script).message(), ::testing::HasSubstr("script.moves[1].route[2]"));
  script = WalkScript();
  script.moves[0].duration_s = -1.0f;
  EXPECT_THAT(ValidateScript(script).message(), ::testing::HasSubstr("moves[0].duration_s"));
  script.moves.clear();
  EXPECT_THAT(ValidateScript(script).message(), ::testing::HasSubstr("script.moves"));
  script = WalkScript();
  script.moves = {IdleMove(590.0f), IdleMove(590.0f), IdleMove(590.0f)};
  EXPECT_THAT(Locomote(script, DrawStyle(1)).status().message(),
              ::testing::HasSubstr("longer than 1200 s"));
}

TEST(LocomotionTest, StylesVaryWithinTheirRangesAndRepeatPerSeed) {
  const LocomotionStyle a = DrawStyle(11);
  const LocomotionStyle b = DrawStyle(11);
  const LocomotionStyle c = DrawStyle(12);
  EXPECT_EQ(a.walk_speed, b.walk_speed);
  EXPECT_EQ(a.wander_seed, b.wander_seed);
  EXPECT_NE(a.walk_speed, c.walk_speed);
  int left_first = 0;
  for (uint64_t seed = 0; seed < 200; ++seed) {
    const LocomotionStyle s = DrawStyle(seed);
    EXPECT_TRUE(skeleton::ValidateProportions(s.proportions).ok());
    EXPECT_GE(s.walk_speed, 0.9f);
    EXPECT_LT(s.walk_speed, 1.8f);
    EXPECT_GE(s.run_speed, 2.0f);
    EXPECT_LT(s.run_speed, 3.6f);
    left_first += s.left_foot_first ? 1 : 0;
  }
  // Either foot steps first, about as often.
  EXPECT_GT(left_first, 70);
  EXPECT_LT(left_first, 130);
}

TEST(LocomotionTest, TheStylesFirstFootStepsFirst) {
  for (const bool left_first : {false, true}) {
    LocomotionStyle style = DrawStyle(5);
    style.left_foot_first = left_first;
    absl::StatusOr<clip::Clip> clip = Locomote(WalkScript(), style);
    ASSERT_TRUE(clip.ok()) << clip.status();
    // The first frame on which an ankle's contact label drops.
    int first = -1;
    for (const clip::Frame& f : clip->frames) {
      const bool left_up = f.contacts[static_cast<int>(clip::ContactPoint::kLeftAnkle)] == 0.0f;
      const bool right_up = f.contacts[static_cast<int>(clip::ContactPoint::kRightAnkle)] == 0.0f;
      if (left_up || right_up) {
        EXPECT_NE(left_up, right_up) << "both feet left the floor at once";
        first = left_up ? 0 : 1;
        break;
      }
    }
    EXPECT_EQ(first, left_first ? 0 : 1) << "left_foot_first " << left_first;
  }
}

// A chair-like seat at the origin (seat top 0.45 m, entered from +Z) and a
// bed-like surface beside it, as a furniture::InteractionGoal would give.
Move SitOn(SitStyle style, float seconds) {
  Move m;
  m.kind = Move::Kind::kSit;
  m.duration_s = seconds;
  m.target.object_id = "test-chair";
  m.target.surface_height = 0.45f;
  m.target.goal_position = Vec3(0.0f, 0.57f, 0.0f);
  m.target.goal_forward = Vec3::UnitZ();
  m.sit_style = style;
  return m;
}
Move LieOn(LieSide side, float seconds) {
  Move m;
  m.kind = Move::Kind::kLie;
  m.duration_s = seconds;
  m.target.object_id = "test-bed";
  m.target.surface_height = 0.5f;
  m.target.goal_position = Vec3(-0.5f, 0.6f, 0.0f);
  m.target.goal_forward = -Vec3::UnitX();
  m.target.edge_position = Vec3(-0.3f, 0.62f, 0.7f);
  m.target.edge_forward = Vec3::UnitZ();
  m.lie_side = side;
  return m;
}
LocomotionScript InteractionScript(const Move& interaction) {
  LocomotionScript s;
  s.start = Vec2(1.0f, 3.0f);
  s.start_yaw = kPi;
  s.moves = {IdleMove(1.0f), interaction, FollowMove({{2.0f, 2.5f}}, Gait::kWalk), IdleMove(1.0f)};
  s.sequence_id = "test-interaction";
  return s;
}

TEST(InteractionTest, SittingAndLyingMeetQualityTargets) {
  uint64_t seed = 20;
  for (SitHands hands : {SitHands::kLap, SitHands::kKnees, SitHands::kSeat}) {
    for (SitPosture posture : {SitPosture::kUpright, SitPosture::kLeanBack}) {
      ExpectQualityTargets(Record(InteractionScript(SitOn({posture, hands}, 2.0f)), ++seed));
    }
  }
  for (LieSide side : {LieSide::kBack, LieSide::kLeft, LieSide::kRight}) {
    ExpectQualityTargets(Record(InteractionScript(LieOn(side, 2.0f)), ++seed));
  }
}

// Seat heights from a low stool to a bar stool, each leg style (crossed
// legs on seats of 0.4 m and more), hands on armrests and folded.
TEST(InteractionTest, SeatHeightsAndLegStylesMeetQualityTargets) {
  uint64_t seed = 40;
  for (float seat : {0.35f, 0.45f, 0.6f, 0.78f}) {
    for (SitLegs legs : {SitLegs::kTucked, SitLegs::kForward, SitLegs::kWide, SitLegs::kCrossed}) {
      if (legs == SitLegs::kCrossed && seat < 0.4f) continue;
      Move sit = SitOn({SitPosture::kUpright, SitHands::kArmrests, legs}, 2.0f);
      sit.target.surface_height = seat;
      sit.target.goal_position.y() = seat + 0.12f;
      sit.target.armrest_height = seat + 0.2f;
      sit.target.armrest_half_width = 0.28f;
      if (seat > 0.7f) sit.target.rung_height = 0.3f;
      if (seed % 2 == 0) sit.sit_style.hands = SitHands::kCrossed;
      ExpectQualityTargets(Record(InteractionScript(sit), ++seed));
    }
  }
}

TEST(InteractionTest, SeatedPelvisReachesTheGoalAndLabelsSay) {
  const Move sit = SitOn({}, 3.0f);
  const clip::Clip clip = Record(InteractionScript(sit), 31);
  // The labelled goal: the target's, raised where this body's thighs rest
  // on the seat (the goal's xz and facing are the target's).
  std::optional<Vec3> goal;
  for (const clip::Frame& f : clip.frames) {
    if (f.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] == 1.0f) goal = f.goal.position;
  }
  ASSERT_TRUE(goal.has_value());
  EXPECT_NEAR(goal->x(), sit.target.goal_position.x(), 1e-5f);
  EXPECT_NEAR(goal->z(), sit.target.goal_position.z(), 1e-5f);
  EXPECT_GE(goal->y(), sit.target.goal_position.y() - 1e-5f);
  EXPECT_LE(goal->y(), sit.target.surface_height + 0.15f);
  size_t seated = 0, reached = 0;
  bool goal_before_sitting = false;
  for (const clip::Frame& f : clip.frames) {
    if (f.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] == 1.0f) {
      ++seated;
      const Vec3 pelvis = f.joints.positions[0];
      const float facing = std::acos(
          std::clamp((f.root.linear() * Vec3::UnitZ()).dot(sit.target.goal_forward), -1.0f, 1.0f));
      if ((pelvis - *goal).norm() < 0.05f && facing < 5.0f * kPi / 180.0f) ++reached;
      EXPECT_TRUE(f.target.has_value());
    }
    if (f.goal.position.isApprox(*goal) &&
        f.actions[static_cast<int>(clip::Action::kWalk)] == 1.0f) {
      goal_before_sitting = true;  // the approach already aims at the seat
    }
  }
  EXPECT_GT(seated, 60u);  // 3 s seated at 30 fps, less the settling
  const absl::StatusOr<ClipReport> report = CheckClip(clip);
  ASSERT_TRUE(report.ok());
  EXPECT_EQ(report->goals.interactions, 1);
  EXPECT_EQ(report->goals.reached, 1);
  // A goal moved 10 cm away is no longer reached.
  clip::Clip moved = clip;
  for (clip::Frame& f : moved.frames) f.goal.position.x() += 0.1f;
  EXPECT_EQ(MeasureGoalReached(moved, {}).reached, 0);
  EXPECT_EQ(reached, seated);
  EXPECT_TRUE(goal_before_sitting);
  // It walks off afterwards and the object is no longer targeted.
  EXPECT_FALSE(clip.frames.back().target.has_value());
  EXPECT_EQ(clip.frames.back().actions[static_cast<int>(clip::Action::kIdle)], 1.0f);
}

TEST(InteractionTest, LyingPutsThePelvisOnTheBedAlongIt) {
  const Move lie = LieOn(LieSide::kBack, 3.0f);
  const clip::Clip clip = Record(InteractionScript(lie), 32);
  size_t lying = 0;
  for (const clip::Frame& f : clip.frames) {
    if (f.actions[static_cast<int>(clip::Action::kLieDown)] < 1.0f) continue;
    const Vec3 pelvis = f.joints.positions[0];
    const Vec3 head = f.joints.positions[skeleton::Index(skeleton::Joint::kHead)];
    if ((pelvis - lie.target.goal_position).norm() < 0.05f) {
      ++lying;
      // Head toward goal_forward, at about the height of the pelvis.
      EXPECT_GT((head - pelvis).normalized().dot(lie.target.goal_forward), 0.9f);
    }
  }
  EXPECT_GT(lying, 60u);
}

// Low beds and sofas (and a high bed): the folded legs turn with the
// reclining trunk and must not sweep the feet through the floor.
TEST(InteractionTest, LyingOnLowAndHighSurfacesKeepsTheFeetAboveTheFloor) {
  uint64_t seed = 60;
  for (float surface : {0.25f, 0.3f, 0.38f, 0.65f}) {
    for (LieSide side : {LieSide::kBack, LieSide::kLeft, LieSide::kRight}) {
      Move lie = LieOn(side, 2.0f);
      lie.target.surface_height = surface;
      lie.target.goal_position.y() = surface + 0.1f;
      lie.target.edge_position.y() = surface + 0.12f;
      const clip::Clip clip = Record(InteractionScript(lie), ++seed);
      const absl::StatusOr<ClipReport> report = CheckClip(clip);
      ASSERT_TRUE(report.ok());
      EXPECT_EQ(report->below_floor.frames_beyond_tolerance, 0)
          << "surface " << surface << " m, side " << static_cast<int>(side) << ": deepest "
          << report->below_floor.deepest_m << " m at frame " << report->below_floor.deepest_frame;
    }
  }
}

TEST(InteractionTest, RejectsABadTargetNamingTheField) {
  LocomotionScript script = InteractionScript(SitOn({}, 1.0f));
  script.moves[1].target.object_id.clear();
  EXPECT_THAT(ValidateScript(script).message(),
              ::testing::HasSubstr("script.moves[1].target.object_id"));
  script = InteractionScript(SitOn({}, 1.0f));
  script.moves[1].target.goal_forward = Vec3::UnitY();
  EXPECT_THAT(ValidateScript(script).message(),
              ::testing::HasSubstr("script.moves[1].target.goal_forward"));
  script = InteractionScript(LieOn(LieSide::kBack, 1.0f));
  script.moves[1].target.edge_position.x() = std::nanf("");
  EXPECT_THAT(ValidateScript(script).message(),
              ::testing::HasSubstr("script.moves[1].target.edge_position"));
}

TEST(AugmentTest, ScaledSeatsAreRefittedKeepingContacts) {
  const LocomotionScript script = InteractionScript(SitOn({}, 2.0f));
  const LocomotionStyle style = DrawStyle(50);
  for (const Vec3& scale : {Vec3(1, 0.8f, 1), Vec3(1.2f, 1.25f, 0.9f), Vec3(0.9f, 1.4f, 1.1f)}) {
    absl::StatusOr<InteractionTarget> target = ScaleTarget(script.moves[1].target, scale);
    ASSERT_TRUE(target.ok()) << target.status();
    EXPECT_NEAR(target->surface_height, 0.45f * scale.y(), 1e-5f);
    EXPECT_NEAR(target->goal_position.y() - target->surface_height, 0.12f, 1e-5f);
    absl::StatusOr<LocomotionScript> refit = Retarget(script, 1, *target, "-scaled");
    ASSERT_TRUE(refit.ok());
    absl::StatusOr<clip::Clip> clip = Locomote(*refit, style);
    ASSERT_TRUE(clip.ok());
    EXPECT_EQ(clip->sequence_id, "test-interaction-scaled");
    ExpectQualityTargets(*clip);
    // The pelvis rests on the new seat.
    bool seated = false;
    for (const clip::Frame& f : clip->frames) {
      if (f.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] == 1.0f) {
        seated = true;
        EXPECT_NEAR(f.joints.positions[0].y(), target->goal_position.y(), 0.02f);
      }
    }
    EXPECT_TRUE(seated);
  }
  EXPECT_THAT(ScaleTarget(script.moves[1].target, Vec3(3, 1, 1)).status().message(),
              ::testing::HasSubstr("scale"));
  EXPECT_FALSE(Retarget(script, 0, script.moves[1].target, "").ok());  // an idle move
}

}  // namespace
}  // namespace samp::studio
