// Small shared pieces of the locomotion stages (root_motion.cc,
// footsteps.cc, synthesize.cc). Not a public contract.
#ifndef SAMP_STUDIO_LOCOMOTION_INTERNAL_H_
#define SAMP_STUDIO_LOCOMOTION_INTERNAL_H_

#include <algorithm>
#include <cmath>
#include <vector>

#include "studio/locomotion.h"

namespace samp::studio::internal {

inline constexpr float kPi = 3.14159265358979f;
inline constexpr float kDeg = kPi / 180.0f;
inline constexpr float kGravity = 9.81f;

inline float Clamp01(float x) { return std::clamp(x, 0.0f, 1.0f); }
inline float SmoothStep(float x) {
  x = Clamp01(x);
  return x * x * (3.0f - 2.0f * x);
}
inline float Lerp(float a, float b, float t) { return a + (b - a) * t; }
// Wraps an angle to (-pi, pi].
inline float WrapAngle(float a) {
  a = std::fmod(a + kPi, 2.0f * kPi);
  if (a <= 0.0f) a += 2.0f * kPi;
  return a - kPi;
}

// The character's forward and left directions on the floor for a yaw.
inline Vec2 Forward(float yaw) { return Vec2(std::sin(yaw), std::cos(yaw)); }
inline Vec2 Left(float yaw) { return Vec2(std::cos(yaw), -std::sin(yaw)); }
inline float YawOf(const Vec2& direction) { return std::atan2(direction.x(), direction.y()); }

// The root sample at a fractional frame index (linear between frames,
// clamped to the motion's ends).
RootSample SampleAt(const RootMotion& root, float frame);

// Where a foot stands when the root is `sample`: the ankle's ground point
// beside the walking line and the foot's heading (toes turned out).
struct FootPlacement {
  Vec2 position;
  float yaw;
};
FootPlacement HomePlacement(const RootSample& sample, bool left, const LocomotionStyle& style);

// Gait timing at a root sample: steps per second and the stance share.
struct GaitTiming {
  float cycle_frequency;  // [Units: cycles/s] two steps per cycle
  float duty;             // stance share of a cycle
};
GaitTiming TimingAt(const RootSample& sample, const LocomotionStyle& style,
                    const skeleton::Skeleton& skeleton);

// A Gaussian blur of a series (edges clamped), sigma in samples.
std::vector<float> Blur(const std::vector<float>& values, float sigma);

}  // namespace samp::studio::internal

#endif  // SAMP_STUDIO_LOCOMOTION_INTERNAL_H_
