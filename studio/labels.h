// Labels of a recorded clip as method.md defines them (issue 3): soft action
// weights blended over transitions, contacts from foot height and speed, and
// the goal as the root 1 s ahead while locomoting.
//
// Frames: the clip's world frame (+Y up, metres); velocities from
// consecutive frames times the clip's frame rate. Thread safety: pure
// functions.
#ifndef SAMP_STUDIO_LABELS_H_
#define SAMP_STUDIO_LABELS_H_

#include <optional>
#include <vector>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio {

struct LabelOptions {
  float floor_height = 0.0f;  // [Units: m] world y of the floor
  // A hard action change is blended linearly over this window, centred on
  // the change (a moving average of the one-hot labels), so weights stay in
  // [0, 1] and sum to 1.
  float action_blend_s = 0.5f;  // [Units: s] [Limit: >= 0]
  // A foot touches the floor when the lower of its ankle and ball sole
  // heights (studio/checks.h) is under contact_height and that point moves
  // slower than contact_speed horizontally.
  float contact_height = 0.03f;  // [Units: m]
  float contact_speed = 0.4f;    // [Units: m/s]
  float goal_horizon_s = 1.0f;   // [Units: s] the goal is the root this far ahead
};

// The moving average of the one-hot `hard` actions over action_blend_s
// (clamped at the ends of the clip). Returns one weight vector per frame.
std::vector<clip::ActionWeights> SoftActionWeights(const std::vector<clip::Action>& hard,
                                                   float frame_rate, float blend_s);

// What the synthesiser knows of a frame beyond its joints: contacts with
// furniture, and the interaction goal and target while one is under way.
struct LabelHints {
  bool pelvis_contact = false;
  bool left_wrist_contact = false;
  bool right_wrist_contact = false;
  // When set, the frame's goal (method.md: during an approach or sit, the
  // pelvis pose shortly after first seat contact) instead of the root 1 s
  // ahead.
  std::optional<clip::Goal> goal;
  std::optional<clip::TargetObject> target;
};

// As LabelLocomotion, with per-frame hints (one per frame): pelvis and wrist
// contacts, goal and target from the hints where given.
void LabelClip(const std::vector<clip::Action>& hard, const std::vector<LabelHints>& hints,
               const skeleton::Skeleton& skeleton, const LabelOptions& options, clip::Clip* clip);

// Fills every frame's actions, contacts and goal from its joints and root
// (which must already be set) and the per-frame hard actions (one per
// frame). Contacts: the ankle entries from the feet as above; pelvis and
// wrists are 0 (locomotion touches nothing but the floor). Goal: position
// and forward of the root goal_horizon_s ahead (the last frame's beyond the
// end), its action the soft weights of that frame.
void LabelLocomotion(const std::vector<clip::Action>& hard, const skeleton::Skeleton& skeleton,
                     const LabelOptions& options, clip::Clip* clip);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_LABELS_H_
