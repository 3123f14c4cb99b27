// Small hand-built clips for the core/model tests.
#ifndef SAMP_TESTS_CORE_MODEL_TEST_CLIPS_H_
#define SAMP_TESTS_CORE_MODEL_TEST_CLIPS_H_

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::model::testing {

// The rest pose, its pelvis turning about +Y at a constant rate and moving
// in a straight line, so every feature has a closed form:
//   pelvis(t) = kStart + kVelocity * t (t = frame / 30 s), heading
//   yaw(frame) = kYaw0 + kYawPerFrame * frame (RootYaw convention),
//   goal = kGoalPosition facing kGoalForward with sit weight frame / frames,
//   actions walk = 1, contacts[c] = 0.1 * (c + 1).
inline constexpr float kYaw0 = 0.4f;
inline constexpr float kYawPerFrame = 0.02f;
inline const geometry::Vec3 kStart(3.0f, 0.0f, -2.0f);  // y: added to the rest pelvis height
inline const geometry::Vec3 kVelocity(0.5f, 0.0f, 0.8f);
inline const geometry::Vec3 kGoalPosition(4.0f, 0.5f, 6.0f);
inline const geometry::Vec3 kGoalForward(1.0f, 0.0f, 0.0f);
clip::Clip YawingRestPose(const skeleton::Skeleton& skeleton, int frames);

// A walk along a curve: the pelvis turns and bobs, legs, arms, spine and
// head swing, labels blend from idle to walk to sit, contacts alternate,
// the goal is the root 1 s ahead (lifted to pelvis height); it starts away
// from the origin. For round trips and re-expression.
clip::Clip TurningWalk(const skeleton::Skeleton& skeleton, int frames);

}  // namespace samp::model::testing

#endif  // SAMP_TESTS_CORE_MODEL_TEST_CLIPS_H_
