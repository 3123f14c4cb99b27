#include "core/skeleton/skeleton.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace samp::skeleton {
namespace {

constexpr float kPi = 3.14159265358979323846f;
constexpr float kDegPerRad = 180.0f / kPi;
constexpr float kReachTolerance = 1e-4f;
constexpr float kMaxMiddleFlexionDeg = 150.0f;

struct JointInfo {
  Joint joint;
  std::string_view name;
  int parent;
  Side side;
  Joint mirror;
};

constexpr std::array<JointInfo, kJointCount> kJoints = {{
    {Joint::kPelvis, "pelvis", -1, Side::kCentre, Joint::kPelvis},
    {Joint::kLeftHip, "left_hip", 0, Side::kLeft, Joint::kRightHip},
    {Joint::kLeftKnee, "left_knee", 1, Side::kLeft, Joint::kRightKnee},
    {Joint::kLeftAnkle, "left_ankle", 2, Side::kLeft, Joint::kRightAnkle},
    {Joint::kLeftFoot, "left_foot", 3, Side::kLeft, Joint::kRightFoot},
    {Joint::kRightHip, "right_hip", 0, Side::kRight, Joint::kLeftHip},
    {Joint::kRightKnee, "right_knee", 5, Side::kRight, Joint::kLeftKnee},
    {Joint::kRightAnkle, "right_ankle", 6, Side::kRight, Joint::kLeftAnkle},
    {Joint::kRightFoot, "right_foot", 7, Side::kRight, Joint::kLeftFoot},
    {Joint::kSpine1, "spine1", 0, Side::kCentre, Joint::kSpine1},
    {Joint::kSpine2, "spine2", 9, Side::kCentre, Joint::kSpine2},
    {Joint::kSpine3, "spine3", 10, Side::kCentre, Joint::kSpine3},
    {Joint::kLeftCollar, "left_collar", 11, Side::kLeft, Joint::kRightCollar},
    {Joint::kLeftShoulder, "left_shoulder", 12, Side::kLeft, Joint::kRightShoulder},
    {Joint::kLeftElbow, "left_elbow", 13, Side::kLeft, Joint::kRightElbow},
    {Joint::kLeftWrist, "left_wrist", 14, Side::kLeft, Joint::kRightWrist},
    {Joint::kNeck, "neck", 11, Side::kCentre, Joint::kNeck},
    {Joint::kHead, "head", 16, Side::kCentre, Joint::kHead},
    {Joint::kRightCollar, "right_collar", 11, Side::kRight, Joint::kLeftCollar},
    {Joint::kRightShoulder, "right_shoulder", 18, Side::kRight, Joint::kLeftShoulder},
    {Joint::kRightElbow, "right_elbow", 19, Side::kRight, Joint::kLeftElbow},
    {Joint::kRightWrist, "right_wrist", 20, Side::kRight, Joint::kLeftWrist},
}};

// The rest pose at 1.75 m, unit ratios: offsets of each left/centre joint
// from its parent (x = character left, y = up, z = forward). Lengths are
// method.md's; the directions are ours. Hip offset 0.11 = (0.098, -0.05);
// foot 0.16 = (-0.05 down, 0.152 forward) from a 7 cm ankle to a 2 cm ball
// of the foot; the chest-to-collar offset is not in method.md (about 12 cm up
// and out, as in adult anatomy), the "collar 0.09" is collar -> shoulder.
constexpr float kReferenceHeight = 1.75f;
constexpr float kAnkleHeight = 0.07f;
constexpr float kFootHeight = 0.02f;
constexpr float kHipOffsetX = 0.098f;
constexpr float kHipOffsetY = -0.05f;
constexpr float kThigh = 0.40f;
constexpr float kShin = 0.43f;
constexpr float kFootForward = 0.152f;
constexpr float kSpine1 = 0.12f;
constexpr float kSpine2 = 0.15f;
constexpr float kSpine3 = 0.06f;
constexpr float kChestToCollarX = 0.06f;
constexpr float kChestToCollarY = 0.11f;
constexpr float kCollar = 0.09f;
constexpr float kUpperArm = 0.27f;
constexpr float kForearm = 0.27f;
constexpr float kNeck = 0.17f;
constexpr float kHead = 0.16f;

absl::Status CheckRange(std::string_view field, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("proportions.%s: must be in [%g, %g], got %g", field, lo, hi, value));
  }
  return absl::OkStatus();
}

// Rotation vector (axis * angle in radians) of a unit quaternion, angle in
// [0, pi].
Vec3 RotationVector(Quat q) {
  if (q.w() < 0.0f) q.coeffs() = -q.coeffs();
  const float s = q.vec().norm();
  if (s < 1e-12f) return 2.0f * q.vec();
  const float angle = 2.0f * std::atan2(s, q.w());
  return q.vec() * (angle / s);
}

Quat FromRotationVector(const Vec3& v) {
  const float angle = v.norm();
  if (angle < 1e-12f) return Quat(1.0f, 0.5f * v.x(), 0.5f * v.y(), 0.5f * v.z()).normalized();
  return Quat(Eigen::AngleAxisf(angle, v / angle));
}

// Splits q = swing * twist with twist about `axis` (unit). The twist angle is
// returned in radians in (-pi, pi].
void SwingTwist(const Quat& q, const Vec3& axis, Quat* swing, float* twist_angle) {
  const float p = q.vec().dot(axis);
  Quat twist(q.w(), p * axis.x(), p * axis.y(), p * axis.z());
  const float n = twist.norm();
  if (n < 1e-9f) {
    // A swing of exactly 180 deg: any twist fits; choose none.
    twist = Quat::Identity();
  } else {
    twist.coeffs() /= n;
  }
  if (twist.w() < 0.0f) twist.coeffs() = -twist.coeffs();
  *twist_angle = 2.0f * std::atan2(twist.vec().dot(axis), twist.w());
  *swing = q * twist.conjugate();
}

// Radius (degrees) of the quadrant ellipse of `limit` in the unit direction
// (cu, cw) of the swing plane. A zero range end makes that half-plane closed.
float EllipseRadius(const JointLimit& limit, float cu, float cw) {
  const float ru = cu >= 0.0f ? limit.max_swing_u : -limit.min_swing_u;
  const float rw = cw >= 0.0f ? limit.max_swing_w : -limit.min_swing_w;
  if ((ru <= 0.0f && std::abs(cu) > 1e-6f) || (rw <= 0.0f && std::abs(cw) > 1e-6f)) return 0.0f;
  const float a = ru > 0.0f ? cu / ru : 0.0f;
  const float b = rw > 0.0f ? cw / rw : 0.0f;
  const float d = std::sqrt(a * a + b * b);
  return d > 0.0f ? 1.0f / d : 0.0f;
}

// Swing (rotation vector in degrees, components along u and w) and twist
// (degrees) of a local rotation under `limit`'s split.
struct SwingTwistDeg {
  Quat swing;
  float su = 0.0f;
  float sw = 0.0f;
  float twist = 0.0f;
};

SwingTwistDeg Split(const JointLimit& limit, const Quat& local) {
  SwingTwistDeg out;
  float twist_rad = 0.0f;
  SwingTwist(local.normalized(), limit.twist_axis, &out.swing, &twist_rad);
  const Vec3 w_axis = limit.twist_axis.cross(limit.swing_axis);
  const Vec3 s = RotationVector(out.swing) * kDegPerRad;
  out.su = s.dot(limit.swing_axis);
  out.sw = s.dot(w_axis);
  out.twist = twist_rad * kDegPerRad;
  return out;
}

// One joint's range: twist axis, swing axis, then the u, w and twist ranges
// in degrees. Defined for the left and centre joints in the rest frame
// (x = left, y = up, z = forward); the right side is mirrored.
JointLimit MakeLimit(const Vec3& twist_axis, const Vec3& swing_axis, float min_u, float max_u,
                     float min_w, float max_w, float min_twist, float max_twist) {
  JointLimit l;
  l.twist_axis = twist_axis.normalized();
  l.swing_axis = swing_axis.normalized();
  l.min_swing_u = min_u;
  l.max_swing_u = max_u;
  l.min_swing_w = min_w;
  l.max_swing_w = max_w;
  l.min_twist = min_twist;
  l.max_twist = max_twist;
  return l;
}

// Mirroring through the x = 0 plane maps a rotation vector r to -M r (it is
// an axial vector), M = diag(-1, 1, 1). With t' = M t and u' = M u the
// component along u' and the twist change sign; the component along
// w' = t' x u' = -M w does not.
JointLimit MirrorLimit(const JointLimit& l) {
  const Vec3 m(-1.0f, 1.0f, 1.0f);
  JointLimit r = l;
  r.twist_axis = l.twist_axis.cwiseProduct(m);
  r.swing_axis = l.swing_axis.cwiseProduct(m);
  r.min_swing_u = -l.max_swing_u;
  r.max_swing_u = -l.min_swing_u;
  r.min_twist = -l.max_twist;
  r.max_twist = -l.min_twist;
  return r;
}

std::array<JointLimit, kJointCount> BuildLimits() {
  const Vec3 x = Vec3::UnitX();
  const Vec3 y = Vec3::UnitY();
  const Vec3 z = Vec3::UnitZ();
  const Vec3 foot_dir = Vec3(0.0f, kFootHeight - kAnkleHeight, kFootForward).normalized();
  std::array<JointLimit, kJointCount> t;
  auto set = [&t](Joint j, const JointLimit& l) { t[Index(j)] = l; };
  // The pelvis is the body's orientation in the world: unlimited.
  set(Joint::kPelvis, MakeLimit(y, x, -180, 180, -180, 180, -180, 180));
  // Hip: u = x, positive swings the leg back (extension 30), negative forward
  // (flexion 130, enough for deep sitting); w = z, positive is abduction
  // (50), negative adduction (30); twist about the thigh +-40.
  set(Joint::kLeftHip, MakeLimit(-y, x, -130, 30, -30, 50, -40, 40));
  // Knee: a hinge, flexion (shin backwards) 0..150 about x.
  set(Joint::kLeftKnee, MakeLimit(-y, x, 0, kMaxMiddleFlexionDeg, -3, 3, -5, 5));
  // Ankle: u = x, positive plantarflexes (toes down) 50, dorsiflexion 25;
  // w (about the leg, toe in/out) 20; twist about the foot
  // (inversion/eversion) 25.
  set(Joint::kLeftAnkle, MakeLimit(foot_dir, x, -25, 50, -20, 20, -25, 25));
  // Ball of the foot: toes up 50 / down 30 about x.
  set(Joint::kLeftFoot, MakeLimit(z, x, -50, 30, -10, 10, -10, 10));
  // Spine: u = x, positive bends forward; w = -z, positive bends towards the
  // left; small per segment (the three segments add up).
  set(Joint::kSpine1, MakeLimit(y, x, -20, 35, -20, 20, -20, 20));
  set(Joint::kSpine2, MakeLimit(y, x, -20, 35, -20, 20, -20, 20));
  set(Joint::kSpine3, MakeLimit(y, x, -15, 25, -15, 15, -15, 15));
  set(Joint::kNeck, MakeLimit(y, x, -40, 40, -30, 30, -45, 45));
  set(Joint::kHead, MakeLimit(y, x, -35, 35, -25, 25, -45, 45));
  // Collar: u = z, positive elevates the shoulder (30), depression 10;
  // w = -y, positive protracts (forward, 25), retraction 15.
  set(Joint::kLeftCollar, MakeLimit(x, z, -10, 30, -15, 25, -10, 10));
  // Shoulder (T-pose is 0): u = z, positive raises the arm above horizontal
  // (90), negative lowers it to the side and 10 beyond (100); w = -y,
  // positive swings the arm forward (130), back 45; twist +-90.
  set(Joint::kLeftShoulder, MakeLimit(x, z, -100, 90, -45, 130, -90, 90));
  // Elbow: a hinge, flexion (forearm forward) 0..150 about -y; the twist is
  // pronation/supination, which this skeleton has no forearm joint for.
  set(Joint::kLeftElbow, MakeLimit(x, -y, 0, kMaxMiddleFlexionDeg, -5, 5, -80, 80));
  // Wrist: u = z, positive extends (back of the hand up) 70, flexion 70;
  // w = -y, deviation 25.
  set(Joint::kLeftWrist, MakeLimit(x, z, -70, 70, -25, 25, -10, 10));
  for (Joint j : AllJoints()) {
    if (SideOf(j) == Side::kRight) t[Index(j)] = MirrorLimit(t[Index(Mirror(j))]);
  }
  return t;
}

// Hinge axis (local frame of the middle joint) along which positive angles
// flex the limb.
Vec3 HingeAxis(Limb limb) {
  switch (limb) {
    case Limb::kLeftLeg:
    case Limb::kRightLeg:
      return Vec3::UnitX();
    case Limb::kLeftArm:
      return -Vec3::UnitY();
    case Limb::kRightArm:
      return Vec3::UnitY();
  }
  return Vec3::UnitX();
}

// Any unit vector orthogonal to unit `v`.
Vec3 AnyOrthogonal(const Vec3& v) {
  const Vec3 a = std::abs(v.x()) < 0.9f ? Vec3::UnitX() : Vec3::UnitY();
  return v.cross(a).normalized();
}

}  // namespace

const std::array<Joint, kJointCount>& AllJoints() {
  static const std::array<Joint, kJointCount> joints = [] {
    std::array<Joint, kJointCount> a{};
    for (int i = 0; i < kJointCount; ++i) a[i] = JointAt(i);
    return a;
  }();
  return joints;
}

std::string_view JointName(Joint joint) { return kJoints[Index(joint)].name; }

absl::StatusOr<Joint> ParseJointName(std::string_view name) {
  for (const JointInfo& info : kJoints) {
    if (info.name == name) return info.joint;
  }
  // Bounded echo: names come from files.
  return absl::InvalidArgumentError(
      absl::StrCat("joint name: unknown \"", std::string(name.substr(0, 64)), "\""));
}

int Parent(Joint joint) { return kJoints[Index(joint)].parent; }
Side SideOf(Joint joint) { return kJoints[Index(joint)].side; }
Joint Mirror(Joint joint) { return kJoints[Index(joint)].mirror; }

absl::Status ValidateProportions(const Proportions& p) {
  if (absl::Status s = CheckRange("height", p.height, kMinHeight, kMaxHeight); !s.ok()) return s;
  const std::pair<std::string_view, float> ratios[] = {
      {"leg_ratio", p.leg_ratio},
      {"arm_ratio", p.arm_ratio},
      {"torso_ratio", p.torso_ratio},
      {"shoulder_width_ratio", p.shoulder_width_ratio},
      {"hip_width_ratio", p.hip_width_ratio},
  };
  for (const auto& [field, value] : ratios) {
    if (absl::Status s = CheckRange(field, value, kMinRatio, kMaxRatio); !s.ok()) return s;
  }
  return absl::OkStatus();
}

absl::StatusOr<Skeleton> Skeleton::Create(const Proportions& p) {
  if (absl::Status s = ValidateProportions(p); !s.ok()) return s;
  Skeleton sk;
  sk.proportions_ = p;
  const float s = p.height / kReferenceHeight;
  const float leg = s * p.leg_ratio;
  const float arm = s * p.arm_ratio;
  const float torso = s * p.torso_ratio;
  const float hip = s * p.hip_width_ratio;
  const float shoulder = s * p.shoulder_width_ratio;
  sk.ankle_height_ = kAnkleHeight * s;
  sk.foot_height_ = kFootHeight * s;

  auto& o = sk.offsets_;
  auto set_pair = [&o](Joint left, const Vec3& offset) {
    o[Index(left)] = offset;
    o[Index(Mirror(left))] = Vec3(-offset.x(), offset.y(), offset.z());
  };
  const float pelvis_height = sk.ankle_height_ + (kShin + kThigh) * leg - kHipOffsetY * hip;
  o[Index(Joint::kPelvis)] = Vec3(0.0f, pelvis_height, 0.0f);
  set_pair(Joint::kLeftHip, Vec3(kHipOffsetX, kHipOffsetY, 0.0f) * hip);
  set_pair(Joint::kLeftKnee, Vec3(0.0f, -kThigh * leg, 0.0f));
  set_pair(Joint::kLeftAnkle, Vec3(0.0f, -kShin * leg, 0.0f));
  set_pair(Joint::kLeftFoot, Vec3(0.0f, kFootHeight - kAnkleHeight, kFootForward) * s);
  o[Index(Joint::kSpine1)] = Vec3(0.0f, kSpine1 * torso, 0.0f);
  o[Index(Joint::kSpine2)] = Vec3(0.0f, kSpine2 * torso, 0.0f);
  o[Index(Joint::kSpine3)] = Vec3(0.0f, kSpine3 * torso, 0.0f);
  set_pair(Joint::kLeftCollar, Vec3(kChestToCollarX, kChestToCollarY, 0.0f) * torso);
  set_pair(Joint::kLeftShoulder, Vec3(kCollar * shoulder, 0.0f, 0.0f));
  set_pair(Joint::kLeftElbow, Vec3(kUpperArm * arm, 0.0f, 0.0f));
  set_pair(Joint::kLeftWrist, Vec3(kForearm * arm, 0.0f, 0.0f));
  o[Index(Joint::kNeck)] = Vec3(0.0f, kNeck * torso, 0.0f);
  o[Index(Joint::kHead)] = Vec3(0.0f, kHead * s, 0.0f);

  for (Joint j : AllJoints()) {
    const int i = Index(j);
    const int parent = Parent(j);
    sk.lengths_[i] = parent < 0 ? 0.0f : o[i].norm();
    sk.rest_positions_[i] = parent < 0 ? o[i] : Vec3(sk.rest_positions_[parent] + o[i]);
  }
  return sk;
}

Pose Pose::Rest(const Skeleton& skeleton) {
  Pose pose;
  pose.root_position = skeleton.RestPosition(Joint::kPelvis);
  pose.local_rotations.fill(Quat::Identity());
  return pose;
}

void ForwardKinematics(const Skeleton& skeleton, const Pose& pose, GlobalPose* out) {
  out->positions[0] = pose.root_position;
  out->rotations[0] = pose.local_rotations[0];
  for (int i = 1; i < kJointCount; ++i) {
    const Joint j = JointAt(i);
    const int p = Parent(j);
    out->rotations[i] = out->rotations[p] * pose.local_rotations[i];
    out->positions[i] = out->positions[p] + out->rotations[p] * skeleton.RestOffset(j);
  }
}

GlobalPose ForwardKinematics(const Skeleton& skeleton, const Pose& pose) {
  GlobalPose out;
  ForwardKinematics(skeleton, pose, &out);
  return out;
}

Pose ToLocal(const JointRotations& global_rotations, const Vec3& pelvis_position) {
  Pose pose;
  pose.root_position = pelvis_position;
  pose.local_rotations[0] = global_rotations[0];
  for (int i = 1; i < kJointCount; ++i) {
    const int p = Parent(JointAt(i));
    pose.local_rotations[i] = (global_rotations[p].conjugate() * global_rotations[i]).normalized();
  }
  return pose;
}

Pose ToLocal(const GlobalPose& global) { return ToLocal(global.rotations, global.positions[0]); }

float MaxBoneLengthError(const Skeleton& skeleton, const JointPositions& positions) {
  float worst = 0.0f;
  for (int i = 1; i < kJointCount; ++i) {
    const Joint j = JointAt(i);
    const float d = (positions[i] - positions[Parent(j)]).norm();
    worst = std::max(worst, std::abs(d - skeleton.BoneLength(j)));
  }
  return worst;
}

void ImposeBoneLengths(const Skeleton& skeleton, JointPositions* positions) {
  const JointPositions input = *positions;
  JointPositions& out = *positions;
  for (int i = 1; i < kJointCount; ++i) {
    const Joint j = JointAt(i);
    const int p = Parent(j);
    Vec3 dir = input[i] - input[p];
    const float n = dir.allFinite() ? dir.norm() : 0.0f;
    dir = n > 1e-9f ? Vec3(dir / n) : skeleton.RestOffset(j).normalized();
    out[i] = out[p] + dir * skeleton.BoneLength(j);
  }
}

namespace {

// The guess's pull in a several-children fit, relative to the children's
// sum of squared offsets: large enough to decide a twist the children leave
// free, small enough (a 30 deg disagreement moves the fit by at most about 0.05 deg)
// not to compete with the children's targets.
constexpr float kFitGuessWeight = 1e-4f;
constexpr float kFitMinLength = 1e-6f;  // [Units: m] shorter bones are not aimed
constexpr int kMaxChildren = 3;         // spine3: both collars and the neck

// The smallest rotation taking unit `from` to unit `to` (about from x to).
Quat SwingBetween(const Vec3& from, const Vec3& to) {
  const float c = from.dot(to);
  // Opposite directions: every axis orthogonal to `from` is equally small.
  if (c < -1.0f + 1e-6f) return Quat(Eigen::AngleAxisf(kPi, AnyOrthogonal(from)));
  const Vec3 axis = from.cross(to);
  // (1 + cos t, sin t * n) is the quaternion of t/2 scaled by 2 cos(t/2).
  return Quat(1.0f + c, axis.x(), axis.y(), axis.z()).normalized();
}

}  // namespace

JointRotations FitRotationsToPositions(const Skeleton& skeleton, const JointPositions& targets,
                                       const JointRotations& guess) {
  JointRotations out;
  JointPositions fk;
  fk[0] = targets[0];
  for (int p = 0; p < kJointCount; ++p) {
    const float guess_norm = guess[p].coeffs().allFinite() ? guess[p].norm() : 0.0f;
    const Quat g = guess_norm > 1e-6f ? Quat(guess[p].coeffs() / guess_norm) : Quat::Identity();

    // The children that can be aimed: a rest offset and a target direction.
    std::array<int, kMaxChildren> children;
    std::array<Vec3, kMaxChildren> aims;
    int count = 0;
    int all = 0;
    std::array<int, kMaxChildren> every;
    for (int c = p + 1; c < kJointCount; ++c) {
      if (Parent(JointAt(c)) != p) continue;
      every[all++] = c;
      // A zero-length target bone says nothing about the direction, even
      // when the parent's fit left its FK position a little off its target.
      const Vec3 aim = targets[c] - fk[p];
      const Vec3 bone = targets[c] - targets[p];
      if (skeleton.RestOffset(JointAt(c)).norm() < kFitMinLength || !aim.allFinite() ||
          !bone.allFinite() || aim.norm() < kFitMinLength || bone.norm() < kFitMinLength) {
        continue;
      }
      children[count] = c;
      aims[count] = aim;
      ++count;
    }

    Quat r = g;
    if (all == 1 && count == 1) {
      const Vec3 from = (g * skeleton.RestOffset(JointAt(children[0]))).normalized();
      r = (SwingBetween(from, aims[0].normalized()) * g).normalized();
    } else if (all > 1 && count > 0) {
      // max over R of trace(R^T H) minimises sum |R o_c - aim_c|^2 + weight |R - G|^2.
      float scale = 0.0f;
      Eigen::Matrix3f h = Eigen::Matrix3f::Zero();
      for (int k = 0; k < count; ++k) {
        const Vec3& o = skeleton.RestOffset(JointAt(children[k]));
        h += aims[k] * o.transpose();
        scale += o.squaredNorm();
      }
      h += kFitGuessWeight * scale * g.toRotationMatrix();
      const Eigen::JacobiSVD<Eigen::Matrix3f> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
      Eigen::Matrix3f d = Eigen::Matrix3f::Identity();
      // A reflection is never a pose: flip the weakest direction instead.
      if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0f) d(2, 2) = -1.0f;
      const Eigen::Matrix3f m = svd.matrixU() * d * svd.matrixV().transpose();
      const Quat fitted(m);
      r = fitted.coeffs().allFinite() ? fitted.normalized() : g;
    }
    out[p] = r;
    for (int k = 0; k < all; ++k) {
      fk[every[k]] = fk[p] + r * skeleton.RestOffset(JointAt(every[k]));
    }
  }
  return out;
}

Eigen::Matrix3f ToMatrix(const Quat& rotation) { return rotation.normalized().toRotationMatrix(); }

Quat FromMatrix(const Eigen::Matrix3f& matrix) {
  return RotationFromAxes(matrix.col(2), matrix.col(1));
}

AxisPair AxesFromRotation(const Quat& rotation) {
  const Quat q = rotation.normalized();
  return {q * Vec3::UnitZ(), q * Vec3::UnitY()};
}

Quat RotationFromAxes(const Vec3& forward, const Vec3& up) {
  Vec3 f = forward;
  const float fn = f.allFinite() ? f.norm() : 0.0f;
  f = fn < 1e-6f ? Vec3::UnitZ() : Vec3(f / fn);

  Vec3 u = Vec3::Zero();
  if (up.allFinite()) {
    const float un = up.norm();
    if (un >= 1e-6f) {
      const Vec3 perp = up - up.dot(f) * f;
      if (perp.norm() >= 1e-6f * un) u = perp;
    }
  }
  if (u.isZero()) {
    u = Vec3::UnitY() - f.y() * f;
    if (u.norm() < 1e-6f) u = Vec3::UnitZ() - f.z() * f;
  }
  u.normalize();
  Eigen::Matrix3f m;
  m.col(0) = u.cross(f);
  m.col(1) = u;
  m.col(2) = f;
  return Quat(m).normalized();
}

Rigid RootFrame(const GlobalPose& global, float floor_height) {
  auto at = [&global](Joint j) { return global.positions[Index(j)]; };
  Vec3 across = 0.5f * ((at(Joint::kRightHip) - at(Joint::kLeftHip)) +
                        (at(Joint::kRightShoulder) - at(Joint::kLeftShoulder)));
  across.y() = 0.0f;
  // up x (right - left): in the rest pose right - left = -x and y x -x = +z.
  Vec3 forward = Vec3::UnitY().cross(across);
  if (forward.norm() < 1e-6f) {
    forward = global.rotations[0] * Vec3::UnitZ();
    forward.y() = 0.0f;
    if (forward.norm() < 1e-6f) forward = Vec3::UnitZ();
  }
  forward.normalize();
  Rigid root = Rigid::Identity();
  root.linear().col(0) = Vec3::UnitY().cross(forward);
  root.linear().col(1) = Vec3::UnitY();
  root.linear().col(2) = forward;
  const Vec3& pelvis = global.positions[0];
  root.translation() = Vec3(pelvis.x(), floor_height, pelvis.z());
  return root;
}

float RootYaw(const Rigid& root) {
  const Vec3 f = root.linear() * Vec3::UnitZ();
  return std::atan2(f.x(), f.z());
}

LimbJoints JointsOf(Limb limb) {
  switch (limb) {
    case Limb::kLeftLeg:
      return {Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftAnkle};
    case Limb::kRightLeg:
      return {Joint::kRightHip, Joint::kRightKnee, Joint::kRightAnkle};
    case Limb::kLeftArm:
      return {Joint::kLeftShoulder, Joint::kLeftElbow, Joint::kLeftWrist};
    case Limb::kRightArm:
      return {Joint::kRightShoulder, Joint::kRightElbow, Joint::kRightWrist};
  }
  return {Joint::kLeftHip, Joint::kLeftKnee, Joint::kLeftAnkle};
}

bool SolveTwoBoneIk(const Skeleton& skeleton, Limb limb, const Vec3& target, const Vec3& pole,
                    Pose* pose, const IkOptions& options) {
  const LimbJoints lj = JointsOf(limb);
  const int i1 = Index(lj.first);
  const int i2 = Index(lj.middle);
  const int i3 = Index(lj.end);
  GlobalPose g;
  ForwardKinematics(skeleton, *pose, &g);
  const Quat parent_rotation = g.rotations[Parent(lj.first)];
  const Quat end_rotation = g.rotations[i3];
  const Vec3 a = g.positions[i1];

  const Vec3 o1 = skeleton.RestOffset(lj.middle);  // in the first joint's frame
  const Vec3 o2 = skeleton.RestOffset(lj.end);     // in the middle joint's frame
  const float l1 = o1.norm();
  const float l2 = o2.norm();
  const float slack = std::clamp(options.reach_slack, 0.0f, 0.1f);
  const float max_reach = (l1 + l2) * (1.0f - slack);
  const float cos_max = std::cos(kMaxMiddleFlexionDeg / kDegPerRad);
  const float min_reach = std::sqrt(std::max(0.0f, l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * cos_max));

  Vec3 to_target = target - a;
  float distance = to_target.allFinite() ? to_target.norm() : 0.0f;
  Vec3 dir;
  if (distance > 1e-6f) {
    dir = to_target / distance;
  } else {
    dir = (g.positions[i3] - a).normalized();
  }
  const float reach = std::clamp(distance, min_reach, max_reach);

  // Flexion from the law of cosines on the straight rest chain.
  const float cos_flex =
      std::clamp((reach * reach - l1 * l1 - l2 * l2) / (2.0f * l1 * l2), -1.0f, 1.0f);
  const float flex = std::acos(cos_flex);
  const Vec3 hinge = HingeAxis(limb);
  const Quat middle_local(Eigen::AngleAxisf(flex, hinge));

  // The chain in the first joint's frame: e1 towards the end joint, e2 from
  // that line towards the middle joint.
  const Vec3 v = o1 + middle_local * o2;
  const Vec3 e1 = v.normalized();
  Vec3 e2 = o1 - o1.dot(e1) * e1;
  if (e2.norm() < 1e-6f) e2 = hinge.cross(e1);
  e2.normalize();
  const Vec3 e3 = e1.cross(e2);

  // The same in the world: f1 towards the target, f2 towards the pole.
  const Vec3 f1 = dir;
  Vec3 f2 = pole.allFinite() ? Vec3(pole - pole.dot(f1) * f1) : Vec3::Zero();
  if (f2.norm() < 1e-6f * std::max(1.0f, pole.norm())) {
    const Vec3 knee = g.positions[i2] - a;
    f2 = knee - knee.dot(f1) * f1;
    if (f2.norm() < 1e-6f) f2 = AnyOrthogonal(f1);
  }
  f2.normalize();
  const Vec3 f3 = f1.cross(f2);

  Eigen::Matrix3f local_basis;
  local_basis << e1, e2, e3;
  Eigen::Matrix3f world_basis;
  world_basis << f1, f2, f3;
  const Quat first_global =
      Quat(Eigen::Matrix3f(world_basis * local_basis.transpose())).normalized();

  pose->local_rotations[i1] = (parent_rotation.conjugate() * first_global).normalized();
  pose->local_rotations[i2] = middle_local;
  const Quat middle_global = first_global * middle_local;
  pose->local_rotations[i3] = (middle_global.conjugate() * end_rotation).normalized();

  const Vec3 end = a + first_global * v;
  return (end - target).norm() <= kReachTolerance;
}

const JointLimit& JointLimitOf(Joint joint) {
  static const std::array<JointLimit, kJointCount> limits = BuildLimits();
  return limits[Index(joint)];
}

float LimitViolation(Joint joint, const Quat& local_rotation) {
  if (joint == Joint::kPelvis) return 0.0f;
  const JointLimit& limit = JointLimitOf(joint);
  const SwingTwistDeg st = Split(limit, local_rotation);
  float violation = 0.0f;
  const float s = std::hypot(st.su, st.sw);
  if (s > 1e-4f) violation += std::max(0.0f, s - EllipseRadius(limit, st.su / s, st.sw / s));
  violation += std::max(0.0f, limit.min_twist - st.twist);
  violation += std::max(0.0f, st.twist - limit.max_twist);
  return violation;
}

Quat ClampToLimits(Joint joint, const Quat& local_rotation) {
  if (joint == Joint::kPelvis) return local_rotation.normalized();
  const JointLimit& limit = JointLimitOf(joint);
  const SwingTwistDeg st = Split(limit, local_rotation);
  const Vec3 w_axis = limit.twist_axis.cross(limit.swing_axis);
  float su = st.su;
  float sw = st.sw;
  const float s = std::hypot(su, sw);
  if (s > 1e-4f) {
    const float r = EllipseRadius(limit, su / s, sw / s);
    if (s > r) {
      su *= r / s;
      sw *= r / s;
    }
  }
  const float twist = std::clamp(st.twist, limit.min_twist, limit.max_twist);
  const Quat swing = FromRotationVector((su * limit.swing_axis + sw * w_axis) / kDegPerRad);
  const Quat twist_q(Eigen::AngleAxisf(twist / kDegPerRad, limit.twist_axis));
  return (swing * twist_q).normalized();
}

}  // namespace samp::skeleton
