#include "studio/labels.h"

#include <algorithm>
#include <cmath>

namespace samp::studio {
namespace {

using clip::Action;
using clip::ActionWeights;
using clip::ContactPoint;
using skeleton::Joint;
using skeleton::Vec3;

using geometry::HorizontalDistance;

// Contact of one foot at frame t: the lower of its ankle and ball points is
// near the floor and barely moving.
float FootContact(const clip::Clip& clip, size_t t, Joint ankle, Joint ball,
                  const skeleton::Skeleton& sk, const LabelOptions& options) {
  const auto& p = clip.frames[t].joints.positions;
  const float ankle_sole = p[skeleton::Index(ankle)].y() - sk.ankle_height() - options.floor_height;
  const float ball_sole = p[skeleton::Index(ball)].y() - sk.foot_height() - options.floor_height;
  const Joint lowest = ankle_sole <= ball_sole ? ankle : ball;
  if (std::min(ankle_sole, ball_sole) >= options.contact_height) return 0.0f;
  // Speed from the neighbouring frames (one-sided at the ends).
  const size_t a = t == 0 ? 0 : t - 1;
  const size_t b = std::min(t + 1, clip.frames.size() - 1);
  if (a == b) return 1.0f;
  const float speed = HorizontalDistance(clip.frames[b].joints.positions[skeleton::Index(lowest)],
                                         clip.frames[a].joints.positions[skeleton::Index(lowest)]) *
                      clip.frame_rate / static_cast<float>(b - a);
  return speed < options.contact_speed ? 1.0f : 0.0f;
}

}  // namespace

std::vector<ActionWeights> SoftActionWeights(const std::vector<Action>& hard, float frame_rate,
                                             float blend_s) {
  const int n = static_cast<int>(hard.size());
  const int half = std::max(0, static_cast<int>(std::lround(0.5f * blend_s * frame_rate)));
  std::vector<ActionWeights> soft(hard.size());
  for (int t = 0; t < n; ++t) {
    ActionWeights w = {0, 0, 0, 0, 0};
    for (int k = t - half; k <= t + half; ++k) {
      w[static_cast<int>(hard[std::clamp(k, 0, n - 1)])] += 1.0f;
    }
    for (float& x : w) x /= static_cast<float>(2 * half + 1);
    soft[t] = w;
  }
  return soft;
}

void LabelClip(const std::vector<Action>& hard, const std::vector<LabelHints>& hints,
               const skeleton::Skeleton& sk, const LabelOptions& options, clip::Clip* clip) {
  const std::vector<ActionWeights> soft =
      SoftActionWeights(hard, clip->frame_rate, options.action_blend_s);
  const size_t n = clip->frames.size();
  const size_t horizon =
      static_cast<size_t>(std::lround(options.goal_horizon_s * clip->frame_rate));
  for (size_t t = 0; t < n; ++t) {
    clip::Frame& f = clip->frames[t];
    const LabelHints& hint = hints[t];
    f.actions = soft[t];
    f.contacts = {0, 0, 0, 0, 0};
    f.contacts[static_cast<int>(ContactPoint::kLeftAnkle)] =
        FootContact(*clip, t, Joint::kLeftAnkle, Joint::kLeftFoot, sk, options);
    f.contacts[static_cast<int>(ContactPoint::kRightAnkle)] =
        FootContact(*clip, t, Joint::kRightAnkle, Joint::kRightFoot, sk, options);
    f.contacts[static_cast<int>(ContactPoint::kPelvis)] = hint.pelvis_contact ? 1.0f : 0.0f;
    f.contacts[static_cast<int>(ContactPoint::kLeftWrist)] = hint.left_wrist_contact ? 1.0f : 0.0f;
    f.contacts[static_cast<int>(ContactPoint::kRightWrist)] =
        hint.right_wrist_contact ? 1.0f : 0.0f;
    if (hint.goal.has_value()) {
      f.goal = *hint.goal;
    } else {
      const clip::Frame& ahead = clip->frames[std::min(t + horizon, n - 1)];
      f.goal.position = ahead.root.translation();
      f.goal.forward = ahead.root.linear() * Vec3::UnitZ();
      f.goal.action = soft[std::min(t + horizon, n - 1)];
    }
    f.target = hint.target;
  }
}

void LabelLocomotion(const std::vector<Action>& hard, const skeleton::Skeleton& sk,
                     const LabelOptions& options, clip::Clip* clip) {
  LabelClip(hard, std::vector<LabelHints>(clip->frames.size()), sk, options, clip);
}

}  // namespace samp::studio
