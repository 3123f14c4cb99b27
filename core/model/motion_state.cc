#include "core/model/motion_state.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "absl/strings/str_cat.h"
#include "core/base/status_macros.h"

namespace samp::model {
namespace {

using L = FeatureLayout;
using skeleton::kJointCount;

void RequireSize(size_t size, int expected) {
  if (size != static_cast<size_t>(expected)) std::abort();
}

// Points and directions between the world and a frame. Written as
// R^T (p - t) rather than through Isometry::inverse() so that a point on the
// frame's vertical axis (the pelvis above its own root) gets exactly zero x
// and z: those features are then exactly constant in the data.
Vec3 ToLocalPoint(const Rigid& frame, const Vec3& p) {
  return frame.linear().transpose() * (p - frame.translation());
}
Vec3 ToLocalDirection(const Rigid& frame, const Vec3& d) { return frame.linear().transpose() * d; }
Vec3 ToWorldPoint(const Rigid& frame, const Vec3& p) {
  return frame.linear() * p + frame.translation();
}
Vec3 ToWorldDirection(const Rigid& frame, const Vec3& d) { return frame.linear() * d; }

void Put3(const Vec3& v, float* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}
Vec3 Get3(const float* in) { return Vec3(in[0], in[1], in[2]); }
void PutXz(const Vec3& v, float* out) {
  out[0] = v.x();
  out[1] = v.z();
}
Vec3 GetXz(const float* in) { return Vec3(in[0], 0.0f, in[1]); }

Vec3 Forward(const Rigid& frame) { return frame.linear().col(2); }

// A frame on the floor at `position` whose +Z is `forward` made horizontal;
// RootFrame's column construction, so clip roots round-trip bit for bit.
Rigid HorizontalFrame(const Vec3& position, Vec3 forward) {
  forward.y() = 0.0f;
  const float n = forward.allFinite() ? forward.norm() : 0.0f;
  forward = n < 1e-6f ? Vec3::UnitZ() : Vec3(forward / n);
  Rigid frame = Rigid::Identity();
  frame.linear().col(0) = Vec3::UnitY().cross(forward);
  frame.linear().col(1) = Vec3::UnitY();
  frame.linear().col(2) = forward;
  frame.translation() = position;
  return frame;
}

Vec3 UnitOr(const Vec3& v, const Vec3& fallback) {
  const float n = v.allFinite() ? v.norm() : 0.0f;
  return n < 1e-6f ? fallback : Vec3(v / n);
}

void PutActions(const clip::ActionWeights& a, float* out) { std::copy(a.begin(), a.end(), out); }
clip::ActionWeights GetActions(const float* in) {
  clip::ActionWeights a;
  std::copy(in, in + L::kActions, a.begin());
  return a;
}

// The root of trajectory sample k of `features` in world coordinates.
TrajectorySample DecodeTrajectorySample(const float* features, int k, const Rigid& root) {
  const float* s = features + L::kTrajectory.At(k);
  TrajectorySample out;
  out.position = ToWorldPoint(root, GetXz(s + L::kTrajectoryPosition));
  out.position.y() = root.translation().y();
  out.direction = UnitOr(ToWorldDirection(root, GetXz(s + L::kTrajectoryDirection)), Forward(root));
  out.actions = GetActions(s + L::kTrajectoryActions);
  return out;
}

constexpr float kSamplesPerSecond = static_cast<float>(L::kFrameRate) / L::kFramesPerSample;

int ClampFrame(long long f, size_t count) {
  return static_cast<int>(std::clamp<long long>(f, 0, static_cast<long long>(count) - 1));
}

}  // namespace

Rigid TrajectoryFrame(const TrajectorySample& sample) {
  return HorizontalFrame(sample.position, sample.direction);
}

Rigid GoalFrame(const clip::Goal& goal, const Rigid& fallback) {
  Vec3 heading(goal.forward.x(), 0.0f, goal.forward.z());
  if (!heading.allFinite() || heading.norm() < 1e-3f) heading = Forward(fallback);
  return HorizontalFrame(goal.position, heading);
}

void EncodeState(const MotionState& state, const Rigid& root, absl::Span<float> out) {
  RequireSize(out.size(), L::kMotionSize);
  float* x = out.data();

  for (int j = 0; j < kJointCount; ++j) {
    float* p = x + L::kPose.At(j);
    const skeleton::AxisPair axes = skeleton::AxesFromRotation(state.pose.rotations[j]);
    Put3(ToLocalPoint(root, state.pose.positions[j]), p + L::kPosePosition);
    Put3(ToLocalDirection(root, axes.forward), p + L::kPoseForward);
    Put3(ToLocalDirection(root, axes.up), p + L::kPoseUp);
    Put3(ToLocalDirection(root, state.velocities[j]), p + L::kPoseVelocity);
  }

  const Rigid future_root = TrajectoryFrame(state.trajectory[L::kFutureSample]);
  for (int j = 0; j < kJointCount; ++j) {
    Put3(ToLocalPoint(future_root, state.future_positions[j]), x + L::kFuturePose.At(j));
  }

  for (int k = 0; k < L::kWindowSamples; ++k) {
    const TrajectorySample& s = state.trajectory[k];
    float* t = x + L::kTrajectory.At(k);
    PutXz(ToLocalPoint(root, s.position), t + L::kTrajectoryPosition);
    PutXz(ToLocalDirection(root, s.direction), t + L::kTrajectoryDirection);
    PutActions(s.actions, t + L::kTrajectoryActions);
  }

  std::copy(state.contacts.begin(), state.contacts.end(), x + L::kContactBlock.offset);

  const Rigid goal_frame = GoalFrame(state.goals[L::kCurrentSample], root);
  for (int k = 0; k < L::kWindowSamples; ++k) {
    const TrajectorySample& s = state.trajectory[k];
    float* g = x + L::kGoalTrajectory.At(k);
    PutXz(ToLocalPoint(goal_frame, s.position), g + L::kGoalTrajectoryPosition);
    PutXz(ToLocalDirection(goal_frame, s.direction), g + L::kGoalTrajectoryDirection);
  }

  for (int k = 0; k < L::kWindowSamples; ++k) {
    const clip::Goal& goal = state.goals[k];
    float* g = x + L::kGoal.At(k);
    Put3(ToLocalPoint(root, goal.position), g + L::kGoalPosition);
    Put3(ToLocalDirection(root, goal.forward), g + L::kGoalForward);
    PutActions(goal.action, g + L::kGoalActions);
  }
}

MotionFeatures EncodeState(const MotionState& state, const Rigid& reference_root) {
  MotionFeatures out;
  EncodeState(state, reference_root, absl::MakeSpan(out));
  return out;
}

MotionState DecodeState(absl::Span<const float> features, const Rigid& root) {
  RequireSize(features.size(), L::kMotionSize);
  const float* x = features.data();
  MotionState state;

  for (int j = 0; j < kJointCount; ++j) {
    const float* p = x + L::kPose.At(j);
    state.pose.positions[j] = ToWorldPoint(root, Get3(p + L::kPosePosition));
    state.pose.rotations[j] =
        skeleton::RotationFromAxes(ToWorldDirection(root, Get3(p + L::kPoseForward)),
                                   ToWorldDirection(root, Get3(p + L::kPoseUp)));
    state.velocities[j] = ToWorldDirection(root, Get3(p + L::kPoseVelocity));
  }

  for (int k = 0; k < L::kWindowSamples; ++k) {
    state.trajectory[k] = DecodeTrajectorySample(x, k, root);
  }

  const Rigid future_root = TrajectoryFrame(state.trajectory[L::kFutureSample]);
  for (int j = 0; j < kJointCount; ++j) {
    state.future_positions[j] = ToWorldPoint(future_root, Get3(x + L::kFuturePose.At(j)));
  }

  std::copy(x + L::kContactBlock.offset, x + L::kContactBlock.end(), state.contacts.begin());

  for (int k = 0; k < L::kWindowSamples; ++k) {
    const float* g = x + L::kGoal.At(k);
    clip::Goal& goal = state.goals[k];
    goal.position = ToWorldPoint(root, Get3(g + L::kGoalPosition));
    goal.forward = UnitOr(ToWorldDirection(root, Get3(g + L::kGoalForward)), Forward(root));
    goal.action = GetActions(g + L::kGoalActions);
  }
  return state;
}

Trajectory DecodeGoalTrajectory(absl::Span<const float> features, const Rigid& goal_frame) {
  RequireSize(features.size(), L::kMotionSize);
  const float* x = features.data();
  Trajectory out;
  for (int k = 0; k < L::kWindowSamples; ++k) {
    const float* g = x + L::kGoalTrajectory.At(k);
    TrajectorySample& s = out[k];
    s.position = ToWorldPoint(goal_frame, GetXz(g + L::kGoalTrajectoryPosition));
    s.position.y() = goal_frame.translation().y();
    s.direction = UnitOr(ToWorldDirection(goal_frame, GetXz(g + L::kGoalTrajectoryDirection)),
                         Forward(goal_frame));
    s.actions = GetActions(x + L::kTrajectory.At(k, L::kTrajectoryActions));
  }
  return out;
}

Rigid TrajectoryRoot(absl::Span<const float> features, int sample) {
  RequireSize(features.size(), L::kMotionSize);
  if (sample < 0 || sample >= L::kWindowSamples) std::abort();
  return TrajectoryFrame(DecodeTrajectorySample(features.data(), sample, Rigid::Identity()));
}

void ChangeReferenceRoot(absl::Span<const float> in, const Rigid& from, const Rigid& to,
                         absl::Span<float> out) {
  RequireSize(out.size(), L::kMotionSize);
  EncodeState(DecodeState(in, from), to, out);
}

void ReexpressPrediction(absl::Span<const float> y_predicted,
                         absl::Span<const float> y_ground_truth, absl::Span<float> x_next) {
  RequireSize(y_ground_truth.size(), L::kMotionSize);
  RequireSize(x_next.size(), L::kMotionSize);
  // Work in the current root's own frame: the dataset holds only
  // root-relative vectors, and the result does not depend on where that
  // root is in the world.
  const Rigid current = Rigid::Identity();
  MotionState state = DecodeState(y_predicted, current);
  const MotionState truth = DecodeState(y_ground_truth, current);
  state.goals = truth.goals;
  EncodeState(state, TrajectoryFrame(state.trajectory[L::kCurrentSample]), x_next);
}

void ReexpressInteraction(absl::Span<const float> in, const Rigid& from, const Rigid& to,
                          absl::Span<float> out) {
  RequireSize(in.size(), L::kInteractionSize);
  RequireSize(out.size(), L::kInteractionSize);
  // Local-to-local in one matrix: to^-1 * from.
  const Eigen::Matrix3f r = to.linear().transpose() * from.linear();
  const Vec3 t = to.linear().transpose() * (from.translation() - to.translation());
  for (int c = 0; c < L::kGridCells; ++c) {
    const int i = L::kInteraction.At(c);
    const Vec3 p = r * Get3(in.data() + i + L::kCellCentre) + t;
    const float occupancy = in[i + L::kCellOccupancy];
    Put3(p, out.data() + i + L::kCellCentre);
    out[i + L::kCellOccupancy] = occupancy;
  }
}

void FillEmptyInteraction(absl::Span<float> out) {
  RequireSize(out.size(), L::kInteractionSize);
  std::fill(out.begin(), out.end(), 0.0f);
}

absl::StatusOr<MotionState> StateFromClip(const clip::Clip& clip, size_t frame) {
  const size_t n = clip.frames.size();
  if (frame >= n) {
    return absl::OutOfRangeError(
        absl::StrCat("clip \"", clip.sequence_id, "\": frame ", frame, " of ", n, " frames"));
  }
  // Frames between window samples at this clip's rate (5 at 30 fps).
  const float per_sample = clip.frame_rate / kSamplesPerSecond;
  const long long step = clip.frame_rate > 0.0f && clip.frame_rate <= clip::kMaxFrameRate
                             ? std::lround(per_sample)
                             : 0;
  if (step < 1 || std::fabs(per_sample - static_cast<float>(step)) > 1e-3f) {
    return absl::InvalidArgumentError(absl::StrCat(
        "clip.frame_rate: must be a multiple of 6 Hz (the window samples are 1/6 s apart), got ",
        clip.frame_rate));
  }

  const clip::Frame& now = clip.frames[frame];
  MotionState state;
  state.pose = now.joints;
  if (n > 1) {
    const size_t a = frame > 0 ? frame - 1 : 0;
    const size_t b = frame > 0 ? frame : 1;
    for (int j = 0; j < kJointCount; ++j) {
      state.velocities[j] =
          (clip.frames[b].joints.positions[j] - clip.frames[a].joints.positions[j]) *
          clip.frame_rate;
    }
  } else {
    state.velocities.fill(Vec3::Zero());
  }

  for (int k = 0; k < L::kWindowSamples; ++k) {
    const long long offset = static_cast<long long>(k - L::kCurrentSample) * step;
    const clip::Frame& f = clip.frames[ClampFrame(static_cast<long long>(frame) + offset, n)];
    TrajectorySample& s = state.trajectory[k];
    s.position = f.root.translation();
    s.direction = Forward(f.root);
    s.actions = f.actions;
    state.goals[k] = f.goal;
  }
  const long long future =
      static_cast<long long>(frame) + (L::kFutureSample - L::kCurrentSample) * step;
  state.future_positions = clip.frames[ClampFrame(future, n)].joints.positions;
  state.contacts = now.contacts;
  return state;
}

absl::Status EncodeTrainingPair(const clip::Clip& clip, size_t t, absl::Span<float> x,
                                absl::Span<float> y) {
  if (x.size() != static_cast<size_t>(L::kMotionSize) ||
      y.size() != static_cast<size_t>(L::kMotionSize)) {
    return absl::InvalidArgumentError(absl::StrCat("training pair: x and y must have ",
                                                   L::kMotionSize, " floats, got ", x.size(),
                                                   " and ", y.size()));
  }
  if (t + 1 >= clip.frames.size()) {
    return absl::OutOfRangeError(absl::StrCat("clip \"", clip.sequence_id, "\": frame ", t,
                                              " has no next frame (", clip.frames.size(),
                                              " frames)"));
  }
  SAMP_ASSIGN_OR_RETURN(const MotionState current, StateFromClip(clip, t));
  SAMP_ASSIGN_OR_RETURN(const MotionState next, StateFromClip(clip, t + 1));
  const Rigid& root = clip.frames[t].root;
  EncodeState(current, root, x);
  EncodeState(next, root, y);
  return absl::OkStatus();
}

void EncodeGoalNetGoal(const Vec3& position, const Vec3& forward, const Rigid& object_frame,
                       absl::Span<float> out) {
  RequireSize(out.size(), L::kGoalNetGoalSize);
  Put3(ToLocalPoint(object_frame, position), out.data() + L::kGoalNetPosition);
  Put3(ToLocalDirection(object_frame, forward), out.data() + L::kGoalNetForward);
}

GoalPose DecodeGoalNetGoal(absl::Span<const float> goal, const Rigid& object_frame) {
  RequireSize(goal.size(), L::kGoalNetGoalSize);
  GoalPose out;
  out.position = ToWorldPoint(object_frame, Get3(goal.data() + L::kGoalNetPosition));
  out.forward = UnitOr(ToWorldDirection(object_frame, Get3(goal.data() + L::kGoalNetForward)),
                       Forward(object_frame));
  return out;
}

}  // namespace samp::model
