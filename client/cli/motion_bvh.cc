#include "client/cli/motion_bvh.h"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"

namespace samp::cli {
namespace {

constexpr double kFrameRate = 30.0;     // the service's, samp.v1 Frame
constexpr float kEndSiteLength = 0.1f;  // [Units: m]

const std::vector<bvh::Channel>& RotationChannels() {
  static const std::vector<bvh::Channel> kChannels = {
      bvh::Channel::kZrotation, bvh::Channel::kXrotation, bvh::Channel::kYrotation};
  return kChannels;
}

geometry::Vec3 ToGeometry(const client::Vec3& v) { return {v.x, v.y, v.z}; }

absl::Status ValidateSkeleton(const client::Skeleton& skeleton) {
  const size_t n = skeleton.joint_names.size();
  if (n == 0) return absl::InvalidArgumentError("skeleton.joint_names: empty");
  if (skeleton.parents.size() != n || skeleton.rest_offsets.size() != n) {
    return absl::InvalidArgumentError(absl::StrCat("skeleton: ", n, " joint_names but ",
                                                   skeleton.parents.size(), " parents and ",
                                                   skeleton.rest_offsets.size(), " rest_offsets"));
  }
  for (size_t j = 0; j < n; ++j) {
    const std::string& name = skeleton.joint_names[j];
    if (name.empty() || std::any_of(name.begin(), name.end(), [](char c) {
          return absl::ascii_isspace(static_cast<unsigned char>(c)) || c == '{' || c == '}';
        })) {
      return absl::InvalidArgumentError(
          absl::StrCat("skeleton.joint_names[", j, "]: '", name, "' is not one token"));
    }
    const int parent = skeleton.parents[j];
    if ((j == 0) != (parent == -1) || parent >= static_cast<int>(j) || parent < -1) {
      return absl::InvalidArgumentError(
          absl::StrCat("skeleton.parents[", j, "]: ", parent,
                       " (joint 0 must be the only root and every parent must precede its child)"));
    }
    if (!ToGeometry(skeleton.rest_offsets[j]).allFinite()) {
      return absl::InvalidArgumentError(absl::StrCat("skeleton.rest_offsets[", j, "]: not finite"));
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<bvh::Bvh> MotionToBvh(const client::Skeleton& skeleton,
                                     const std::vector<client::Frame>& frames) {
  if (absl::Status valid = ValidateSkeleton(skeleton); !valid.ok()) return valid;
  const int n = static_cast<int>(skeleton.joint_names.size());
  // The streamed order need not be depth-first (ours is not), so the file
  // order is a depth-first walk and `order` maps back.
  std::vector<int> order;
  std::vector<int> file_index(n, -1);
  std::vector<bool> has_child(n, false);
  for (int j = 1; j < n; ++j) has_child[skeleton.parents[j]] = true;
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const int j = stack.back();
    stack.pop_back();
    file_index[j] = static_cast<int>(order.size());
    order.push_back(j);
    for (int c = n - 1; c > j; --c) {
      if (skeleton.parents[c] == j) stack.push_back(c);
    }
  }

  bvh::Bvh result;
  result.frame_time = 1.0 / kFrameRate;
  for (int j : order) {
    bvh::BvhJoint joint;
    joint.name = skeleton.joint_names[j];
    const int parent = skeleton.parents[j];
    joint.parent = parent < 0 ? -1 : file_index[parent];
    joint.offset = ToGeometry(skeleton.rest_offsets[j]);
    if (parent < 0) {
      joint.channels = {bvh::Channel::kXposition, bvh::Channel::kYposition,
                        bvh::Channel::kZposition};
    }
    joint.channels.insert(joint.channels.end(), RotationChannels().begin(),
                          RotationChannels().end());
    if (!has_child[j]) {
      const float length = joint.offset.norm();
      joint.end_site = length > 1e-6f ? geometry::Vec3(joint.offset * (kEndSiteLength / length))
                                      : geometry::Vec3(0, kEndSiteLength, 0);
    }
    result.joints.push_back(std::move(joint));
  }

  result.num_frames = static_cast<int>(frames.size());
  result.motion.reserve(frames.size() * result.NumChannels());
  for (size_t f = 0; f < frames.size(); ++f) {
    const client::Frame& frame = frames[f];
    if (frame.local_rotations.size() != static_cast<size_t>(n)) {
      return absl::InvalidArgumentError(
          absl::StrCat("frames[", f, "].local_rotations: ", frame.local_rotations.size(), " for ",
                       n, " joints"));
    }
    if (frame.global_positions.size() != static_cast<size_t>(n)) {
      return absl::InvalidArgumentError(
          absl::StrCat("frames[", f, "].global_positions: ", frame.global_positions.size(), " for ",
                       n, " joints (the root's position comes from there)"));
    }
    for (int j : order) {
      if (j == 0) {
        const geometry::Vec3 root = ToGeometry(frame.global_positions[0]);
        if (!root.allFinite()) {
          return absl::InvalidArgumentError(
              absl::StrCat("frames[", f, "].global_positions[0]: not finite"));
        }
        for (int a = 0; a < 3; ++a) result.motion.push_back(root[a]);
      }
      const client::Quaternion& r = frame.local_rotations[j];
      const geometry::Quat q(r.w, r.x, r.y, r.z);
      if (!q.coeffs().allFinite() || q.norm() < 1e-6f) {
        return absl::InvalidArgumentError(
            absl::StrCat("frames[", f, "].local_rotations[", j, "]: not a finite rotation"));
      }
      for (float angle : bvh::QuatToEuler(RotationChannels(), q.normalized())) {
        result.motion.push_back(angle);
      }
    }
  }
  return result;
}

absl::Status WriteMotionBvh(const client::Skeleton& skeleton,
                            const std::vector<client::Frame>& frames, const std::string& path) {
  absl::StatusOr<bvh::Bvh> motion = MotionToBvh(skeleton, frames);
  if (!motion.ok()) return motion.status();
  absl::StatusOr<std::string> text = bvh::WriteBvh(*motion);
  if (!text.ok()) return text.status();
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << *text;
  out.close();
  if (!out) return absl::InternalError(absl::StrCat("cannot write '", path, "'"));
  return absl::OkStatus();
}

}  // namespace samp::cli
