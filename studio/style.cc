#include "studio/style.h"

namespace samp::studio {

LocomotionStyle DrawStyle(uint64_t seed) {
  // Mixing the seed first keeps neighbouring seeds (1, 2, 3, ...) unrelated.
  SeededRandom random(seed ^ 0x5a4d505354554449ull);
  LocomotionStyle s;
  // The order of the draws is part of the format of a seed: append new
  // fields at the end, never reorder.
  s.proportions.height = random.Uniform(1.55f, 1.95f);
  s.proportions.leg_ratio = random.Uniform(0.92f, 1.08f);
  s.proportions.arm_ratio = random.Uniform(0.92f, 1.08f);
  s.proportions.torso_ratio = random.Uniform(0.92f, 1.08f);
  s.proportions.shoulder_width_ratio = random.Uniform(0.92f, 1.08f);
  s.proportions.hip_width_ratio = random.Uniform(0.92f, 1.08f);
  s.walk_speed = random.Uniform(0.9f, 1.8f);
  s.run_speed = random.Uniform(2.0f, 3.6f);
  s.cadence_scale = random.Uniform(0.86f, 1.14f);
  s.step_width = random.Uniform(0.06f, 0.14f);
  s.toe_out_deg = random.Uniform(0.0f, 14.0f);
  s.swing_lift = random.Uniform(0.85f, 1.2f);
  s.bob = random.Uniform(0.7f, 1.3f);
  s.sway = random.Uniform(0.6f, 1.4f);
  s.hip_rotation = random.Uniform(0.6f, 1.4f);
  s.trunk_lean_deg = random.Uniform(-2.0f, 8.0f);
  s.head_pitch_deg = random.Uniform(-8.0f, 12.0f);
  s.arm_swing = random.Uniform(0.5f, 1.5f);
  s.arm_abduction_deg = random.Uniform(4.0f, 14.0f);
  s.elbow_walk_deg = random.Uniform(8.0f, 30.0f);
  s.elbow_run_deg = random.Uniform(70.0f, 100.0f);
  s.acceleration = random.Uniform(0.7f, 1.3f);
  s.turn_rate = random.Uniform(0.7f, 1.3f);
  s.idle_shift_period_s = random.Uniform(3.0f, 8.0f);
  s.idle_shift = random.Uniform(0.5f, 1.5f);
  s.breath_period_s = random.Uniform(3.0f, 5.5f);
  s.wander_seed = random.NextBits();
  s.heel_strike_deg = random.Uniform(25.0f, 36.0f);
  s.stance_knee_deg = random.Uniform(5.0f, 14.0f);
  s.swing_knee = random.Uniform(0.8f, 1.2f);
  s.push_off = random.Uniform(0.9f, 1.1f);
  s.run_contact = random.Uniform(0.88f, 1.12f);
  s.left_foot_first = random.Uniform() < 0.5f;
  return s;
}

}  // namespace samp::studio
