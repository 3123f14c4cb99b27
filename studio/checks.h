// The studio's quality checks over recorded clips (issue 3): foot skating,
// bone length error, feet below the floor, joint-limit violations, pelvis
// jerk and the diversity (APD) of a group of clips of the same command.
//
// Frames and units: the clip's world frame (right-handed, +Y up, metres),
// velocities from consecutive frames times the clip's frame rate. The clip
// format has no floor field, so the floor is the plane y = floor_height of
// CheckOptions (0 by default, where the studio records).
//
// Soles: the foot joint is the ball of the foot and sits foot_height above
// the floor at rest, the ankle ankle_height (skeleton.h); a joint's "sole
// height" is its y minus that rest height minus floor_height, so a flat
// planted foot has sole height 0 at both joints.
//
// Thread safety: pure functions over const inputs.
#ifndef SAMP_STUDIO_CHECKS_H_
#define SAMP_STUDIO_CHECKS_H_

#include <array>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio {

struct CheckOptions {
  float floor_height = 0.0f;            // [Units: m] world y of the floor
  float skate_max_sole_height = 0.05f;  // [Units: m] a foot this close to the floor is "down"
  float skate_min_speed = 0.5f;         // [Units: m/s] horizontal speed of a skating foot
  float below_floor_tolerance = 0.01f;  // [Units: m] depth that still counts as on the floor
  float limit_tolerance_deg = 0.5f;     // [Units: deg] LimitViolation that still counts as inside
  float goal_distance_m = 0.05f;        // [Units: m] pelvis to goal, "reached"
  float goal_angle_deg = 5.0f;          // [Units: deg] facing vs goal forward, "reached"
};

// The targets of issue 3.
inline constexpr double kMaxSkatingShare = 0.03;     // foot skating: under 3 % of frames
inline constexpr double kMaxBoneLengthError = 1e-3;  // [Units: m] under 1 mm

// Foot skating. Frame t >= 1 skates when, for the left or the right foot
// joint (the ball of the foot, not the ankle), its sole height at frame t is
// below skate_max_sole_height and its horizontal (x, z) speed
// |p_t - p_{t-1}| * frame_rate exceeds skate_min_speed. Frame 0 has no
// velocity and is not counted.
struct FootSkating {
  int64_t skating_frames = 0;
  int64_t frames_with_velocity = 0;  // frames - 1 (0 for clips of < 2 frames)
  // skating_frames / frames_with_velocity; 0 when there are none.
  double Share() const;
  bool Passes() const { return Share() < kMaxSkatingShare; }
};
FootSkating MeasureFootSkating(const clip::Clip& clip, const skeleton::Skeleton& skeleton,
                               const CheckOptions& options);

// Bone length error: the largest |distance(joint, parent) - BoneLength(joint)|
// over all frames and bones (skeleton::MaxBoneLengthError), metres.
struct BoneLengthError {
  double max_error_m = 0.0;
  int64_t worst_frame = -1;  // -1 for an empty clip
  bool Passes() const { return max_error_m < kMaxBoneLengthError; }
};
BoneLengthError MeasureBoneLengthError(const clip::Clip& clip, const skeleton::Skeleton& skeleton);

// Feet below the floor. A frame's depth is how far its lowest sole point
// (the minimum sole height of the left/right ankle and foot joints) lies
// below the floor, 0 when none does; a frame counts when its depth exceeds
// below_floor_tolerance. Target: no frame counts.
struct FeetBelowFloor {
  int64_t frames_beyond_tolerance = 0;
  double deepest_m = 0.0;      // the largest depth of any frame, >= 0
  int64_t deepest_frame = -1;  // where it is (of one clip; -1 when no foot is below)
  bool Passes() const { return frames_beyond_tolerance == 0; }
};
FeetBelowFloor MeasureFeetBelowFloor(const clip::Clip& clip, const skeleton::Skeleton& skeleton,
                                     const CheckOptions& options);

// Joint-limit violations: over frames x joints, skeleton::LimitViolation of
// each joint's local rotation (skeleton::ToLocal of the frame's global
// rotations); a pair counts when it exceeds limit_tolerance_deg. The pelvis
// is unlimited. Target: none counts.
struct JointLimitViolations {
  int64_t violations = 0;  // frame x joint pairs beyond the tolerance
  double worst_deg = 0.0;  // the largest violation of any pair
  int64_t worst_frame = -1;
  skeleton::Joint worst_joint = skeleton::Joint::kPelvis;
  bool Passes() const { return violations == 0; }
};
JointLimitViolations MeasureJointLimitViolations(const clip::Clip& clip,
                                                 const CheckOptions& options);

// Pelvis jerk: the third finite difference of the pelvis position,
// |p_{t+3} - 3 p_{t+2} + 3 p_{t+1} - p_t| * frame_rate^3, m/s^3, for every
// t with t + 3 < frames (exact for a cubic path). Reported, no target.
struct PelvisJerk {
  int64_t samples = 0;  // frames - 3 (0 for clips of < 4 frames)
  double mean = 0.0;    // [Units: m/s^3] 0 when samples == 0
  double max = 0.0;     // [Units: m/s^3]
};
PelvisJerk MeasurePelvisJerk(const clip::Clip& clip);

// Goal reached (issue 4): an interaction is a maximal run of frames with
// pelvis contact 1, the same goal, and a sit or lie_down weight of 1 where
// the goal asks for that action (sitting on a bed's edge on the way to
// lying is not one). A frame is on the goal when the pelvis lies within
// goal_distance_m of the goal position and faces within goal_angle_deg of
// its forward: sitting, the root's forward; lying, the horizontal direction
// from the pelvis to the head. The interaction reaches its goal when it
// holds on it for 0.5 s (or all of a shorter run). Target: all do.
struct GoalReached {
  int64_t interactions = 0;
  int64_t reached = 0;
  // Over interactions, the largest closest approach (and the angle there).
  double worst_distance_m = 0.0;
  double worst_angle_deg = 0.0;
  bool Passes() const { return reached == interactions; }
};
GoalReached MeasureGoalReached(const clip::Clip& clip, const CheckOptions& options);

// Everything above for one clip.
struct ClipReport {
  int64_t frames = 0;
  FootSkating skating;
  BoneLengthError bones;
  FeetBelowFloor below_floor;
  JointLimitViolations limits;
  PelvisJerk jerk;
  GoalReached goals;
  bool Passes() const {
    return skating.Passes() && bones.Passes() && below_floor.Passes() && limits.Passes() &&
           goals.Passes();
  }
};
// Errors: InvalidArgument from skeleton::Skeleton::Create of the clip's
// proportions, or for a frame rate that is not in (0, kMaxFrameRate].
absl::StatusOr<ClipReport> CheckClip(const clip::Clip& clip, const CheckOptions& options = {});
// A set of clips as one: counts pooled, the jerk mean weighted by samples,
// maxima over all. worst_frame fields are -1: frame numbers of different
// clips do not combine.
ClipReport CombineReports(const std::vector<ClipReport>& reports);

// ---------------------------------------------------------------------------
// Diversity

// The pose block of MotionNet's X (method.md) at frame t: per joint, in
// joint order, position (3), forward axis (3), up axis (3) and velocity (3),
// all expressed in the frame's root (skeleton::RootFrame of the frame's
// joints at floor_height). The velocity is (p_t - p_{t-1}) * frame_rate, at
// frame 0 (p_1 - p_0) * frame_rate (0 for a one-frame clip).
inline constexpr int kPoseFeatureSize = skeleton::kJointCount * 12;
using PoseFeatures = std::array<float, kPoseFeatureSize>;
// Precondition: 0 <= t < clip.frames.size().
PoseFeatures LocalPoseFeatures(const clip::Clip& clip, size_t t, float floor_height);

// The paper's APD (SAMP Eq. 6) over N clips of one command with different
// seeds, averaged per frame:
//   APD = 1/T sum_t 1/(N(N-1)) sum_{i != j} || x_i(t) - x_j(t) ||_2
// with x_i(t) = LocalPoseFeatures(clip i, t) (264 floats, unnormalised:
// metres, unit axes, m/s) and T the frame count of the shortest clip. The
// per-frame average keeps the figure independent of clip length; the
// paper's captured walking scores 5.95 and running 7.74, its model 5.63 and
// 5.75 (method.md), over 10 runs from the same start.
struct Diversity {
  int64_t clips = 0;
  int64_t common_frames = 0;
  double apd = 0.0;
};
// Errors: InvalidArgument when fewer than 2 clips are given, a clip is empty
// or null, or frame rates differ (features would not be comparable).
absl::StatusOr<Diversity> MeasureDiversity(const std::vector<const clip::Clip*>& clips,
                                           const CheckOptions& options = {});

}  // namespace samp::studio

#endif  // SAMP_STUDIO_CHECKS_H_
