// A character's movement style, drawn from a seed: the variety the studio
// records (issue 3: speed, stride, cadence, posture, arm swing, body
// proportions, timing). The same seed always gives the same style, on every
// platform: the draws use our own bit-exact generator, not the standard
// library's distributions (whose results differ between implementations).
//
// Thread safety: value types and pure functions.
#ifndef SAMP_STUDIO_STYLE_H_
#define SAMP_STUDIO_STYLE_H_

#include <cstdint>

#include "core/base/seeded_random.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio {

// The studio draws everything from core/base's SplitMix64 generator.
using base::SeededRandom;

// Ranges are those DrawStyle draws from; every field may be set by hand
// within them.
struct LocomotionStyle {
  skeleton::Proportions proportions;  // height 1.55 .. 1.95, ratios 0.92 .. 1.08
  float walk_speed = 1.3f;            // [Units: m/s] [Limit: 0.9 .. 1.8] cruising walk
  float run_speed = 3.0f;             // [Units: m/s] [Limit: 2.0 .. 3.6] cruising run
  float cadence_scale =
      1.0f;                  // [Limit: 0.86 .. 1.14] step frequency factor (stride = speed / cadence)
  float step_width = 0.10f;  // [Units: m] [Limit: 0.06 .. 0.14] ankle to the walking line
  float toe_out_deg = 7.0f;  // [Units: deg] [Limit: 0 .. 14]
  float swing_lift = 1.0f;   // [Limit: 0.85 .. 1.2] foot clearance factor
  float bob = 1.0f;          // [Limit: 0.7 .. 1.3] pelvis bob factor
  float sway = 1.0f;         // [Limit: 0.6 .. 1.4] pelvis sway factor
  float hip_rotation = 1.0f;       // [Limit: 0.6 .. 1.4] pelvis yaw and list factor
  float trunk_lean_deg = 3.0f;     // [Units: deg] [Limit: -2 .. 8] posture, forward positive
  float head_pitch_deg = 0.0f;     // [Units: deg] [Limit: -8 .. 12] looking down positive
  float arm_swing = 1.0f;          // [Limit: 0.5 .. 1.5] arm swing factor
  float arm_abduction_deg = 8.0f;  // [Units: deg] [Limit: 4 .. 14] arms away from the body
  float elbow_walk_deg = 18.0f;    // [Units: deg] [Limit: 8 .. 30] elbow bend walking
  float elbow_run_deg = 85.0f;     // [Units: deg] [Limit: 70 .. 100] elbow bend running
  float acceleration = 1.0f;       // [Limit: 0.7 .. 1.3] how briskly it starts and stops
  float turn_rate = 1.0f;          // [Limit: 0.7 .. 1.3] how quickly it turns
  // Idle: weight shift period and depth, breathing period, and the seed of
  // the slow head/arm wander.
  float idle_shift_period_s = 5.0f;  // [Units: s] [Limit: 3 .. 8]
  float idle_shift = 1.0f;           // [Limit: 0.5 .. 1.5]
  float breath_period_s = 4.0f;      // [Units: s] [Limit: 3 .. 5.5]
  uint64_t wander_seed = 0;
  // The gait's own build, inside the ranges of real walking: how far the
  // toes are up at heel strike, how bent the knee stays in mid-stance,
  // how far the knee folds in the swing, how hard the foot pushes off, and
  // how long a runner's foot stays down.
  float heel_strike_deg = 30.0f;  // [Units: deg] [Limit: 25 .. 36]
  float stance_knee_deg = 9.0f;   // [Units: deg] [Limit: 5 .. 14]
  float swing_knee = 1.0f;        // [Limit: 0.8 .. 1.2] swing knee fold factor
  float push_off = 1.0f;          // [Limit: 0.9 .. 1.1] heel rise factor at toe-off
  float run_contact = 1.0f;       // [Limit: 0.88 .. 1.12] a runner's ground contact time factor
  // Which foot takes the first step from standing (people differ; drawn
  // even odds).
  bool left_foot_first = false;
};

// The style of `seed`: each field drawn uniformly from its range.
LocomotionStyle DrawStyle(uint64_t seed);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_STYLE_H_
