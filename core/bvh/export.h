// Export of our skeleton's motion as BVH, so that a person can open a clip in
// Blender or any BVH viewer.
#ifndef SAMP_CORE_BVH_EXPORT_H_
#define SAMP_CORE_BVH_EXPORT_H_

#include <vector>

#include "absl/status/statusor.h"
#include "core/bvh/bvh.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::bvh {

enum class RotationOrder { kZXY, kXYZ };

struct ExportOptions {
  double frame_rate = 30.0;  // [Units: Hz] [Limit: > 0]
  RotationOrder rotation_order = RotationOrder::kZXY;
};

// A BVH of `poses` on `skeleton`: joints named by skeleton::JointName in our
// index order, OFFSETs from the rest offsets (metres; the pelvis's OFFSET is
// its rest position), the pelvis with 6 channels (X/Y/Z position, then three
// rotations), every other joint with three rotation channels, leaves (feet,
// head, wrists) with a short End Site so viewers draw their bones. Because
// our rest rotations are the identity, the BVH's rest pose is our rest pose
// and its rotation channels are our local rotations. Errors: InvalidArgument
// for a bad frame rate or a non-finite pose (naming the frame).
absl::StatusOr<Bvh> ExportBvh(const skeleton::Skeleton& skeleton,
                              const std::vector<skeleton::Pose>& poses,
                              const ExportOptions& options = {});

// A clip as BVH: the skeleton of clip.proportions, the clip's frame rate
// (options.frame_rate is ignored) and each frame's local rotations
// (skeleton::ToLocal of its joints). Joint positions are reproduced exactly
// when the clip's bone lengths are those of its proportions (the studio's
// clips are, within the 1 mm bone-length check). Errors: those of
// Skeleton::Create and ExportBvh, and InvalidArgument for a clip failing
// clip::ValidateClip.
absl::StatusOr<Bvh> ExportClipBvh(const clip::Clip& clip, const ExportOptions& options = {});

}  // namespace samp::bvh

#endif  // SAMP_CORE_BVH_EXPORT_H_
