// The world-space state MotionNet's X describes at one frame, and the one
// implementation of turning it into features and back that the studio's
// exporter, the trainer (scheduled sampling) and the run-time controller
// share (method.md; the authors' separate re-expression code had a
// handedness bug, so there is exactly one here, tested).
//
// Frames (right-handed, +Y up, metres, the character faces +Z; never
// Unity's):
// - reference root: the root X is expressed in. X_t = EncodeState(state_t,
//   root_t); Y_t = EncodeState(state_{t+1}, root_t): everything of the next
//   frame still relative to the current root, so Y's trajectory sample 6 is
//   the new root. A root is skeleton::RootFrame's kind of frame: on the
//   floor, rotated about +Y only, +Z its forward.
// - future root: the root of trajectory sample 12 (+1 s); the future_pose
//   block is expressed in it.
// - goal frame: GoalFrame(goals[6]): at the current goal's position, turned
//   about +Y to its forward; the goal_trajectory block is expressed in it.
// Only x, z of trajectory positions are features: trajectory roots are
// decoded at the reference root's height (the floor is taken as level over
// the 2 s window).
//
// Thread safety: value types and pure functions. The Encode/Decode family
// does not allocate; spans of the wrong size are programming errors and
// abort the process (like scene::InteractionGrid::Query).
#ifndef SAMP_CORE_MODEL_MOTION_STATE_H_
#define SAMP_CORE_MODEL_MOTION_STATE_H_

#include <array>
#include <cstddef>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/model/feature_layout.h"
#include "core/skeleton/skeleton.h"

namespace samp::model {

using geometry::Rigid;
using geometry::Vec3;

// One sample of the root trajectory.
struct TrajectorySample {
  Vec3 position = Vec3::Zero();                   // world, m: the root (pelvis on the floor)
  Vec3 direction = Vec3::UnitZ();                 // world, horizontal unit: the root's forward
  clip::ActionWeights actions = {1, 0, 0, 0, 0};  // soft labels at that time
};

using Trajectory = std::array<TrajectorySample, FeatureLayout::kWindowSamples>;
// The goal at each window sample (clip::Goal: position and unit forward in
// the world, 5 action values).
using GoalSeries = std::array<clip::Goal, FeatureLayout::kWindowSamples>;

// What X says about one frame, in world coordinates. Window sample k is at
// time (k - 6) / 6 s relative to now.
struct MotionState {
  skeleton::GlobalPose pose;                       // now: world positions (m) and rotations
  skeleton::JointPositions velocities;             // now: world, m/s
  skeleton::JointPositions future_positions;       // world, m: the joints at sample 12 (+1 s)
  Trajectory trajectory;                           // [6] is the current root
  clip::ContactLabels contacts = {0, 0, 0, 0, 0};  // now, in [0, 1]
  GoalSeries goals;
};

using MotionFeatures = std::array<float, FeatureLayout::kMotionSize>;

// The root frame of a trajectory sample: at `position`, +Z along `direction`
// made horizontal and unit, +Y up, +X = up x forward (RootFrame's
// construction, so the sample of a clip root gives that root back). A
// direction without horizontal extent (shorter than 1e-6) gives +Z.
Rigid TrajectoryFrame(const TrajectorySample& sample);

// The goal frame: at `goal.position`, rotated about +Y so that +Z is
// goal.forward projected to the floor. When that projection is shorter than
// 1e-3 (a goal facing straight up or down) the heading of `fallback` (the
// reference root) is used, so the frame is always defined.
Rigid GoalFrame(const clip::Goal& goal, const Rigid& fallback);

// X (or Y) of `state` relative to `reference_root` (see the frames above).
// Joint rotations become their forward (+Z) and up (+Y) axes
// (skeleton::AxesFromRotation). `out.size()` must be 647.
void EncodeState(const MotionState& state, const Rigid& reference_root, absl::Span<float> out);
MotionFeatures EncodeState(const MotionState& state, const Rigid& reference_root);

// Inverse of EncodeState: the world state a feature vector describes, given
// the root it is expressed in. Rotations come from the forward/up axes by
// skeleton::RotationFromAxes (so network outputs that are not orthonormal
// give the nearest sensible rotation); trajectory directions and goal
// forwards are normalised (a zero vector gives the reference root's
// forward); trajectory roots lie at the reference root's height; labels are
// returned as they are (not clamped). The goal_trajectory block is not part
// of the state (it follows from trajectory and goals): see
// DecodeGoalTrajectory. `features.size()` must be 647.
MotionState DecodeState(absl::Span<const float> features, const Rigid& reference_root);

// The goal_trajectory block decoded into world roots, given the goal frame it
// is expressed in (at run time GoalFrame of the character's current goal);
// each sample's actions are those of the trajectory block. What the runtime
// blends in near the goal (method.md run-time step 4).
Trajectory DecodeGoalTrajectory(absl::Span<const float> features, const Rigid& goal_frame);

// The root of trajectory sample `sample` (in [0, 13)) relative to the
// reference root the features are expressed in. For Y, sample 6 is the next
// frame's root relative to the current one.
Rigid TrajectoryRoot(absl::Span<const float> features, int sample);

// The same features re-expressed relative to `to` instead of `from` (both
// world roots): EncodeState(DecodeState(in, from), to). The goal_trajectory
// block is rebuilt from the trajectory and goal blocks. `in` and `out` may
// be the same span.
void ChangeReferenceRoot(absl::Span<const float> in, const Rigid& from, const Rigid& to,
                         absl::Span<float> out);

// Scheduled sampling (method.md): the next network input X_{t+1} built from
// a prediction Y_t, with the goal block reset to ground truth. Both vectors
// are relative to the same current root. Everything but the goal comes from
// `y_predicted`; the goal series comes from `y_ground_truth` (the dataset's
// Y_t, whose goal block is the true goal of frame t+1); the output is
// expressed in the predicted new root (y_predicted's trajectory sample 6) and
// its goal_trajectory block in the true goal's frame. With y_predicted =
// y_ground_truth this equals X_{t+1} built from the clip. The interaction
// input of frame t+1 must be moved to the same root: ReexpressInteraction(
// I_{t+1}, TrajectoryRoot(y_ground_truth, 6), TrajectoryRoot(y_predicted, 6)).
// `x_next` may be the same span as either input.
void ReexpressPrediction(absl::Span<const float> y_predicted,
                         absl::Span<const float> y_ground_truth, absl::Span<float> x_next);

// The interaction features I (2048) with every cell centre moved from frame
// `from` to frame `to` (both mapping local to a common parent frame);
// occupancies unchanged. `in` and `out` may be the same span.
void ReexpressInteraction(absl::Span<const float> in, const Rigid& from, const Rigid& to,
                          absl::Span<float> out);

// I when no object is targeted: a grid of zero size at the root (every
// centre 0, occupancy 0), method.md. `out.size()` must be 2048.
void FillEmptyInteraction(absl::Span<float> out);

// The state of frame `frame` of a recorded clip. Window sample k reads frame
// frame + (k - 6) * s with s = frame_rate / 6, clamped to the clip (the
// past of the first frame repeats it, the future of the last frame too):
// trajectory sample k is that frame's root (its position and forward) and
// action weights, goals[k] its goal label; the future pose is the joints of
// the frame at sample 12. Velocities are backward differences times the
// frame rate, (p[f] - p[f-1]) * rate; the first frame uses the forward
// difference, a one-frame clip zero. Errors: OutOfRange when `frame` is not
// a frame of the clip; InvalidArgument when frame_rate / 6 is not a whole
// number of frames (the window is defined in seconds).
absl::StatusOr<MotionState> StateFromClip(const clip::Clip& clip, size_t frame);

// One MotionNet training pair from a clip: X = EncodeState(state_t, root_t),
// Y = EncodeState(state_{t+1}, root_t), with root_t the clip's root of frame
// t. Errors: those of StateFromClip; OutOfRange when t + 1 is not a frame;
// InvalidArgument when x or y is not 647 floats.
absl::Status EncodeTrainingPair(const clip::Clip& clip, size_t t, absl::Span<float> x,
                                absl::Span<float> y);

// GoalNet's goal (6 floats): position and forward relative to
// `object_frame` (the object's centre and axes, as
// scene::InteractionGrid::box_to_world), written into `out` (size 6).
void EncodeGoalNetGoal(const Vec3& position, const Vec3& forward, const Rigid& object_frame,
                       absl::Span<float> out);
struct GoalPose {
  Vec3 position = Vec3::Zero();  // world, m
  Vec3 forward = Vec3::UnitZ();  // world, unit (a zero vector gives the object's +Z)
};
GoalPose DecodeGoalNetGoal(absl::Span<const float> goal, const Rigid& object_frame);

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_MOTION_STATE_H_
