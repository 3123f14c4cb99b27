// The procedural locomotion of studio/locomotion.h: quality targets of
// issue 3 on generated clips, and the behaviour each stage promises.
#include "studio/locomotion.h"

#include <cmath>
#include <cstdio>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "studio/checks.h"
#include "studio/style.h"

namespace samp::studio {
namespace {

constexpr float kPi = 3.14159265f;

Move Idle(float seconds) {
  Move m;
  m.kind = Move::Kind::kIdle;
  m.duration_s = seconds;
  return m;
}
Move Turn(float yaw) {
  Move m;
  m.kind = Move::Kind::kTurn;
  m.yaw = yaw;
  return m;
}
Move Follow(std::vector<Vec2> route, Gait gait, float speed = 0.0f) {
  Move m;
  m.kind = Move::Kind::kFollow;
  m.route = std::move(route);
  m.gait = gait;
  m.speed = speed;
  return m;
}

LocomotionScript WalkScript() {
  LocomotionScript s;
  s.moves = {Idle(1.0f), Follow({{0, 4}, {3, 7}, {3, 10}, {-1, 11}}, Gait::kWalk), Idle(1.5f)};
  s.sequence_id = "test-walk";
  return s;
}
LocomotionScript RunScript() {
  LocomotionScript s;
  s.moves = {Idle(1.0f), Follow({{0, 8}, {5, 14}, {5, 22}}, Gait::kRun), Idle(1.5f)};
  s.sequence_id = "test-run";
  return s;
}
LocomotionScript TurnScript() {
  LocomotionScript s;
  s.moves = {Idle(1.0f),     Turn(kPi), Idle(0.5f), Follow({{0, -2}}, Gait::kWalk),
             Turn(-kPi / 2), Idle(1.0f)};
  s.sequence_id = "test-turn";
  return s;
}
LocomotionScript MixedScript() {
  LocomotionScript s;
  s.moves = {Idle(1.0f), Follow({{0, 4}}, Gait::kWalk), Follow({{0, 14}, {4, 20}}, Gait::kRun),
             Follow({{6, 24}}, Gait::kWalk), Idle(1.5f)};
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

}  // namespace
}  // namespace samp::studio
