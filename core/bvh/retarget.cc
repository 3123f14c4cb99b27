#include "core/bvh/retarget.h"

#include <cmath>

#include "absl/strings/str_cat.h"

namespace samp::bvh {
namespace {

using skeleton::Index;
using skeleton::Joint;
using skeleton::JointAt;
using skeleton::kJointCount;

absl::string_view A(std::string_view s) { return absl::string_view(s.data(), s.size()); }

JointMapping MakeCmuMapping() {
  JointMapping m;
  auto set = [&m](Joint j, std::string joint, std::string towards = "", float fraction = 0.0f,
                  std::string rotation_from = "") {
    m[Index(j)] = {std::move(joint), std::move(towards), fraction, std::move(rotation_from)};
  };
  set(Joint::kPelvis, "Hips");
  set(Joint::kLeftHip, "LeftUpLeg");
  set(Joint::kLeftKnee, "LeftLeg");
  set(Joint::kLeftAnkle, "LeftFoot");
  set(Joint::kLeftFoot, "LeftToeBase");
  set(Joint::kRightHip, "RightUpLeg");
  set(Joint::kRightKnee, "RightLeg");
  set(Joint::kRightAnkle, "RightFoot");
  set(Joint::kRightFoot, "RightToeBase");
  // CMU's spine is LowerBack (at the hips), Spine, Spine1 (where neck and
  // shoulders branch); ours has three segments above the pelvis, so spine2 is
  // put halfway along CMU's Spine bone.
  set(Joint::kSpine1, "Spine");
  set(Joint::kSpine2, "Spine", "Spine1", 0.5f);
  set(Joint::kSpine3, "Spine1");
  // CMU's Neck sits at Spine1 (zero offset); Neck1 is the base of the neck.
  set(Joint::kNeck, "Neck1");
  set(Joint::kHead, "Head");
  // CMU's LeftShoulder also sits at Spine1 and its bone runs to LeftArm (the
  // shoulder joint); our collar joint is halfway along that bone.
  set(Joint::kLeftCollar, "LeftShoulder", "LeftArm", 0.5f);
  set(Joint::kLeftShoulder, "LeftArm");
  set(Joint::kLeftElbow, "LeftForeArm");
  set(Joint::kLeftWrist, "LeftHand");
  set(Joint::kRightCollar, "RightShoulder", "RightArm", 0.5f);
  set(Joint::kRightShoulder, "RightArm");
  set(Joint::kRightElbow, "RightForeArm");
  set(Joint::kRightWrist, "RightHand");
  return m;
}

JointMapping MakeSampMapping() {
  JointMapping m;
  for (Joint j : skeleton::AllJoints()) m[Index(j)].joint = std::string(skeleton::JointName(j));
  return m;
}

// The joint at the far end of the bone whose direction defines each joint's
// rotation: the only child, the spine for the pelvis, the neck for the chest;
// -1 for leaves, whose own incoming bone is used instead.
std::array<int, kJointCount> BoneChild() {
  std::array<int, kJointCount> child;
  child.fill(-1);
  for (Joint j : skeleton::AllJoints()) {
    const int p = skeleton::Parent(j);
    if (p >= 0 && child[p] < 0) child[p] = Index(j);
  }
  child[Index(Joint::kPelvis)] = Index(Joint::kSpine1);
  child[Index(Joint::kSpine3)] = Index(Joint::kNeck);
  return child;
}

struct ResolvedSource {
  int joint = -1;
  int towards = -1;
  float fraction = 0.0f;
  int rotation_from = -1;
};

absl::StatusOr<int> Find(const Bvh& bvh, Joint ours, const std::string& name) {
  const int i = bvh.FindJoint(name);
  if (i < 0) {
    return absl::NotFoundError(absl::StrCat("mapping for ", A(skeleton::JointName(ours)),
                                            ": BVH joint \"", name.substr(0, 64), "\" not found"));
  }
  return i;
}

geometry::Vec3 SourcePosition(const BvhGlobalPose& pose, const ResolvedSource& s) {
  if (s.towards < 0) return pose.positions[s.joint];
  return (1.0f - s.fraction) * pose.positions[s.joint] + s.fraction * pose.positions[s.towards];
}

}  // namespace

const JointMapping& CmuMapping() {
  static const JointMapping* const mapping = new JointMapping(MakeCmuMapping());
  return *mapping;
}

const JointMapping& SampMapping() {
  static const JointMapping* const mapping = new JointMapping(MakeSampMapping());
  return *mapping;
}

RetargetOptions CmuRetargetOptions() {
  RetargetOptions options;
  options.metres_per_unit = 0.056444f;
  options.first_frame = 1;
  return options;
}

absl::StatusOr<RetargetedMotion> Retarget(const Bvh& source, const JointMapping& mapping,
                                          const skeleton::Skeleton& target,
                                          const RetargetOptions& options) {
  if (!(options.metres_per_unit > 0.0f) || !std::isfinite(options.metres_per_unit)) {
    return absl::InvalidArgumentError("options.metres_per_unit: must be finite and > 0");
  }
  if (!(options.frame_rate >= 1.0 && options.frame_rate <= 1000.0)) {
    return absl::InvalidArgumentError("options.frame_rate: must be in [1, 1000]");
  }
  if (options.max_output_frames <= 0) {
    return absl::InvalidArgumentError("options.max_output_frames: must be > 0");
  }
  absl::Status valid = ValidateBvh(source);
  if (!valid.ok()) return valid;
  if (source.num_frames == 0) return absl::InvalidArgumentError("source: BVH has no frames");
  if (options.first_frame < 0 || options.first_frame >= source.num_frames) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.first_frame: must be in [0, ", source.num_frames - 1, "]"));
  }

  std::array<ResolvedSource, kJointCount> resolved;
  for (Joint j : skeleton::AllJoints()) {
    const JointSource& s = mapping[Index(j)];
    ResolvedSource& r = resolved[Index(j)];
    absl::StatusOr<int> joint = Find(source, j, s.joint);
    if (!joint.ok()) return joint.status();
    r.joint = *joint;
    if (!s.towards.empty()) {
      absl::StatusOr<int> towards = Find(source, j, s.towards);
      if (!towards.ok()) return towards.status();
      r.towards = *towards;
      if (!(s.fraction >= 0.0f && s.fraction <= 1.0f)) {
        return absl::InvalidArgumentError(absl::StrCat("mapping for ", A(skeleton::JointName(j)),
                                                       ": fraction must be in [0, 1]"));
      }
      r.fraction = s.fraction;
    }
    r.rotation_from = r.joint;
    if (!s.rotation_from.empty()) {
      absl::StatusOr<int> from = Find(source, j, s.rotation_from);
      if (!from.ok()) return from.status();
      r.rotation_from = *from;
    }
  }

  // Rest alignment: rotation taking our rest bone direction onto the
  // source's rest bone direction, so that source rotation * alignment turns
  // our rest bone the way the source turns its own.
  // Source world -> our world; rotations are conjugated by it.
  const Eigen::Matrix3f to_ours = geometry::ToYUp(options.up_axis);
  const geometry::Quat to_ours_q(to_ours);
  const BvhGlobalPose source_rest = EvaluateRest(source);
  const std::array<int, kJointCount> child = BoneChild();
  std::array<geometry::Quat, kJointCount> alignment;
  for (Joint j : skeleton::AllJoints()) {
    const int i = Index(j);
    geometry::Vec3 ours, theirs;
    if (child[i] >= 0) {
      ours = target.RestPosition(JointAt(child[i])) - target.RestPosition(j);
      theirs = to_ours * (SourcePosition(source_rest, resolved[child[i]]) -
                          SourcePosition(source_rest, resolved[i]));
    } else {
      const int p = skeleton::Parent(j);
      ours = target.RestPosition(j) - target.RestPosition(JointAt(p));
      theirs = to_ours * (SourcePosition(source_rest, resolved[i]) -
                          SourcePosition(source_rest, resolved[p]));
    }
    alignment[i] = (ours.norm() > 1e-6f && theirs.norm() > 1e-6f)
                       ? geometry::Quat::FromTwoVectors(ours, theirs)
                       : geometry::Quat::Identity();
  }

  const int first = options.first_frame;
  const double duration = (source.num_frames - 1 - first) * source.frame_time;
  const double count = std::floor(duration * options.frame_rate + 1e-6) + 1.0;
  if (count > options.max_output_frames) {
    return absl::ResourceExhaustedError(
        absl::StrCat("retargeting gives ", count,
                     " frames, more than max_output_frames = ", options.max_output_frames));
  }
  RetargetedMotion out;
  out.frame_rate = options.frame_rate;
  for (int i = 0; i < kJointCount; ++i) out.source_joint[i] = resolved[i].joint;
  const int frames = static_cast<int>(count);
  out.frames.resize(frames);
  out.poses.resize(frames);
  for (int k = 0; k < frames; ++k) {
    const double s = first + k / options.frame_rate / source.frame_time;
    int i0 = static_cast<int>(std::floor(s + 1e-6));
    if (i0 > source.num_frames - 1) i0 = source.num_frames - 1;
    float w = static_cast<float>(s - i0);
    if (w < 1e-4f || i0 == source.num_frames - 1) w = 0.0f;
    const BvhGlobalPose a = EvaluateFrame(source, i0);
    const BvhGlobalPose b = w > 0.0f ? EvaluateFrame(source, i0 + 1) : a;
    skeleton::GlobalPose& g = out.frames[k];
    for (int j = 0; j < kJointCount; ++j) {
      const geometry::Vec3 pa = SourcePosition(a, resolved[j]);
      const geometry::Vec3 pb = SourcePosition(b, resolved[j]);
      g.positions[j] = options.metres_per_unit * (to_ours * ((1.0f - w) * pa + w * pb));
      const int r = resolved[j].rotation_from;
      const geometry::Quat q = a.rotations[r].slerp(w, b.rotations[r]);
      g.rotations[j] = (to_ours_q * q * to_ours_q.conjugate() * alignment[j]).normalized();
    }
    out.poses[k] = skeleton::ToLocal(g);
  }
  return out;
}

}  // namespace samp::bvh
