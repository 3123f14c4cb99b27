#include "tests/studio/synthetic_clips.h"

#include <cmath>

namespace samp::studio::testing {
namespace {

using skeleton::Joint;
using skeleton::Pose;
using skeleton::Quat;
using skeleton::Vec3;

constexpr float kPi = 3.14159265358979f;
constexpr float kFrameRate = 30.0f;
constexpr float kWalkSpeed = 0.8f;    // m/s
constexpr float kCycle = 0.8f;        // s per gait cycle (two steps)
constexpr float kPelvisDrop = 0.03f;  // m below rest, so the legs can reach
constexpr float kSwingLift = 0.12f;   // m, peak ankle lift
// The swing moves the foot forward only between these fractions of the
// swing, where the lift is already above 5 cm.
constexpr float kSwingMoveStart = 0.2f;
constexpr float kSwingMoveEnd = 0.8f;

float SmoothStep(float x) {
  x = std::fmin(1.0f, std::fmax(0.0f, x));
  return x * x * (3.0f - 2.0f * x);
}

// Ankle target at time t for a foot whose cycle is shifted by `offset`
// cycles (0 left, 0.5 right).
Vec3 AnkleTarget(const skeleton::Skeleton& sk, Joint ankle, float t, float offset) {
  const float stride = kWalkSpeed * kCycle;
  const float phase = t / kCycle + offset;
  const float cycle = std::floor(phase);
  const float u = phase - cycle;
  // Plants straddle the hip: +stride/4 ahead at touch-down.
  const float plant = cycle * stride + 0.25f * stride - offset * stride;
  float z = plant;
  float lift = 0.0f;
  if (u >= 0.5f) {
    const float s = (u - 0.5f) / 0.5f;
    z = plant + stride * SmoothStep((s - kSwingMoveStart) / (kSwingMoveEnd - kSwingMoveStart));
    // The square root lifts the foot quickly off the floor and sets it down late.
    lift = kSwingLift * std::sqrt(std::sin(kPi * s));
  }
  const Vec3& rest = sk.RestPosition(ankle);
  return Vec3(rest.x(), rest.y() + lift, z);
}

}  // namespace

clip::Clip ClipFromPoses(const skeleton::Skeleton& sk, int frames,
                         const std::function<Pose(float)>& pose) {
  clip::Clip clip;
  clip.proportions = sk.proportions();
  clip.frame_rate = kFrameRate;
  clip.sequence_id = "synthetic";
  for (int i = 0; i < frames; ++i) {
    clip::Frame frame;
    frame.joints = skeleton::ForwardKinematics(sk, pose(static_cast<float>(i) / kFrameRate));
    frame.root = skeleton::RootFrame(frame.joints, 0.0f);
    frame.goal.position = frame.root.translation();
    clip.frames.push_back(frame);
  }
  return clip;
}

clip::Clip GlidingRestPose(const skeleton::Skeleton& sk, float speed, int frames) {
  return ClipFromPoses(sk, frames, [&sk, speed](float t) {
    Pose pose = Pose::Rest(sk);
    pose.root_position.z() += speed * t;
    return pose;
  });
}

clip::Clip CleanWalk(const skeleton::Skeleton& sk, int frames, float arm_raise_deg) {
  return ClipFromPoses(sk, frames, [&sk, arm_raise_deg](float t) {
    Pose pose = Pose::Rest(sk);
    pose.root_position.y() -= kPelvisDrop;
    pose.root_position.z() += kWalkSpeed * t;
    const float raise = arm_raise_deg * kPi / 180.0f;
    // Shoulder u axis is z: positive raises the arm; the right is mirrored.
    pose.local_rotations[skeleton::Index(Joint::kLeftShoulder)] =
        Quat(Eigen::AngleAxisf(raise, Vec3::UnitZ()));
    pose.local_rotations[skeleton::Index(Joint::kRightShoulder)] =
        Quat(Eigen::AngleAxisf(-raise, Vec3::UnitZ()));
    const struct {
      skeleton::Limb limb;
      Joint ankle;
      float offset;
    } legs[] = {{skeleton::Limb::kLeftLeg, Joint::kLeftAnkle, 0.0f},
                {skeleton::Limb::kRightLeg, Joint::kRightAnkle, 0.5f}};
    for (const auto& leg : legs) {
      skeleton::SolveTwoBoneIk(sk, leg.limb, AnkleTarget(sk, leg.ankle, t, leg.offset),
                               Vec3::UnitZ(), &pose);
      // A flat foot would dorsiflex past its limit while the knee folds in
      // swing; the clamp tips the toes down, which the lift leaves room for.
      Quat& ankle = pose.local_rotations[skeleton::Index(leg.ankle)];
      ankle = skeleton::ClampToLimits(leg.ankle, ankle);
    }
    return pose;
  });
}

}  // namespace samp::studio::testing
