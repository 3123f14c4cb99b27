// Common keypoints of any skeleton (issue 17): the joints that gait and
// posture statistics need, read from BVH files of several layouts (iClone
// `CC_Base`, the Second Life skeleton, CMU's cgspeed names, our own export)
// and from studio clips, so that one measure compares real capture, the
// studio's motion and the service's output.
//
// Frames: metres, +Y up, the recording's own horizontal axes (no facing is
// assumed; gait.h finds the direction of travel). Thread safety: value types
// and pure functions.
#ifndef SAMP_STUDIO_REALISM_KEYPOINTS_H_
#define SAMP_STUDIO_REALISM_KEYPOINTS_H_

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/bvh/bvh.h"
#include "core/clip/clip.h"

namespace samp::studio::realism {

using Vec3d = Eigen::Vector3d;

enum class Keypoint : int {
  kLeftHip = 0,  // hip centres (the femoral heads)
  kRightHip,
  kLeftKnee,
  kRightKnee,
  kLeftAnkle,
  kRightAnkle,
  kLeftBall,  // ball of the foot; absent on layouts without one
  kRightBall,
  kLeftShoulder,
  kRightShoulder,
  kLeftElbow,
  kRightElbow,
  kLeftWrist,
  kRightWrist,
  kNeck,
  kHead,
};
inline constexpr int kKeypointCount = 16;
constexpr int Index(Keypoint k) { return static_cast<int>(k); }

using KeypointFrame = std::array<Vec3d, kKeypointCount>;

enum class Side : int { kLeft = 0, kRight = 1 };
// The side's hip, knee, ankle, ball, shoulder and wrist.
Keypoint Hip(Side side);
Keypoint Knee(Side side);
Keypoint Ankle(Side side);
Keypoint Ball(Side side);
Keypoint Shoulder(Side side);
Keypoint Wrist(Side side);

// Keypoints over time, in metres.
struct KeypointTrack {
  std::string layout;          // "cc_base", "second_life", "cmu", "samp" or "clip"
  double frame_rate = 30;      // [Units: Hz]
  double metres_per_unit = 1;  // the source's length unit
  bool has_ball = true;        // false: kLeftBall/kRightBall hold the ankles
  int dropped_frames = 0;      // leading T-pose frames left out
  std::vector<KeypointFrame> frames;

  // Midpoint of the hip centres at frame t.
  Vec3d Pelvis(size_t t) const;
  // Leg length L: the median over frames of hip-knee plus knee-ankle,
  // averaged over both legs (metres).
  double LegLength() const;
};

// How a BVH's joints are read. metres_per_unit <= 0 picks the unit from the
// leg length (see KeypointsFromBvh).
struct BvhReadOptions {
  double metres_per_unit = 0;
  bool drop_t_pose = true;
};

// The layout of `bvh` recognised from its joint names: "cc_base" (iClone's
// CC_Base_L_Thigh ...), "second_life" (lThigh, lShin, lFoot ...), "cmu"
// (cgspeed: LeftUpLeg, LeftLeg, LeftFoot ...) or "samp" (our export:
// left_hip, left_knee ...). Errors: InvalidArgument listing the layouts when
// none has all of its hip, knee, ankle, shoulder, elbow, wrist, neck and head
// joints in the file.
absl::StatusOr<std::string> RecogniseLayout(const bvh::Bvh& bvh);

// The keypoints of every frame of `bvh` (bvh::EvaluateFrame).
// - Units: unless options give them, the candidate unit (metre, centimetre,
//   inch, CMU's cgspeed unit of 0.056444 m, millimetre) that makes the leg
//   length nearest 0.9 m, a human leg (0.55-1.25 m in every candidate's
//   range but the neighbouring cgspeed and inch ones, which share ~22 units).
// - cc_base: the root's position channels are relative to its OFFSET (the
//   exporter's convention, unlike Blender's), so the OFFSET is added back.
// - Leading frames in a T-pose (both wrists level with their shoulders and
//   beyond 80 % of the arm's length sideways), which exporters prepend, are
//   dropped when drop_t_pose is set, so that speeds do not jump there.
// Errors: those of RecogniseLayout; InvalidArgument for a file with no
// frames left or a leg length of zero.
absl::StatusOr<KeypointTrack> KeypointsFromBvh(const bvh::Bvh& bvh,
                                               const BvhReadOptions& options = {});

// The keypoints of a studio clip (metres already; the foot joint is the ball).
KeypointTrack KeypointsFromClip(const clip::Clip& clip);

// Reads a file: a clip (recognised by its "SAMPCLIP" magic) or a BVH.
// Errors: NotFound / InvalidArgument from the readers, prefixed by the path.
absl::StatusOr<KeypointTrack> ReadKeypoints(const std::string& path,
                                            const BvhReadOptions& options = {});

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_KEYPOINTS_H_
