#include "tests/core/model/test_clips.h"

#include <algorithm>
#include <cmath>

namespace samp::model::testing {
namespace {

using geometry::Quat;
using geometry::Vec3;
using skeleton::Index;
using skeleton::Joint;

constexpr float kFrameRate = 30.0f;

Quat AxisAngle(float radians, const Vec3& axis) {
  return Quat(Eigen::AngleAxisf(radians, axis.normalized()));
}

clip::Frame FrameOf(const skeleton::Skeleton& sk, const skeleton::Pose& pose) {
  clip::Frame frame;
  frame.joints = skeleton::ForwardKinematics(sk, pose);
  frame.root = skeleton::RootFrame(frame.joints, 0.0f);
  return frame;
}

clip::Clip EmptyClip(const skeleton::Skeleton& sk, const char* id) {
  clip::Clip clip;
  clip.proportions = sk.proportions();
  clip.frame_rate = kFrameRate;
  clip.sequence_id = id;
  return clip;
}

}  // namespace

clip::Clip YawingRestPose(const skeleton::Skeleton& sk, int frames) {
  clip::Clip clip = EmptyClip(sk, "yawing-rest-pose");
  for (int i = 0; i < frames; ++i) {
    skeleton::Pose pose = skeleton::Pose::Rest(sk);
    pose.root_position += kStart + kVelocity * (static_cast<float>(i) / kFrameRate);
    pose.local_rotations[0] =
        AxisAngle(kYaw0 + kYawPerFrame * static_cast<float>(i), Vec3::UnitY());
    clip::Frame frame = FrameOf(sk, pose);
    frame.actions = {0, 1, 0, 0, 0};
    for (int c = 0; c < clip::kContactCount; ++c)
      frame.contacts[c] = 0.1f * static_cast<float>(c + 1);
    frame.goal.position = kGoalPosition;
    frame.goal.forward = kGoalForward;
    const float sit = static_cast<float>(i) / static_cast<float>(frames);
    frame.goal.action = {0, 1.0f - sit, 0, sit, 0};
    clip.frames.push_back(frame);
  }
  return clip;
}

clip::Clip TurningWalk(const skeleton::Skeleton& sk, int frames) {
  clip::Clip clip = EmptyClip(sk, "turning-walk");
  for (int i = 0; i < frames; ++i) {
    const float t = static_cast<float>(i) / kFrameRate;
    const float phase = 2.0f * 3.14159265f * t / 0.9f;  // gait cycle 0.9 s
    skeleton::Pose pose = skeleton::Pose::Rest(sk);
    // A curve of radius 4 m about (-1, 0, 7), 0.9 m/s, starting away from the origin.
    const float yaw = 0.3f + 0.225f * t;
    pose.root_position =
        Vec3(-1.0f + 4.0f * std::cos(-0.225f * t), 0.0f, 7.0f + 4.0f * std::sin(-0.225f * t)) +
        Vec3(0.0f, sk.RestPosition(Joint::kPelvis).y() - 0.03f + 0.02f * std::cos(2.0f * phase),
             0.0f);
    pose.local_rotations[Index(Joint::kPelvis)] =
        AxisAngle(yaw, Vec3::UnitY()) * AxisAngle(0.05f * std::sin(phase), Vec3::UnitZ());
    pose.local_rotations[Index(Joint::kLeftHip)] = AxisAngle(0.4f * std::sin(phase), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kRightHip)] =
        AxisAngle(-0.4f * std::sin(phase), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kLeftKnee)] =
        AxisAngle(0.3f + 0.3f * std::sin(phase + 1.0f), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kRightKnee)] =
        AxisAngle(0.3f - 0.3f * std::sin(phase + 1.0f), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kSpine2)] = AxisAngle(0.1f * std::sin(phase), Vec3::UnitY());
    pose.local_rotations[Index(Joint::kHead)] =
        AxisAngle(0.2f * std::sin(0.5f * phase), Vec3(1, 1, 0));
    pose.local_rotations[Index(Joint::kLeftShoulder)] =
        AxisAngle(1.2f, Vec3::UnitZ()) * AxisAngle(0.5f * std::sin(phase), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kRightShoulder)] =
        AxisAngle(-1.2f, Vec3::UnitZ()) * AxisAngle(-0.5f * std::sin(phase), Vec3::UnitX());
    pose.local_rotations[Index(Joint::kLeftElbow)] = AxisAngle(-0.5f, Vec3::UnitY());
    pose.local_rotations[Index(Joint::kRightElbow)] = AxisAngle(0.5f, Vec3::UnitY());
    clip::Frame frame = FrameOf(sk, pose);
    const float walk = std::clamp(t / 0.5f, 0.0f, 1.0f);
    const float sit = std::clamp((t - 1.5f) / 0.5f, 0.0f, 1.0f);
    frame.actions = {1.0f - walk, walk * (1.0f - sit), 0, sit, 0};
    frame.contacts = {0.0f, 0.0f, 0.0f, 0.5f + 0.5f * std::sin(phase),
                      0.5f - 0.5f * std::sin(phase)};
    clip.frames.push_back(frame);
  }
  // Goal: the root 1 s ahead (the last frame's beyond the end), at pelvis height.
  for (int i = 0; i < frames; ++i) {
    const clip::Frame& ahead = clip.frames[std::min(i + 30, frames - 1)];
    clip.frames[i].goal.position = ahead.root.translation() + Vec3(0.0f, 0.9f, 0.0f);
    clip.frames[i].goal.forward = ahead.root.linear().col(2);
    clip.frames[i].goal.action = ahead.actions;
  }
  return clip;
}

}  // namespace samp::model::testing
