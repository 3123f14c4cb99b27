// The 22-joint body of method.md: joint order and names, the project's own
// rest pose with parameterised proportions, forward kinematics, the
// forward/up axis pair MotionNet uses, the root of a frame, analytic two-bone
// IK and joint limits.
//
// Frames: right-handed, +Y up, metres (core/geometry). In the rest pose the
// character stands at the origin facing +Z, so its LEFT is +X; every joint's
// rest rotation is the identity, so a joint's local axes in the rest pose are
// the world axes (x = character left, y = up, z = forward).
//
// Thread safety: everything here is a value type or a pure function; a const
// Skeleton may be shared between threads. Nothing allocates except
// Skeleton::Create and ParseJointName's error path.
#ifndef SAMP_CORE_SKELETON_SKELETON_H_
#define SAMP_CORE_SKELETON_SKELETON_H_

#include <array>
#include <string_view>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"

namespace samp::skeleton {

using geometry::Quat;
using geometry::Rigid;
using geometry::Vec3;

// ---------------------------------------------------------------------------
// Joints

// The 22 joints in method.md's order; the enum value is the joint index used
// in every array below and in MotionNet's feature vectors.
enum class Joint : int {
  kPelvis = 0,
  kLeftHip = 1,
  kLeftKnee = 2,
  kLeftAnkle = 3,
  kLeftFoot = 4,
  kRightHip = 5,
  kRightKnee = 6,
  kRightAnkle = 7,
  kRightFoot = 8,
  kSpine1 = 9,
  kSpine2 = 10,
  kSpine3 = 11,
  kLeftCollar = 12,
  kLeftShoulder = 13,
  kLeftElbow = 14,
  kLeftWrist = 15,
  kNeck = 16,
  kHead = 17,
  kRightCollar = 18,
  kRightShoulder = 19,
  kRightElbow = 20,
  kRightWrist = 21,
};
inline constexpr int kJointCount = 22;

constexpr int Index(Joint joint) { return static_cast<int>(joint); }
// Precondition: 0 <= index < kJointCount.
constexpr Joint JointAt(int index) { return static_cast<Joint>(index); }

// All joints in index order (parents come before their children).
const std::array<Joint, kJointCount>& AllJoints();

// Lower-case snake_case names of method.md: "pelvis", "left_hip", ...
std::string_view JointName(Joint joint);
// Inverse of JointName (exact match). Errors: InvalidArgument naming the
// input, e.g. `joint name: unknown "left_toe"`.
absl::StatusOr<Joint> ParseJointName(std::string_view name);

// Index of the parent joint, -1 for the pelvis (its parent is the world).
int Parent(Joint joint);

enum class Side { kCentre, kLeft, kRight };
Side SideOf(Joint joint);
// The same joint on the other side (left_knee <-> right_knee); centre joints
// map to themselves.
Joint Mirror(Joint joint);

// ---------------------------------------------------------------------------
// Proportions and the rest skeleton

// Body proportions. Bone lengths are method.md's adult lengths scaled by
// height / 1.75 and then by the ratio of their body part.
struct Proportions {
  float height = 1.75f;  // [Units: m] [Limit: 1.55 .. 1.95] standing height
  // [Limit: 0.85 .. 1.15] each; 1 = method.md's proportions.
  float leg_ratio = 1.0f;             // thigh and shin
  float arm_ratio = 1.0f;             // upper arm and forearm
  float torso_ratio = 1.0f;           // spine segments, chest-to-collar, neck
  float shoulder_width_ratio = 1.0f;  // collar bone (collar -> shoulder)
  float hip_width_ratio = 1.0f;       // pelvis -> hip offset
};

inline constexpr float kMinHeight = 1.55f;
inline constexpr float kMaxHeight = 1.95f;
inline constexpr float kMinRatio = 0.85f;
inline constexpr float kMaxRatio = 1.15f;

// Errors: InvalidArgument naming the field, e.g.
// "proportions.leg_ratio: must be in [0.85, 1.15], got 1.4" (also for NaN).
absl::Status ValidateProportions(const Proportions& proportions);

// The rest skeleton: a T-pose standing on the floor (y = 0) at the origin,
// facing +Z, arms horizontal along +-X, palms down, feet flat (the foot joint
// is the ball of the foot, ankle and foot joints above the floor by
// ankle_height and foot_height). At 1.75 m with unit ratios the pelvis is at
// about 0.95 m. Each limb chain (hip-knee-ankle, shoulder-elbow-wrist) is
// straight in the rest pose, which the two-bone IK relies on.
class Skeleton {
 public:
  // Errors: those of ValidateProportions.
  static absl::StatusOr<Skeleton> Create(const Proportions& proportions = {});

  const Proportions& proportions() const { return proportions_; }
  // Offset of `joint` from its parent in the parent's frame (metres); the
  // pelvis's is its rest position in the world.
  const Vec3& RestOffset(Joint joint) const { return offsets_[Index(joint)]; }
  // Distance to the parent (0 for the pelvis) in metres.
  float BoneLength(Joint joint) const { return lengths_[Index(joint)]; }
  // World position of every joint in the rest pose.
  const Vec3& RestPosition(Joint joint) const { return rest_positions_[Index(joint)]; }
  // Heights above the floor of the ankle and foot (ball) joints at rest.
  float ankle_height() const { return ankle_height_; }
  float foot_height() const { return foot_height_; }

 private:
  Skeleton() = default;

  Proportions proportions_;
  std::array<Vec3, kJointCount> offsets_;
  std::array<float, kJointCount> lengths_;
  std::array<Vec3, kJointCount> rest_positions_;
  float ankle_height_ = 0.0f;
  float foot_height_ = 0.0f;
};

// ---------------------------------------------------------------------------
// Poses and kinematics

using JointRotations = std::array<Quat, kJointCount>;
using JointPositions = std::array<Vec3, kJointCount>;

// A pose in joint space: the pelvis's world position and every joint's
// rotation relative to its parent (the pelvis's is relative to the world).
// The identity everywhere is the rest pose. Rotations are unit quaternions.
struct Pose {
  Vec3 root_position = Vec3::Zero();  // pelvis, world, metres
  JointRotations local_rotations;

  // The rest pose of `skeleton` (identity rotations, pelvis at rest).
  static Pose Rest(const Skeleton& skeleton);
};

// A pose in world space: every joint's position (metres) and rotation.
struct GlobalPose {
  JointPositions positions;
  JointRotations rotations;
};

// World transforms of all joints, parents first:
//   rotation[j] = rotation[parent] * local[j]
//   position[j] = position[parent] + rotation[parent] * RestOffset(j).
// Bone lengths are exactly the skeleton's (up to float rounding).
GlobalPose ForwardKinematics(const Skeleton& skeleton, const Pose& pose);
// The same into caller storage (for hot loops).
void ForwardKinematics(const Skeleton& skeleton, const Pose& pose, GlobalPose* out);

// Inverse of ForwardKinematics for the rotations: local[j] =
// rotation[parent]^-1 * rotation[j]. Needs no skeleton because the topology
// is fixed; positions other than the pelvis are not used (a global pose with
// wrong bone lengths maps to the pose with the skeleton's lengths).
Pose ToLocal(const JointRotations& global_rotations, const Vec3& pelvis_position);
Pose ToLocal(const GlobalPose& global);

// Largest |distance(joint, parent) - BoneLength(joint)| over all joints,
// metres; the bone-length check of the studio.
float MaxBoneLengthError(const Skeleton& skeleton, const JointPositions& positions);

// Re-imposes the skeleton's bone lengths on predicted joint positions
// (method.md's run-time step 3), parents first: each joint moves along the
// direction it had from its parent in the input to exactly BoneLength from
// its (already corrected) parent; the pelvis stays. A zero-length input bone
// takes the rest direction. Allocation-free.
void ImposeBoneLengths(const Skeleton& skeleton, JointPositions* positions);

// Global rotations whose forward kinematics (from targets[0]) reproduces
// `targets` as closely as the rigid skeleton allows, staying as close to
// `guess` as that permits: a pose whose rotations and positions agree, from
// world joint positions (metres; bone lengths should already be the
// skeleton's, e.g. after ImposeBoneLengths) and global rotations that came
// from elsewhere (MotionNet's axes). Parents first, each joint's FK position
// is the one its parent's fitted rotation gives, and its children are aimed
// from there at their targets, so a residual never grows down a chain:
// - one child (most joints): the guess turned by the smallest swing that
//   points the child's rest offset at the child's target; the guess's twist
//   about that bone is kept exactly. FK then reaches every joint of a chain
//   whose targets have the skeleton's bone lengths (up to float rounding).
// - several children (pelvis: hips and spine1; spine3: collars and neck):
//   the rotation minimising the sum of squared distances between the rotated
//   rest offsets and the children's targets (Kabsch), the guess's own axes
//   added with a small weight so that (nearly) collinear or degenerate
//   children take the guess's twist. This is inexact when the targets' angles
//   between the children differ from the rest skeleton's (bone lengths do not
//   fix those): that residual moves the child joints, and no descendant is
//   further from its target than the child joint it hangs from.
// - no child (head, wrists, feet): the guess.
// Degenerate input never produces NaN: a zero rest offset or a child target
// on its parent's position keeps the guess for that bone; non-finite targets
// are treated as on the parent; non-unit guesses are normalised.
// Allocation-free.
JointRotations FitRotationsToPositions(const Skeleton& skeleton, const JointPositions& targets,
                                       const JointRotations& guess);

// ---------------------------------------------------------------------------
// Rotation conversions

Eigen::Matrix3f ToMatrix(const Quat& rotation);
// The rotation of a 3x3 matrix, re-orthonormalised first (its columns are the
// rotated x, y, z axes); see RotationFromAxes for degenerate input.
Quat FromMatrix(const Eigen::Matrix3f& matrix);

// MotionNet's per-joint rotation features: the rotated +Z (forward) and +Y
// (up) axes.
struct AxisPair {
  Vec3 forward = Vec3::UnitZ();
  Vec3 up = Vec3::UnitY();
};
AxisPair AxesFromRotation(const Quat& rotation);

// The rotation whose +Z is `forward` and whose +Y is the part of `up`
// orthogonal to it (Gram-Schmidt: forward is kept, up is corrected), so
// network outputs that are neither unit nor orthogonal give the nearest
// sensible rotation. Degenerate input never produces NaN:
// - forward shorter than 1e-6 or not finite: forward = +Z;
// - up not finite or (nearly) parallel to forward (its orthogonal part is
//   shorter than 1e-6 of its length, or up is shorter than 1e-6): up = world
//   +Y made orthogonal to forward, or world +Z when forward is vertical.
Quat RotationFromAxes(const Vec3& forward, const Vec3& up);

// ---------------------------------------------------------------------------
// The root of a frame (method.md)

// The pelvis projected to the floor (y = floor_height), rotated about +Y only:
// its +Z (forward) is horizontal and perpendicular to the average of
// (right_hip - left_hip) and (right_shoulder - left_shoulder) projected to the
// floor, on the side the character faces (up x (right - left), so the rest
// pose gives +Z). When that average is (nearly) vertical or zero (shorter
// than 1e-6 m horizontally), the pelvis's own forward projected to the floor
// is used, and +Z when that is vertical too.
Rigid RootFrame(const GlobalPose& global, float floor_height);

// Yaw (radians about +Y, 0 = facing +Z, positive turns toward +X) of a root
// frame's forward.
float RootYaw(const Rigid& root);

// ---------------------------------------------------------------------------
// Two-bone IK

// The four limbs: first joint (hip / shoulder), middle joint (knee / elbow)
// and end joint (ankle / wrist).
enum class Limb { kLeftLeg, kRightLeg, kLeftArm, kRightArm };
struct LimbJoints {
  Joint first;
  Joint middle;
  Joint end;
};
LimbJoints JointsOf(Limb limb);

struct IkOptions {
  // The chain never stretches beyond (1 - reach_slack) of its full length, so
  // the knee or elbow keeps a few degrees of bend (about 5 deg at 1e-3).
  float reach_slack = 1e-3f;  // [Limit: 0 .. 0.1]
};

// Moves the limb's end joint to `target` (world, metres) by changing the
// local rotations of the first and middle joints; the middle joint bends
// only about its hinge axis (the knee's x, the elbow's y; see JointLimitOf),
// and never further than its limit (150 deg), so targets too close to the
// first joint are clamped too. `pole` (a world direction) chooses the bend
// plane: the middle joint ends on the side of the first-to-target line that
// `pole` points to (the knee forward, the elbow back and down for a natural
// pose); when pole is (nearly) parallel to that line the current bend side is
// kept. The end joint keeps its world rotation (planted feet stay flat).
// Returns true if the end joint reached `target` within 1e-4 m, false when
// the target was clamped to the reachable range (the end joint is then at the
// reachable point nearest the target along the first-to-target line).
// Allocation-free; `pose` must not be null.
bool SolveTwoBoneIk(const Skeleton& skeleton, Limb limb, const Vec3& target, const Vec3& pole,
                    Pose* pose, const IkOptions& options = {});

// ---------------------------------------------------------------------------
// Joint limits

// A joint's range of motion, in the joint's local (rest-aligned) frame. A
// local rotation is split into swing * twist, twist about `twist_axis` (the
// bone towards the child). The swing's rotation vector (axis * angle, in
// degrees, orthogonal to twist_axis) has components s_u about `swing_axis`
// and s_w about twist_axis x swing_axis; it must lie inside the ellipse whose
// semi-axes are the range ends on the side of each component (a different
// radius per quadrant, so e.g. hip flexion and extension differ). The twist
// angle must lie in [min_twist, max_twist]. Hinges (knee, elbow) are joints
// whose other ranges are a few degrees.
struct JointLimit {
  Vec3 twist_axis = Vec3::UnitY();  // unit, local frame
  Vec3 swing_axis = Vec3::UnitX();  // unit, orthogonal to twist_axis
  float min_swing_u = -180.0f;      // [Units: deg] <= 0
  float max_swing_u = 180.0f;       // [Units: deg] >= 0
  float min_swing_w = -180.0f;      // [Units: deg] <= 0
  float max_swing_w = 180.0f;       // [Units: deg] >= 0
  float min_twist = -180.0f;        // [Units: deg] <= 0
  float max_twist = 180.0f;         // [Units: deg] >= 0
};

// The documented range of each joint (see skeleton.cc's table; the right
// side is the mirror image of the left). The pelvis is unlimited (it is the
// body's orientation in the world). Knee: hinge 0..150 deg of flexion about
// local +x (positive moves the shin backwards), 3 deg of other swing, 5 deg
// of twist. Elbow: hinge 0..150 deg about local -y on the left and +y on the
// right (positive folds the forearm forward), 3 deg other swing, twist
// +-80 deg (pronation/supination: there is no forearm joint).
const JointLimit& JointLimitOf(Joint joint);

// Degrees by which `local_rotation` lies outside the joint's limit (swing
// beyond the ellipse plus twist beyond its range); 0 when inside. The limits
// do not depend on proportions, so no skeleton is needed.
float LimitViolation(Joint joint, const Quat& local_rotation);
// The nearest rotation inside the limit in the sense of the split above
// (swing scaled back onto the ellipse, twist clamped); unchanged when inside.
Quat ClampToLimits(Joint joint, const Quat& local_rotation);

}  // namespace samp::skeleton

#endif  // SAMP_CORE_SKELETON_SKELETON_H_
