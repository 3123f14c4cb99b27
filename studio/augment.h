// Augmentation as in the paper (issue 4): the same motion re-fitted to
// scaled and switched objects. The studio's motion is procedural, so the
// re-fit is exact rather than a post-hoc edit: a script is re-synthesised
// with the same style (speeds, timing, posture, hands, legs) against the new
// target, and the IK of studio/synthesize.cc places pelvis, feet and hands
// on the new geometry, keeping every contact.
//
// Frames: InteractionTarget is in world coordinates; scaling happens in the
// object's own frame (object_transform), about its origin (the catalog
// model's floor centre), so a scaled seat stays on the floor.
//
// Thread safety: pure functions.
#ifndef SAMP_STUDIO_AUGMENT_H_
#define SAMP_STUDIO_AUGMENT_H_

#include <cstddef>
#include <string_view>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "studio/locomotion.h"

namespace samp::studio {

// The target of an object scaled by `scale` (x, y, z in the object's frame):
// goal, edge, surface, armrest and rung heights and the armrest spacing
// scale with it; forward directions are re-derived so they stay horizontal
// and unit. Errors: InvalidArgument for a scale outside [0.5, 2] per axis
// (naming "scale").
absl::StatusOr<InteractionTarget> ScaleTarget(const InteractionTarget& target,
                                              const geometry::Vec3& scale);

// `script` with move `move_index` (a kSit or kLie) aimed at `target`
// instead, and `suffix` appended to its sequence id. The move's route (the
// way to the seat, which ends before the stand point) is kept: the root
// planner walks on from it to the new stand point. Errors: InvalidArgument
// when the move is not a kSit / kLie or the index is out of range.
absl::StatusOr<LocomotionScript> Retarget(const LocomotionScript& script, size_t move_index,
                                          const InteractionTarget& target, std::string_view suffix);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_AUGMENT_H_
