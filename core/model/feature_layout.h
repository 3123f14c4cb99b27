// The feature layout of method.md: which float of MotionNet's state vector
// X (and its output Y), of the interaction input I and of GoalNet's goal
// means what. One schema object, `FeatureLayout`, with named slices; the
// studio's exporter, the engine, the trainer and the run-time controller all
// index features through it, and datasets and weight files carry its
// identity (LayoutIdentity / LayoutHash) so that data and weights built for
// another layout are refused instead of silently misread.
//
// X = Y layout (647 floats), blocks in this order:
//   pose            22 joints x [position 3, forward 3, up 3, velocity 3]  current root
//   future_pose     22 joints x [position 3]                     root of sample 12 (+1 s)
//   trajectory      13 samples x [position x,z; direction x,z; 5 actions]  current root
//   contacts        5 x [value]: pelvis, right_wrist, left_wrist, right_ankle, left_ankle
//   goal_trajectory 13 samples x [position x,z; direction x,z]    goal frame of sample 6
//   goal            13 samples x [position 3, forward 3, 5 actions]        current root
// I (2048 floats): 8 x 8 x 8 cells x [centre x,y,z relative to the character
// root (MotionNet) or the object centre (GoalNet); occupancy in [0, 1]],
// cell (i, j, k) at 4 * ((i * 8 + j) * 8 + k), as scene::InteractionGrid
// writes it. GoalNet's goal (6 floats): position 3, forward 3, relative to
// the object centre.
//
// Joint order is skeleton::Joint's, action order clip::Action's (idle, walk,
// run, sit, lie_down), contact order clip::ContactPoint's. Vectors are
// right-handed, +Y up, metres, the character facing +Z in its root frame
// (core/geometry); velocities in m/s. What each frame is exactly (root,
// goal frame, future root) is written in core/model/motion_state.h.
//
// Thread safety: constants and pure functions.
#ifndef SAMP_CORE_MODEL_FEATURE_LAYOUT_H_
#define SAMP_CORE_MODEL_FEATURE_LAYOUT_H_

#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace samp::model {

// A named run of features: `elements` groups of `stride` floats each, from
// `offset` on (a group is one joint, one window sample, one contact point or
// one grid cell).
struct Slice {
  std::string_view name;
  int offset = 0;
  int elements = 0;
  int stride = 0;

  constexpr int size() const { return elements * stride; }
  constexpr int end() const { return offset + size(); }
  // Index in the whole vector of float `field` of group `element`.
  // Precondition: 0 <= element < elements, 0 <= field < stride.
  constexpr int At(int element, int field = 0) const { return offset + element * stride + field; }
};

struct FeatureLayout {
  // Bumped whenever the meaning of any float changes, even at equal sizes.
  static constexpr int kVersion = 1;

  // ---- The time window: 13 samples from -1 s to +1 s, 1/6 s apart.
  static constexpr int kFrameRate = 30;  // [Units: Hz] one network step per frame
  static constexpr int kWindowSamples = 13;
  static constexpr int kCurrentSample = 6;    // "now"
  static constexpr int kFutureSample = 12;    // +1 s: the root of the future pose
  static constexpr int kFramesPerSample = 5;  // 1/6 s at 30 fps
  static constexpr float kSampleSeconds = static_cast<float>(kFramesPerSample) / kFrameRate;

  static constexpr int kJoints = 22;
  static constexpr int kActions = 5;
  static constexpr int kContacts = 5;

  // ---- Fields inside one group of each slice (add to Slice::At).
  // pose: per joint
  static constexpr int kPosePosition = 0;  // x, y, z
  static constexpr int kPoseForward = 3;   // the joint rotation's +Z, x, y, z
  static constexpr int kPoseUp = 6;        // the joint rotation's +Y, x, y, z
  static constexpr int kPoseVelocity = 9;  // x, y, z (m/s)
  // future_pose: per joint, position x, y, z at field 0.
  // trajectory: per sample
  static constexpr int kTrajectoryPosition = 0;   // x, z
  static constexpr int kTrajectoryDirection = 2;  // x, z
  static constexpr int kTrajectoryActions = 4;    // 5 weights
  // goal_trajectory: per sample, position x, z at 0, direction x, z at 2.
  static constexpr int kGoalTrajectoryPosition = 0;
  static constexpr int kGoalTrajectoryDirection = 2;
  // goal: per sample
  static constexpr int kGoalPosition = 0;  // x, y, z
  static constexpr int kGoalForward = 3;   // x, y, z
  static constexpr int kGoalActions = 6;   // 5 values

  // ---- X and Y (MotionNet's state and output), in this order.
  static constexpr Slice kPose{"pose", 0, kJoints, 12};
  static constexpr Slice kFuturePose{"future_pose", kPose.end(), kJoints, 3};
  static constexpr Slice kTrajectory{"trajectory", kFuturePose.end(), kWindowSamples, 9};
  static constexpr Slice kContactBlock{"contacts", kTrajectory.end(), kContacts, 1};
  static constexpr Slice kGoalTrajectory{"goal_trajectory", kContactBlock.end(), kWindowSamples, 4};
  static constexpr Slice kGoal{"goal", kGoalTrajectory.end(), kWindowSamples, 11};
  static constexpr int kMotionSize = kGoal.end();  // 647
  static constexpr std::array<Slice, 6> kMotionSlices = {
      kPose, kFuturePose, kTrajectory, kContactBlock, kGoalTrajectory, kGoal};

  // ---- I: the interaction grid.
  static constexpr int kGridCellsPerAxis = 8;
  static constexpr int kGridCells = kGridCellsPerAxis * kGridCellsPerAxis * kGridCellsPerAxis;
  static constexpr int kCellCentre = 0;     // x, y, z (m)
  static constexpr int kCellOccupancy = 3;  // in [0, 1]
  static constexpr Slice kInteraction{"interaction", 0, kGridCells, 4};
  static constexpr int kInteractionSize = kInteraction.size();  // 2048
  // Group index of cell (i, j, k): i along the box's x axis (slowest), k
  // along z (fastest). Precondition: each in [0, 8).
  static constexpr int GridCell(int i, int j, int k) {
    return (i * kGridCellsPerAxis + j) * kGridCellsPerAxis + k;
  }

  // ---- GoalNet's goal, relative to the object centre.
  static constexpr Slice kGoalNetGoal{"goalnet_goal", 0, 1, 6};
  static constexpr int kGoalNetPosition = 0;                    // x, y, z (m)
  static constexpr int kGoalNetForward = 3;                     // x, y, z (unit)
  static constexpr int kGoalNetGoalSize = kGoalNetGoal.size();  // 6
};

static_assert(FeatureLayout::kMotionSize == 647, "method.md: X and Y have 647 floats");
static_assert(FeatureLayout::kInteractionSize == 2048, "method.md: I has 8 x 8 x 8 x 4 floats");
static_assert(FeatureLayout::kFramesPerSample * FeatureLayout::kCurrentSample ==
                  FeatureLayout::kFrameRate,
              "the window spans -1 s .. +1 s");

// The layout's identity: one line naming the version, the window, every
// slice with its group count, stride, field names and sizes, the joint,
// action and contact orders. Any change to what a float means changes it.
// Stable across builds and platforms (tests pin it).
const std::string& LayoutIdentity();
// 64-bit FNV-1a of LayoutIdentity(): what binary files store.
uint64_t LayoutHash();

// OK when `identity` equals LayoutIdentity(); otherwise FailedPrecondition
// naming `what` (e.g. "motionnet.safetensors") and both versions' heads.
absl::Status CheckLayoutIdentity(std::string_view identity, std::string_view what);
// The same for a stored hash.
absl::Status CheckLayoutHash(uint64_t hash, std::string_view what);

// The slice of X/Y called `name` ("pose", ..., "goal"). Errors:
// InvalidArgument naming the unknown name.
absl::StatusOr<Slice> FindMotionSlice(std::string_view name);

// Human-readable name of float `index` of X/Y, e.g. "pose[left_wrist].velocity.y",
// "trajectory[6].actions.walk", "contacts[pelvis]"; for reports and
// normalisation dumps. Out of range: "x[<index>]?".
std::string MotionFeatureName(int index);
// The same for I: "interaction[i,j,k].centre.x" / ".occupancy".
std::string InteractionFeatureName(int index);

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_FEATURE_LAYOUT_H_
