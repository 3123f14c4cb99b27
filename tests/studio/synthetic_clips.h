// Small hand-built clips for the studio's tests: a rest pose gliding along
// +Z (both feet sliding on the floor) and a clean procedural walk (each foot
// planted during stance, lifted during swing, legs solved with two-bone IK).
#ifndef SAMP_TESTS_STUDIO_SYNTHETIC_CLIPS_H_
#define SAMP_TESTS_STUDIO_SYNTHETIC_CLIPS_H_

#include <functional>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio::testing {

// A clip of `frames` frames at 30 fps whose frame t is the forward
// kinematics of pose(t) (t in seconds), with the root from RootFrame.
clip::Clip ClipFromPoses(const skeleton::Skeleton& skeleton, int frames,
                         const std::function<skeleton::Pose(float)>& pose);

// The rest pose translated along +Z at `speed` m/s: both feet on the floor
// and moving at `speed`.
clip::Clip GlidingRestPose(const skeleton::Skeleton& skeleton, float speed, int frames);

// A walk along +Z at 0.8 m/s, a gait cycle every 0.8 s: each ankle stays
// put during its stance half, and during its swing half lifts first, moves
// forward while lifted and sets down again, so no foot moves while near the
// floor. `arm_raise_deg` raises both arms by that angle at the shoulders
// (a visible difference between otherwise equal clips).
clip::Clip CleanWalk(const skeleton::Skeleton& skeleton, int frames, float arm_raise_deg = 0.0f);

}  // namespace samp::studio::testing

#endif  // SAMP_TESTS_STUDIO_SYNTHETIC_CLIPS_H_
