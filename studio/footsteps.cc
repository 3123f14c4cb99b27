// Stage 2 of the locomotion pipeline: the gait phase and the footsteps
// (studio/locomotion.h).
#include <algorithm>
#include <cmath>

#include "studio/locomotion.h"
#include "studio/locomotion_internal.h"

namespace samp::studio {
namespace {

using internal::Clamp01;
using internal::FootPlacement;
using internal::kDeg;
using internal::Lerp;
using internal::SampleAt;
using internal::WrapAngle;

// Stepping pauses when the root stays still this long ahead and both feet
// stand within the pause tolerance of where they belong; it resumes when
// the root will move within kStartLead or a foot is off by the (larger)
// start tolerance. The gap between the two keeps it from flickering.
constexpr float kStillAheadSeconds = 0.4f;
constexpr float kStartLeadSeconds = 0.25f;
constexpr float kStillSpeed = 0.03f;   // m/s
constexpr float kStillYawRate = 0.1f;  // rad/s
constexpr float kPauseDistance = 0.03f, kPauseYaw = 6.0f * kDeg;
constexpr float kPlantAt = 0.35f;  // share of the stance where the root is over the plant
// The longest a runner's foot stays down, as a share of the cycle: the
// flight share stays at 0.35 or more for every style, down to the slowest
// run (2 m/s).
constexpr float kMaxRunDuty = 0.27f;
constexpr float kStartDistance = 0.05f, kStartYaw = 10.0f * kDeg;
// Real walking's step length against speed: step / L = 1.132 Fr^0.398,
// fitted to the 28 strides of the CMU walking takes (Fr 0.33-0.50, the
// log residual's sd 0.09; docs/quality.md). [Units: leg lengths]
constexpr float kWalkStepAtUnitFroude = 1.132f;
constexpr float kWalkStepExponent = 0.398f;
constexpr float kSlowestWalkSteps = 1.2f;  // [Units: steps/s]

bool Still(const RootSample& s) {
  return s.speed < kStillSpeed && std::fabs(s.yaw_rate) < kStillYawRate;
}

bool StillOver(const RootMotion& root, size_t from, float seconds) {
  const size_t end =
      std::min(root.samples.size(), from + 1 + static_cast<size_t>(seconds * root.frame_rate));
  for (size_t i = from; i < end; ++i) {
    if (!Still(root.samples[i])) return false;
  }
  return true;
}

bool Near(const Vec2& plant, float plant_yaw, const FootPlacement& home, float distance,
          float yaw) {
  return (plant - home.position).norm() <= distance &&
         std::fabs(WrapAngle(plant_yaw - home.yaw)) <= yaw;
}

struct Foot {
  bool left;
  double offset;  // phase offset of its cycle: 0 left, 0.5 right
  FootState state;
  double lifted_cycle = -1.0;  // the cycle index of its last lift-off
  float liftoff_u = 0.0f;
};

}  // namespace

namespace internal {

FootPlacement HomePlacement(const RootSample& sample, bool left, const LocomotionStyle& style) {
  const float side = left ? 1.0f : -1.0f;
  // Toes turn outward: the left foot toward +yaw (the character's left).
  return FootPlacement{sample.position + side * style.step_width * Left(sample.yaw),
                       sample.yaw + side * style.toe_out_deg * kDeg};
}

GaitTiming TimingAt(const RootSample& sample, const LocomotionStyle& style,
                    const skeleton::Skeleton& skeleton) {
  const float v = sample.speed;
  const float w = sample.run_weight;
  const skeleton::Proportions& p = skeleton.proportions();
  const float leg_scale = p.height / 1.75f * p.leg_ratio;
  const float leg = skeleton.BoneLength(skeleton::Joint::kLeftKnee) +
                    skeleton.BoneLength(skeleton::Joint::kLeftAnkle);
  // Steps per second against speed. Walking, on real gait's relation
  // (docs/quality.md, "Realism: walking on the real speed relation"): a
  // step of kWalkStepAtUnitFroude L Fr^kWalkStepExponent at the Froude
  // number Fr = v / sqrt(g L), so that the step and the cadence scale with
  // the body as real ones do; no slower than kSlowestWalkSteps while
  // starting and stopping. Running, as measured for adult gait: 2.6-2.9.
  const float froude = v / std::sqrt(internal::kGravity * leg);
  const float walk_steps = std::max(
      kSlowestWalkSteps,
      v / (leg * kWalkStepAtUnitFroude * std::pow(std::max(froude, 1e-3f), kWalkStepExponent)));
  const float run_steps = (2.3f + 0.15f * v) / std::sqrt(leg_scale);
  float steps = Lerp(walk_steps, run_steps, w) * style.cadence_scale;
  // Long-legged strides only: a step is at most about a leg length
  // walking and 1.4 leg lengths running (short people step quicker).
  steps = std::max(steps, v / (Lerp(0.95f, 1.4f, w) * leg));
  // Quick small steps while turning, so a planted foot never twists far
  // from the body's heading.
  steps = std::max(steps, 1.5f + 1.0f * std::fabs(sample.yaw_rate));
  const float walk_duty = 0.63f - 0.035f * std::min(v, 1.8f);
  // Running: the foot is down for about a quarter of the cycle, less the
  // faster, longer or shorter by the style's contact, at most kMaxRunDuty
  // (a flight share of 0.4 to 0.55).
  const float run_duty = std::min(
      kMaxRunDuty, std::clamp(0.27f - 0.03f * (v - 2.4f), 0.21f, 0.27f) * style.run_contact);
  // The body travels at most about a leg length over a stance, or the leg
  // could not reach from touchdown to toe-off.
  float duty = Lerp(walk_duty, run_duty, w);
  if (v > 0.1f) duty = std::min(duty, Lerp(1.0f, 0.9f, w) * leg * 0.5f * steps / v);
  // A swinging foot covers a stride (v / cycle frequency) in the swing
  // ((1 - duty) / cycle frequency), peaking at about 1.7 times its mean
  // speed: a fast runner's stance is short enough that the foot stays
  // under 8 m/s, as real feet do.
  duty = std::min(duty, 1.0f - w * 1.7f * v / 7.6f);
  duty = std::max(duty, Lerp(0.25f, 0.18f, w));
  return GaitTiming{0.5f * steps, duty};
}

}  // namespace internal

Footsteps PlanFootsteps(const RootMotion& root, const LocomotionStyle& style,
                        const skeleton::Skeleton& skeleton) {
  Footsteps out;
  const size_t n = root.samples.size();
  if (n == 0) return out;
  out.frames.resize(n);
  const float fps = root.frame_rate;

  std::array<Foot, 2> feet = {Foot{true, 0.0, {}}, Foot{false, 0.5, {}}};
  for (Foot& f : feet) {
    const FootPlacement home = internal::HomePlacement(root.samples[0], f.left, style);
    f.state.plant = home.position;
    f.state.plant_yaw = home.yaw;
  }
  const float leg = skeleton.BoneLength(skeleton::Joint::kLeftKnee) +
                    skeleton.BoneLength(skeleton::Joint::kLeftAnkle);
  // Unwrapped; the left foot lands at integers, the right at halves. At 0
  // the left foot stands and the right one steps first.
  double phase = style.left_foot_first ? 0.5 : 0.0;
  bool paused = true;

  auto feet_near = [&](size_t i, float distance, float yaw) {
    for (const Foot& f : feet) {
      const FootPlacement home = internal::HomePlacement(root.samples[i], f.left, style);
      const Vec2 plant = f.state.planted ? f.state.plant : f.state.next_plant;
      const float plant_yaw = f.state.planted ? f.state.plant_yaw : f.state.next_plant_yaw;
      if (!Near(plant, plant_yaw, home, distance, yaw)) return false;
    }
    return true;
  };

  for (size_t i = 0; i < n; ++i) {
    const RootSample& r = root.samples[i];
    const internal::GaitTiming timing = internal::TimingAt(r, style, skeleton);
    if (paused &&
        (!StillOver(root, i, kStartLeadSeconds) || !feet_near(i, kStartDistance, kStartYaw))) {
      paused = false;
    }
    bool pause_now = false;
    if (!paused) {
      const double next = phase + timing.cycle_frequency / fps;
      const double touchdown = (std::floor(phase * 2.0) + 1.0) / 2.0;
      // Only at a touchdown can both feet be planted (the stance share is
      // over one half while slow), so that is where stepping pauses.
      if (next >= touchdown && StillOver(root, i, kStillAheadSeconds)) {
        phase = touchdown;
        pause_now = true;
      } else {
        phase = next;
      }
    }

    // Touchdowns first, so that a lift-off below sees both feet as they
    // stand on this frame.
    for (Foot& f : feet) {
      FootState& s = f.state;
      if (!s.planted && std::floor(phase + f.offset) > f.lifted_cycle) {
        // The phase wrapped: touchdown on the planned spot.
        s.planted = true;
        s.plant = s.next_plant;
        s.plant_yaw = s.next_plant_yaw;
      }
    }
    for (Foot& f : feet) {
      const double foot_phase = phase + f.offset;
      const double cycle = std::floor(foot_phase);
      const float u = static_cast<float>(foot_phase - cycle);
      FootState& s = f.state;
      // A foot left too far behind the body (while slowing from a run,
      // say) lifts early rather than over-extending the hip; walking only
      // while the other foot stands, unless it is far behind.
      const Foot& other = feet[f.left ? 1 : 0];
      const float behind = (r.position - s.plant).dot(internal::Forward(r.yaw));
      const bool overstretched = (behind > Lerp(0.58f, 0.66f, r.run_weight) * leg &&
                                  (other.state.planted || r.run_weight > 0.5f)) ||
                                 behind > 0.68f * leg;
      if (s.planted && !paused && (u >= timing.duty || overstretched) && cycle > f.lifted_cycle) {
        s.planted = false;
        f.lifted_cycle = cycle;
        f.liftoff_u = u;
      }
      if (s.planted) {
        s.swing_progress = 0.0f;
        s.stance_progress = paused ? 0.0f : Clamp01(u / timing.duty);
      } else {
        const float f_cycle = std::max(timing.cycle_frequency, 1e-3f);
        s.swing_progress = Clamp01((u - f.liftoff_u) / std::max(1e-3f, 1.0f - f.liftoff_u));
        s.stance_progress = 0.0f;
        // Land where the root will be 35 % into the coming stance: the
        // foot lands about 0.35 of the stance travel ahead of the hip and
        // leaves 0.65 behind it, where the raised heel lengthens the leg.
        const float touchdown_frame = static_cast<float>(i) + (1.0f - u) / f_cycle * fps;
        const float mid_stance = touchdown_frame + kPlantAt * timing.duty / f_cycle * fps;
        const FootPlacement target =
            internal::HomePlacement(SampleAt(root, mid_stance), f.left, style);
        s.next_plant = target.position;
        s.next_plant_yaw = target.yaw;
      }
    }
    if (pause_now) {
      // Pause only with both feet where they belong; otherwise keep stepping.
      paused =
          feet_near(i, kPauseDistance, kPauseYaw) && feet[0].state.planted && feet[1].state.planted;
    }

    GaitFrame& g = out.frames[i];
    g.phase = static_cast<float>(phase - std::floor(phase));
    g.duty = timing.duty;
    g.frequency = paused ? 0.0f : timing.cycle_frequency;
    g.stepping = !paused;
    g.left = feet[0].state;
    g.right = feet[1].state;
  }
  return out;
}

}  // namespace samp::studio
