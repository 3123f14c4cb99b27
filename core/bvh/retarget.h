// Retargeting BVH motion onto the project's 22-joint skeleton: a name mapping
// from a source skeleton's joints to ours, unit scaling and resampling to our
// frame rate. The CMU mapping reads the cgspeed conversion of the CMU Graphics
// Lab database (120 fps, Y up, facing +Z, left +X: the same axes as ours, so
// no axis change), whose length unit is 0.056444 m.
//
// CMU data acknowledgement (required when it is used): "The data used in this
// project was obtained from mocap.cs.cmu.edu. The database was created with
// funding from NSF EIA-0196217."
#ifndef SAMP_CORE_BVH_RETARGET_H_
#define SAMP_CORE_BVH_RETARGET_H_

#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/bvh/bvh.h"
#include "core/skeleton/skeleton.h"

namespace samp::bvh {

// Where one of our joints is found in a source skeleton. Its position is
// lerp(position(joint), position(towards), fraction) (just `joint` when
// `towards` is empty): the source may have no joint where ours is (CMU has no
// separate collar or mid-spine joint). Its rotation is the source rotation of
// `rotation_from` (default: `joint`), the joint whose rotation turns the bone
// leaving our joint, re-aligned so that the source's rest pose direction of
// that bone maps onto our rest pose direction.
struct JointSource {
  std::string joint;
  std::string towards;
  float fraction = 0.0f;  // [Limit: 0 .. 1]
  std::string rotation_from;
};
using JointMapping = std::array<JointSource, skeleton::kJointCount>;

// The cgspeed CMU skeleton (Hips, LeftUpLeg, ..., Spine, Spine1, Neck1, Head,
// LeftShoulder, LeftArm, LeftForeArm, LeftHand, ...).
const JointMapping& CmuMapping();
// Our own joint names (skeleton::JointName), as written by ExportBvh.
const JointMapping& SampMapping();

struct RetargetOptions {
  float metres_per_unit = 1.0f;     // [Units: m per file unit] [Limit: > 0]
  double frame_rate = 30.0;         // [Units: Hz] [Limit: 1 .. 1000] output rate
  int first_frame = 0;              // [Limit: 0 .. num_frames - 1] source frame of output 0
  int max_output_frames = 108'000;  // [Limit: > 0] one hour at 30 fps
  // The source's up axis. kZ: the file is Z up with the character facing -Y
  // (Blender's front view); it is turned into ours by geometry::ToYUp.
  geometry::UpAxis up_axis = geometry::UpAxis::kY;
};

// Options for the cgspeed CMU files: CMU units (0.056444 m), and frame 0
// skipped because cgspeed wrote a synthetic T-pose there (round angles,
// legs straightened) before the captured motion.
RetargetOptions CmuRetargetOptions();

// Motion on our 22 joints, at options.frame_rate, starting at source frame
// options.first_frame; frame k is the source at time k / frame_rate after it
// (linear / slerp interpolation between source frames), up to the source's
// last frame.
struct RetargetedMotion {
  double frame_rate = 30.0;
  // Per frame: our joints' world positions (metres, the source's own bone
  // lengths, scaled) and world rotations relative to our rest pose (the
  // identity means the joint is oriented as in our rest pose).
  std::vector<skeleton::GlobalPose> frames;
  // The same rotations as local rotations (skeleton::ToLocal) with the pelvis
  // position: feed ForwardKinematics to get the motion with our bone lengths.
  std::vector<skeleton::Pose> poses;
  // The source joint whose position each of our joints takes (index into
  // Bvh::joints; the first of a lerp pair).
  std::array<int, skeleton::kJointCount> source_joint;
};

// Errors: NotFound naming our joint and the missing source joint name;
// InvalidArgument for bad options (naming the field) or a BVH failing
// ValidateBvh; ResourceExhausted beyond max_output_frames. `target` gives our
// rest pose's bone directions. Thread-safe (pure).
absl::StatusOr<RetargetedMotion> Retarget(const Bvh& source, const JointMapping& mapping,
                                          const skeleton::Skeleton& target,
                                          const RetargetOptions& options = {});

}  // namespace samp::bvh

#endif  // SAMP_CORE_BVH_RETARGET_H_
