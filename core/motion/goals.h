// Interaction goals on an object: GoalNet's samples made usable (the one
// implementation behind the SampleGoals RPC and an Interact command without a
// goal).
#ifndef SAMP_CORE_MOTION_GOALS_H_
#define SAMP_CORE_MOTION_GOALS_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/base/seeded_random.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/model/goal_net.h"
#include "core/scene/scene.h"

namespace samp::motion {

using geometry::Vec3;

// A pelvis goal for sitting or lying: where the pelvis rests (world, m) and
// the horizontal unit direction the person faces.
struct InteractionGoal {
  Vec3 position = Vec3::Zero();
  Vec3 forward = Vec3::UnitZ();
};

// True for the actions an object of `category` affords, as the studio's
// data has them (core/furniture/seats.cc): kSit on chairs, armchairs,
// stools, benches, sofas and L-shaped sofas; kLieDown on beds, sofas and
// L-shaped sofas. Beds carry only lie goals (their edge is sat on only on the
// way to lying), so kSit on a bed is false.
bool Affords(scene::ObjectCategory category, clip::Action action);

// `count` goals on `object` for `action` (kSit or kLieDown): GoalNet on the
// object's interaction grid (relative to its frame, box_to_world), z drawn
// from `random`, each goal then made usable:
// - forward projected to the floor and normalised;
// - position clamped to the object's bounding box padded by 0.2 m and kept
//   on the object's surface, not inside it: GoalNet's height (the pelvis
//   0.1 m above the seat, as the studio's goals) is kept when the seat point
//   below the pelvis rests on geometry within 0.12 m; a seat point inside a
//   solid is raised until it clears it, one floating higher is lowered onto
//   the first surface below;
// - then clear of the geometry: a pelvis inside a solid or closer than
//   0.07 m to any surface (in the cushions, in the backrest) is moved the
//   least that clears it: up to 0.2 m in 1 cm steps, up and along one of
//   eight headings from its forward (equal moves prefer up, then forward,
//   away from the back; for lying, toward the feet). At most 2^18 moves
//   are tried per call. A goal that none clears is kept where it was and
//   returned after all those that are clear.
// The fallback forward, where GoalNet's is not horizontal, is the grid
// frame's +Z (the object's front, scene::FindObjectFrame).
// GoalNet is not told the action, and the studio's data gives sofas both
// sit and lie goals, so on a sofa or L-shaped sofa 4 x count candidates are
// drawn and those that look most like `action` kept (a sitting pelvis has a
// backrest behind it and free space ahead for the legs; a lying one has
// cushion along its forward).
// Deterministic in (object, action, count, random's state).
// Errors: InvalidArgument naming "action" when the object does not afford it
// or the object has no interaction grid, "count" outside [1,
// GoalNetLimits::kMaxGoals].
absl::StatusOr<std::vector<InteractionGoal>> SampleInteractionGoals(
    const scene::Scene& scene, const scene::SceneObject& object, clip::Action action, int count,
    const model::GoalNet& goal_net, base::SeededRandom* random);

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_GOALS_H_
