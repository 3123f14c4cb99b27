#include "core/bvh/export.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace samp::bvh {
namespace {

using skeleton::Index;
using skeleton::Joint;

std::vector<Channel> RotationChannels(RotationOrder order) {
  if (order == RotationOrder::kXYZ) {
    return {Channel::kXrotation, Channel::kYrotation, Channel::kZrotation};
  }
  return {Channel::kZrotation, Channel::kXrotation, Channel::kYrotation};
}

// A tip for each leaf, so that viewers draw its bone: the foot's runs forward
// along the floor, the head's up, the wrists' along the arm (about a hand).
std::optional<geometry::Vec3> EndSite(Joint j) {
  switch (j) {
    case Joint::kLeftFoot:
    case Joint::kRightFoot:
      return geometry::Vec3(0.0f, 0.0f, 0.06f);
    case Joint::kHead:
      return geometry::Vec3(0.0f, 0.12f, 0.0f);
    case Joint::kLeftWrist:
      return geometry::Vec3(0.08f, 0.0f, 0.0f);
    case Joint::kRightWrist:
      return geometry::Vec3(-0.08f, 0.0f, 0.0f);
    default:
      return std::nullopt;
  }
}

}  // namespace

absl::StatusOr<Bvh> ExportBvh(const skeleton::Skeleton& skeleton,
                              const std::vector<skeleton::Pose>& poses,
                              const ExportOptions& options) {
  if (!(options.frame_rate > 0.0) || !std::isfinite(options.frame_rate)) {
    return absl::InvalidArgumentError("options.frame_rate: must be finite and > 0");
  }
  const std::vector<Channel> rotations = RotationChannels(options.rotation_order);
  Bvh bvh;
  bvh.frame_time = 1.0 / options.frame_rate;
  // BVH needs depth-first order; ours is not (the right leg follows the left
  // foot but the spine follows the right foot, and the neck comes between the
  // two arms), so the file order is a depth-first walk and `order` maps back.
  std::vector<int> order;
  std::vector<int> file_index(skeleton::kJointCount, -1);
  std::vector<int> stack = {Index(Joint::kPelvis)};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    file_index[j] = static_cast<int>(order.size());
    order.push_back(j);
    for (int c = skeleton::kJointCount - 1; c >= 0; --c) {
      if (skeleton::Parent(skeleton::JointAt(c)) == j) stack.push_back(c);
    }
  }
  for (int j : order) {
    const Joint joint = skeleton::JointAt(j);
    BvhJoint b;
    b.name = std::string(skeleton::JointName(joint));
    const int parent = skeleton::Parent(joint);
    b.parent = parent < 0 ? -1 : file_index[parent];
    b.offset = skeleton.RestOffset(joint);
    if (parent < 0) {
      b.channels = {Channel::kXposition, Channel::kYposition, Channel::kZposition};
    }
    b.channels.insert(b.channels.end(), rotations.begin(), rotations.end());
    b.end_site = EndSite(joint);
    bvh.joints.push_back(std::move(b));
  }
  bvh.num_frames = static_cast<int>(poses.size());
  bvh.motion.reserve(poses.size() * bvh.NumChannels());
  for (size_t f = 0; f < poses.size(); ++f) {
    const skeleton::Pose& pose = poses[f];
    if (!pose.root_position.allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("poses[", f, "].root_position: not finite"));
    }
    for (int j : order) {
      if (j == Index(Joint::kPelvis)) {
        for (int a = 0; a < 3; ++a) bvh.motion.push_back(pose.root_position[a]);
      }
      const geometry::Quat& q = pose.local_rotations[j];
      if (!q.coeffs().allFinite() || q.norm() < 1e-6f) {
        return absl::InvalidArgumentError(
            absl::StrCat("poses[", f, "].local_rotations[", j, "]: not a finite rotation"));
      }
      for (float angle : QuatToEuler(rotations, q.normalized())) bvh.motion.push_back(angle);
    }
  }
  return bvh;
}

absl::StatusOr<Bvh> ExportClipBvh(const clip::Clip& clip, const ExportOptions& options) {
  if (absl::Status valid = clip::ValidateClip(clip); !valid.ok()) return valid;
  absl::StatusOr<skeleton::Skeleton> skeleton = skeleton::Skeleton::Create(clip.proportions);
  if (!skeleton.ok()) return skeleton.status();
  std::vector<skeleton::Pose> poses;
  poses.reserve(clip.frames.size());
  for (const clip::Frame& frame : clip.frames) poses.push_back(skeleton::ToLocal(frame.joints));
  ExportOptions at_clip_rate = options;
  at_clip_rate.frame_rate = clip.frame_rate;
  return ExportBvh(*skeleton, poses, at_clip_rate);
}

}  // namespace samp::bvh
