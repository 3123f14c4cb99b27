#include "studio/realism/keypoints.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <optional>
#include <string_view>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio::realism {
namespace {

// One layout: the joint name of each keypoint ("" where the layout has none).
struct Layout {
  const char* name;
  std::array<const char*, kKeypointCount> joints;
};

// Joint names in Keypoint order. Hip centres are the thigh joints' origins in
// every layout; the neck is the joint at the base of the neck.
constexpr Layout kLayouts[] = {
    {"cc_base",
     {"CC_Base_L_Thigh", "CC_Base_R_Thigh", "CC_Base_L_Calf", "CC_Base_R_Calf", "CC_Base_L_Foot",
      "CC_Base_R_Foot", "CC_Base_L_ToeBase", "CC_Base_R_ToeBase", "CC_Base_L_Upperarm",
      "CC_Base_R_Upperarm", "CC_Base_L_Forearm", "CC_Base_R_Forearm", "CC_Base_L_Hand",
      "CC_Base_R_Hand", "CC_Base_NeckTwist01", "CC_Base_Head"}},
    {"second_life",
     {"lThigh", "rThigh", "lShin", "rShin", "lFoot", "rFoot", "", "", "lShldr", "rShldr",
      "lForeArm", "rForeArm", "lHand", "rHand", "neck", "head"}},
    {"cmu",
     {"LeftUpLeg", "RightUpLeg", "LeftLeg", "RightLeg", "LeftFoot", "RightFoot", "LeftToeBase",
      "RightToeBase", "LeftArm", "RightArm", "LeftForeArm", "RightForeArm", "LeftHand", "RightHand",
      "Neck1", "Head"}},
    {"samp",
     {"left_hip", "right_hip", "left_knee", "right_knee", "left_ankle", "right_ankle", "left_foot",
      "right_foot", "left_shoulder", "right_shoulder", "left_elbow", "right_elbow", "left_wrist",
      "right_wrist", "neck", "head"}},
};

const Layout* FindLayout(const bvh::Bvh& bvh) {
  for (const Layout& layout : kLayouts) {
    bool complete = true;
    for (int k = 0; k < kKeypointCount; ++k) {
      const bool optional = k == Index(Keypoint::kLeftBall) || k == Index(Keypoint::kRightBall);
      const std::string_view joint = layout.joints[k];
      if (joint.empty() && optional) continue;
      if (bvh.FindJoint(joint) < 0) {
        complete = false;
        break;
      }
    }
    if (complete) return &layout;
  }
  return nullptr;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  return values[mid];
}

double LegLengthOf(const std::vector<KeypointFrame>& frames) {
  std::vector<double> lengths;
  lengths.reserve(frames.size());
  for (const KeypointFrame& f : frames) {
    double sum = 0;
    for (Side side : {Side::kLeft, Side::kRight}) {
      sum += (f[Index(Knee(side))] - f[Index(Hip(side))]).norm() +
             (f[Index(Ankle(side))] - f[Index(Knee(side))]).norm();
    }
    lengths.push_back(sum / 2);
  }
  return Median(std::move(lengths));
}

// A T-pose: both arms straight out sideways at shoulder height.
bool IsTPose(const KeypointFrame& f) {
  for (Side side : {Side::kLeft, Side::kRight}) {
    const Vec3d shoulder = f[Index(Shoulder(side))];
    const Vec3d wrist = f[Index(Wrist(side))];
    const Vec3d elbow =
        f[Index(side == Side::kLeft ? Keypoint::kLeftElbow : Keypoint::kRightElbow)];
    const double arm = (elbow - shoulder).norm() + (wrist - elbow).norm();
    if (arm <= 0) return false;
    const Vec3d d = wrist - shoulder;
    if (std::abs(d.y()) > 0.15 * arm) return false;
    // Sideways: away from the body's midline, along the shoulder line.
    const Vec3d across = f[Index(Shoulder(side))] -
                         f[Index(Shoulder(side == Side::kLeft ? Side::kRight : Side::kLeft))];
    const Vec3d across_h(across.x(), 0, across.z());
    if (across_h.norm() <= 0) return false;
    if (d.dot(across_h.normalized()) < 0.8 * arm) return false;
  }
  return true;
}

}  // namespace

Keypoint Hip(Side side) { return side == Side::kLeft ? Keypoint::kLeftHip : Keypoint::kRightHip; }
Keypoint Knee(Side side) {
  return side == Side::kLeft ? Keypoint::kLeftKnee : Keypoint::kRightKnee;
}
Keypoint Ankle(Side side) {
  return side == Side::kLeft ? Keypoint::kLeftAnkle : Keypoint::kRightAnkle;
}
Keypoint Ball(Side side) {
  return side == Side::kLeft ? Keypoint::kLeftBall : Keypoint::kRightBall;
}
Keypoint Shoulder(Side side) {
  return side == Side::kLeft ? Keypoint::kLeftShoulder : Keypoint::kRightShoulder;
}
Keypoint Wrist(Side side) {
  return side == Side::kLeft ? Keypoint::kLeftWrist : Keypoint::kRightWrist;
}

Vec3d KeypointTrack::Pelvis(size_t t) const {
  return 0.5 * (frames[t][Index(Keypoint::kLeftHip)] + frames[t][Index(Keypoint::kRightHip)]);
}

double KeypointTrack::LegLength() const { return LegLengthOf(frames); }

absl::StatusOr<std::string> RecogniseLayout(const bvh::Bvh& bvh) {
  if (const Layout* layout = FindLayout(bvh)) return std::string(layout->name);
  std::vector<std::string> names;
  for (const Layout& layout : kLayouts) names.push_back(layout.name);
  return absl::InvalidArgumentError(absl::StrCat(
      "unrecognised skeleton (root joint \"", bvh.joints.empty() ? "" : bvh.joints[0].name,
      "\"): not one of the layouts ", absl::StrJoin(names, ", "),
      " (each needs hips, knees, ankles, shoulders, elbows, wrists, neck and head)"));
}

absl::StatusOr<KeypointTrack> KeypointsFromBvh(const bvh::Bvh& bvh, const BvhReadOptions& options) {
  const Layout* layout = FindLayout(bvh);
  if (layout == nullptr) return RecogniseLayout(bvh).status();
  std::array<int, kKeypointCount> joint;
  for (int k = 0; k < kKeypointCount; ++k) {
    joint[k] = std::string_view(layout->joints[k]).empty() ? -1 : bvh.FindJoint(layout->joints[k]);
  }
  KeypointTrack track;
  track.layout = layout->name;
  track.frame_rate = 1.0 / bvh.frame_time;
  track.has_ball =
      joint[Index(Keypoint::kLeftBall)] >= 0 && joint[Index(Keypoint::kRightBall)] >= 0;
  Vec3d root_shift = Vec3d::Zero();
  if (track.layout == "cc_base") root_shift = bvh.joints[0].offset.cast<double>();
  std::vector<KeypointFrame> raw;
  raw.reserve(bvh.num_frames);
  for (int t = 0; t < bvh.num_frames; ++t) {
    const bvh::BvhGlobalPose pose = bvh::EvaluateFrame(bvh, t);
    KeypointFrame f;
    for (int k = 0; k < kKeypointCount; ++k) {
      int j = joint[k];
      if (j < 0) j = joint[k - 2];  // no ball: the ankle (two entries before)
      f[k] = pose.positions[j].cast<double>() + root_shift;
    }
    raw.push_back(f);
  }
  const double leg_units = LegLengthOf(raw);
  if (!(leg_units > 0)) return absl::InvalidArgumentError("leg length is zero");
  double unit = options.metres_per_unit;
  if (unit <= 0) {
    constexpr double kUnits[] = {1.0, 0.01, 0.0254, 0.056444, 0.001};
    double best = 1e300;
    for (double candidate : kUnits) {
      const double miss = std::abs(std::log(leg_units * candidate / 0.9));
      if (miss < best) {
        best = miss;
        unit = candidate;
      }
    }
  }
  track.metres_per_unit = unit;
  size_t first = 0;
  if (options.drop_t_pose) {
    while (first < raw.size() && IsTPose(raw[first])) ++first;
  }
  track.dropped_frames = static_cast<int>(first);
  if (first == raw.size()) return absl::InvalidArgumentError("no frames (or only a T-pose)");
  track.frames.reserve(raw.size() - first);
  for (size_t t = first; t < raw.size(); ++t) {
    KeypointFrame f = raw[t];
    for (Vec3d& p : f) p *= unit;
    track.frames.push_back(f);
  }
  return track;
}

KeypointTrack KeypointsFromClip(const clip::Clip& clip) {
  using skeleton::Joint;
  constexpr Joint kJoints[kKeypointCount] = {
      Joint::kLeftHip,      Joint::kRightHip,      Joint::kLeftKnee,  Joint::kRightKnee,
      Joint::kLeftAnkle,    Joint::kRightAnkle,    Joint::kLeftFoot,  Joint::kRightFoot,
      Joint::kLeftShoulder, Joint::kRightShoulder, Joint::kLeftElbow, Joint::kRightElbow,
      Joint::kLeftWrist,    Joint::kRightWrist,    Joint::kNeck,      Joint::kHead};
  KeypointTrack track;
  track.layout = "clip";
  track.frame_rate = clip.frame_rate;
  track.frames.reserve(clip.frames.size());
  for (const clip::Frame& frame : clip.frames) {
    KeypointFrame f;
    for (int k = 0; k < kKeypointCount; ++k) {
      f[k] = frame.joints.positions[skeleton::Index(kJoints[k])].cast<double>();
    }
    track.frames.push_back(f);
  }
  return track;
}

absl::StatusOr<KeypointTrack> ReadKeypoints(const std::string& path,
                                            const BvhReadOptions& options) {
  char magic[8] = {};
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot be read"));
    in.read(magic, sizeof(magic));
  }
  if (std::string_view(magic, 8) == "SAMPCLIP") {
    absl::StatusOr<clip::Clip> clip = clip::ReadClipFile(path);
    if (!clip.ok()) {
      return absl::Status(clip.status().code(), absl::StrCat(path, ": ", clip.status().message()));
    }
    if (clip->frames.empty()) return absl::InvalidArgumentError(absl::StrCat(path, ": no frames"));
    return KeypointsFromClip(*clip);
  }
  absl::StatusOr<bvh::Bvh> bvh = bvh::ReadBvhFile(path);
  if (!bvh.ok()) {
    return absl::Status(bvh.status().code(), absl::StrCat(path, ": ", bvh.status().message()));
  }
  absl::StatusOr<KeypointTrack> track = KeypointsFromBvh(*bvh, options);
  if (!track.ok()) {
    return absl::Status(track.status().code(), absl::StrCat(path, ": ", track.status().message()));
  }
  return track;
}

}  // namespace samp::studio::realism
