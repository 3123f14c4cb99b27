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

// True for the actions an object of `category` affords: kSit on every
// interactable category (chairs, armchairs, stools, benches, sofas,
// L-shaped sofas, beds), kLieDown on beds (and sofas, which the data lies
// on too, if the studio's data has them; see the .cc).
bool Affords(scene::ObjectCategory category, clip::Action action);

// `count` goals on `object` for `action` (kSit or kLieDown): GoalNet on the
// object's interaction grid (relative to its centre), z drawn from `random`,
// each goal then made usable:
// - forward projected to the floor and normalised;
// - position kept on the object's surface, not inside it: a goal whose
//   pelvis would lie inside the geometry is raised until it clears it, and
//   one floating above the surface is lowered onto it (within the object's
//   bounding box, padded by 0.2 m).
// Deterministic in (object, action, count, random's state).
// Errors: InvalidArgument naming "action" when the object does not afford it
// or the object has no interaction grid, "count" outside [1,
// GoalNetLimits::kMaxGoals].
absl::StatusOr<std::vector<InteractionGoal>> SampleInteractionGoals(
    const scene::Scene& scene, const scene::SceneObject& object, clip::Action action, int count,
    const model::GoalNet& goal_net, base::SeededRandom* random);

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_GOALS_H_
