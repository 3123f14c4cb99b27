#include "studio/checks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "absl/strings/str_cat.h"

namespace samp::studio {
namespace {

using clip::Clip;
using skeleton::Joint;
using skeleton::Skeleton;
using skeleton::Vec3;

constexpr Joint kFeet[] = {Joint::kLeftFoot, Joint::kRightFoot};
constexpr Joint kAnkles[] = {Joint::kLeftAnkle, Joint::kRightAnkle};

float SoleHeight(const Vec3& joint_position, float rest_height, float floor_height) {
  return joint_position.y() - rest_height - floor_height;
}

const Vec3& PositionOf(const clip::Frame& frame, Joint joint) {
  return frame.joints.positions[skeleton::Index(joint)];
}

}  // namespace

double FootSkating::Share() const {
  if (frames_with_velocity == 0) return 0.0;
  return static_cast<double>(skating_frames) / static_cast<double>(frames_with_velocity);
}

FootSkating MeasureFootSkating(const Clip& clip, const Skeleton& skeleton,
                               const CheckOptions& options) {
  FootSkating result;
  for (size_t t = 1; t < clip.frames.size(); ++t) {
    ++result.frames_with_velocity;
    bool skating = false;
    for (Joint foot : kFeet) {
      const Vec3& now = PositionOf(clip.frames[t], foot);
      const Vec3& before = PositionOf(clip.frames[t - 1], foot);
      const float sole = SoleHeight(now, skeleton.foot_height(), options.floor_height);
      const double dx = static_cast<double>(now.x()) - before.x();
      const double dz = static_cast<double>(now.z()) - before.z();
      const double speed = std::sqrt(dx * dx + dz * dz) * clip.frame_rate;
      if (sole < options.skate_max_sole_height && speed > options.skate_min_speed) skating = true;
    }
    if (skating) ++result.skating_frames;
  }
  return result;
}

BoneLengthError MeasureBoneLengthError(const Clip& clip, const Skeleton& skeleton) {
  BoneLengthError result;
  for (size_t t = 0; t < clip.frames.size(); ++t) {
    const double error = skeleton::MaxBoneLengthError(skeleton, clip.frames[t].joints.positions);
    if (result.worst_frame < 0 || error > result.max_error_m) {
      result.max_error_m = error;
      result.worst_frame = static_cast<int64_t>(t);
    }
  }
  return result;
}

FeetBelowFloor MeasureFeetBelowFloor(const Clip& clip, const Skeleton& skeleton,
                                     const CheckOptions& options) {
  FeetBelowFloor result;
  for (size_t t = 0; t < clip.frames.size(); ++t) {
    const clip::Frame& frame = clip.frames[t];
    float lowest = 0.0f;
    for (Joint foot : kFeet) {
      lowest = std::min(lowest, SoleHeight(PositionOf(frame, foot), skeleton.foot_height(),
                                           options.floor_height));
    }
    for (Joint ankle : kAnkles) {
      lowest = std::min(lowest, SoleHeight(PositionOf(frame, ankle), skeleton.ankle_height(),
                                           options.floor_height));
    }
    const double depth = -static_cast<double>(lowest);
    if (depth > result.deepest_m) {
      result.deepest_m = depth;
      result.deepest_frame = static_cast<int64_t>(t);
    }
    if (depth > options.below_floor_tolerance) ++result.frames_beyond_tolerance;
  }
  return result;
}

JointLimitViolations MeasureJointLimitViolations(const Clip& clip, const CheckOptions& options) {
  JointLimitViolations result;
  for (size_t t = 0; t < clip.frames.size(); ++t) {
    const skeleton::Pose local = skeleton::ToLocal(clip.frames[t].joints);
    for (Joint joint : skeleton::AllJoints()) {
      if (joint == Joint::kPelvis) continue;
      const double violation =
          skeleton::LimitViolation(joint, local.local_rotations[skeleton::Index(joint)]);
      if (violation > options.limit_tolerance_deg) ++result.violations;
      if (violation > result.worst_deg) {
        result.worst_deg = violation;
        result.worst_frame = static_cast<int64_t>(t);
        result.worst_joint = joint;
      }
    }
  }
  return result;
}

PelvisJerk MeasurePelvisJerk(const Clip& clip) {
  PelvisJerk result;
  const double rate3 = std::pow(static_cast<double>(clip.frame_rate), 3);
  double sum = 0.0;
  for (size_t t = 0; t + 3 < clip.frames.size(); ++t) {
    // Doubles: the third difference cancels most of the position's digits.
    Eigen::Vector3d p[4];
    for (int k = 0; k < 4; ++k) {
      p[k] = PositionOf(clip.frames[t + k], Joint::kPelvis).cast<double>();
    }
    const double jerk = ((p[3] - 3.0 * p[2] + 3.0 * p[1] - p[0]) * rate3).norm();
    sum += jerk;
    result.max = std::max(result.max, jerk);
    ++result.samples;
  }
  if (result.samples > 0) result.mean = sum / static_cast<double>(result.samples);
  return result;
}

absl::StatusOr<ClipReport> CheckClip(const Clip& clip, const CheckOptions& options) {
  if (!(clip.frame_rate > 0.0f && clip.frame_rate <= clip::kMaxFrameRate)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "clip.frame_rate: must be in (0, ", clip::kMaxFrameRate, "], got ", clip.frame_rate));
  }
  absl::StatusOr<Skeleton> skeleton = Skeleton::Create(clip.proportions);
  if (!skeleton.ok()) return skeleton.status();
  ClipReport report;
  report.frames = static_cast<int64_t>(clip.frames.size());
  report.skating = MeasureFootSkating(clip, *skeleton, options);
  report.bones = MeasureBoneLengthError(clip, *skeleton);
  report.below_floor = MeasureFeetBelowFloor(clip, *skeleton, options);
  report.limits = MeasureJointLimitViolations(clip, options);
  report.jerk = MeasurePelvisJerk(clip);
  report.goals = MeasureGoalReached(clip, options);
  return report;
}

GoalReached MeasureGoalReached(const Clip& clip, const CheckOptions& options) {
  GoalReached result;
  const size_t n = clip.frames.size();
  const int sit = static_cast<int>(clip::Action::kSit);
  const int lie = static_cast<int>(clip::Action::kLieDown);
  // Seated or lying on an object toward a goal asking for that action
  // (sitting on a bed's edge on the way to lying is not it).
  auto engaged = [&](size_t t) {
    const clip::Frame& f = clip.frames[t];
    return f.contacts[static_cast<int>(clip::ContactPoint::kPelvis)] == 1.0f &&
           ((f.actions[sit] == 1.0f && f.goal.action[sit] == 1.0f) ||
            (f.actions[lie] == 1.0f && f.goal.action[lie] == 1.0f));
  };
  const size_t hold = std::max<size_t>(1, static_cast<size_t>(std::lround(0.5f * clip.frame_rate)));
  for (size_t begin = 0; begin < n;) {
    if (!engaged(begin)) {
      ++begin;
      continue;
    }
    const geometry::Vec3 goal = clip.frames[begin].goal.position;
    size_t end = begin;
    while (end < n && engaged(end) && clip.frames[end].goal.position.isApprox(goal, 1e-4f)) ++end;
    size_t streak = 0, best_streak = 0;
    double closest = 1e9, closest_angle = 180.0;
    for (size_t t = begin; t < end; ++t) {
      const clip::Frame& f = clip.frames[t];
      const geometry::Vec3& pelvis = f.joints.positions[skeleton::Index(skeleton::Joint::kPelvis)];
      geometry::Vec3 facing = f.root.linear() * geometry::Vec3::UnitZ();
      if (f.actions[lie] == 1.0f) {
        facing = f.joints.positions[skeleton::Index(skeleton::Joint::kHead)] - pelvis;
      }
      const geometry::Vec2 a(facing.x(), facing.z());
      const geometry::Vec2 b(f.goal.forward.x(), f.goal.forward.z());
      const double cosine = a.norm() > 0 && b.norm() > 0
                                ? static_cast<double>(a.normalized().dot(b.normalized()))
                                : -1.0;
      const double angle = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / 3.14159265358979;
      const double distance = (pelvis - f.goal.position).norm();
      if (distance < closest) {
        closest = distance;
        closest_angle = angle;
      }
      const bool on_goal = distance <= options.goal_distance_m && angle <= options.goal_angle_deg;
      streak = on_goal ? streak + 1 : 0;
      best_streak = std::max(best_streak, streak);
    }
    ++result.interactions;
    if (best_streak >= std::min(hold, end - begin)) ++result.reached;
    result.worst_distance_m = std::max(result.worst_distance_m, closest);
    result.worst_angle_deg = std::max(result.worst_angle_deg, closest_angle);
    begin = end;
  }
  return result;
}

ClipReport CombineReports(const std::vector<ClipReport>& reports) {
  ClipReport all;
  double jerk_sum = 0.0;
  for (const ClipReport& r : reports) {
    all.frames += r.frames;
    all.skating.skating_frames += r.skating.skating_frames;
    all.skating.frames_with_velocity += r.skating.frames_with_velocity;
    all.bones.max_error_m = std::max(all.bones.max_error_m, r.bones.max_error_m);
    all.below_floor.frames_beyond_tolerance += r.below_floor.frames_beyond_tolerance;
    all.below_floor.deepest_m = std::max(all.below_floor.deepest_m, r.below_floor.deepest_m);
    all.limits.violations += r.limits.violations;
    if (r.limits.worst_deg > all.limits.worst_deg) {
      all.limits.worst_deg = r.limits.worst_deg;
      all.limits.worst_joint = r.limits.worst_joint;
    }
    all.goals.interactions += r.goals.interactions;
    all.goals.reached += r.goals.reached;
    all.goals.worst_distance_m = std::max(all.goals.worst_distance_m, r.goals.worst_distance_m);
    all.goals.worst_angle_deg = std::max(all.goals.worst_angle_deg, r.goals.worst_angle_deg);
    jerk_sum += r.jerk.mean * static_cast<double>(r.jerk.samples);
    all.jerk.samples += r.jerk.samples;
    all.jerk.max = std::max(all.jerk.max, r.jerk.max);
  }
  if (all.jerk.samples > 0) all.jerk.mean = jerk_sum / static_cast<double>(all.jerk.samples);
  return all;
}

PoseFeatures LocalPoseFeatures(const Clip& clip, size_t t, float floor_height) {
  const clip::Frame& frame = clip.frames[t];
  const geometry::Rigid root = skeleton::RootFrame(frame.joints, floor_height);
  const geometry::Rigid to_root = root.inverse();
  const Eigen::Matrix3f to_root_rotation = to_root.linear();
  // Frame 0 borrows frame 1's difference so every frame has a velocity.
  const size_t later = t > 0 ? t : std::min<size_t>(1, clip.frames.size() - 1);
  const size_t earlier = t > 0 ? t - 1 : 0;
  PoseFeatures features;
  for (Joint joint : skeleton::AllJoints()) {
    const int j = skeleton::Index(joint);
    const Vec3 position = to_root * frame.joints.positions[j];
    const skeleton::AxisPair axes = skeleton::AxesFromRotation(frame.joints.rotations[j]);
    const Vec3 forward = to_root_rotation * axes.forward;
    const Vec3 up = to_root_rotation * axes.up;
    const Vec3 velocity =
        to_root_rotation *
        ((clip.frames[later].joints.positions[j] - clip.frames[earlier].joints.positions[j]) *
         clip.frame_rate);
    const Vec3* blocks[] = {&position, &forward, &up, &velocity};
    for (int b = 0; b < 4; ++b) {
      for (int k = 0; k < 3; ++k) features[j * 12 + b * 3 + k] = (*blocks[b])[k];
    }
  }
  return features;
}

absl::StatusOr<Diversity> MeasureDiversity(const std::vector<const Clip*>& clips,
                                           const CheckOptions& options) {
  if (clips.size() < 2) {
    return absl::InvalidArgumentError(
        absl::StrCat("clips: diversity needs at least 2 clips, got ", clips.size()));
  }
  size_t common = clip::kMaxFrames;
  for (size_t i = 0; i < clips.size(); ++i) {
    if (clips[i] == nullptr || clips[i]->frames.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("clips[", i, "]: null or no frames"));
    }
    if (clips[i]->frame_rate != clips[0]->frame_rate) {
      return absl::InvalidArgumentError(absl::StrCat("clips[", i,
                                                     "].frame_rate: ", clips[i]->frame_rate,
                                                     " differs from ", clips[0]->frame_rate));
    }
    common = std::min(common, clips[i]->frames.size());
  }
  const size_t n = clips.size();
  std::vector<PoseFeatures> x(n);
  double sum_over_frames = 0.0;
  for (size_t t = 0; t < common; ++t) {
    for (size_t i = 0; i < n; ++i) x[i] = LocalPoseFeatures(*clips[i], t, options.floor_height);
    double pair_sum = 0.0;
    // ||x_i - x_j|| is symmetric: each unordered pair stands for two terms.
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        double squared = 0.0;
        for (int k = 0; k < kPoseFeatureSize; ++k) {
          const double d = static_cast<double>(x[i][k]) - x[j][k];
          squared += d * d;
        }
        pair_sum += 2.0 * std::sqrt(squared);
      }
    }
    sum_over_frames += pair_sum / static_cast<double>(n * (n - 1));
  }
  Diversity result;
  result.clips = static_cast<int64_t>(n);
  result.common_frames = static_cast<int64_t>(common);
  result.apd = sum_over_frames / static_cast<double>(common);
  return result;
}

}  // namespace samp::studio
