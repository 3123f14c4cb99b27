// Body-versus-scene penetration of recorded clips (issue 4: "no body part
// inside the furniture beyond a small tolerance, measured"): the body is a
// set of capsules along its bones, and a frame penetrates when some
// capsule reaches deeper into the scene's geometry than its tolerance.
//
// Depth of a capsule: its axis is sampled every `sample_spacing` metres;
// at a sample point p with radius r the capsule reaches
//   r + PenetrationDepth(p)   if the scene's occupancy says p is inside,
//   r - SurfaceDistance(p)    otherwise
// into the geometry (negative: clear of it). Scene::PenetrationDepth only
// reports points of interior occupancy cells (more than ~0.87 cells from
// every surface), so an axis point that lies inside a solid but within that
// band of its surface is measured as outside, r - d instead of r + d: the
// depth is then underestimated by 2 d, but a capsule whose axis enters a
// solid is still caught (its samples near the surface give r - d > 0) and
// one that is clear of everything is never reported. The floor takes no
// part (Scene excludes FLOOR objects), so feet standing on it do not count.
//
// The capsule table (radii for a 1.75 m body, scaled by height / 1.75):
//   pelvis -> hips                 0.07  pelvis girdle
//   hip -> knee                    0.075 -> 0.05  thigh (tapering to the knee)
//   knee -> ankle                  0.05 -> 0.035  shin (calf to ankle)
//   ankle -> foot                  0.04  foot
//   pelvis -> spine1 -> spine2 -> spine3   0.12  lower and upper torso
//   spine3 -> neck                 0.08  upper chest into the neck
//   spine3 -> collar               0.06  collar
//   collar -> shoulder             0.05  shoulder
//   shoulder -> elbow              0.045 upper arm
//   elbow -> wrist                 0.04 -> 0.03  forearm (and hand)
//   neck -> head                   0.05  neck
//   head                           0.10  sphere about the head joint
// The radii are those of a slim adult's flesh: the seated pelvis goal is
// 0.1 m above the seat and the hips 0.05 below the pelvis, so sitting
// rests the girdle and thighs about 2 cm deep on the seat.
//
// Contacts: the body rests ON the furniture while seated or lying, with
// soft tissue and cushions giving way; those capsules are allowed
// `contact_tolerance` instead of `tolerance`, by the clip's labels:
// - pelvis contact (> 0.5): the girdle, thighs and torso (the back may
//   rest against a backrest);
// - lying (kLieDown weight > 0.5 with pelvis contact): every capsule;
// - a wrist contact: that forearm; an ankle contact with the ankle more
//   than 0.15 m above the floor (a foot on a rung): that foot and shin.
//
// Thread safety: pure functions; the scene is only queried (thread-safe).
#ifndef SAMP_STUDIO_PENETRATION_H_
#define SAMP_STUDIO_PENETRATION_H_

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/clip/clip.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"

namespace samp::studio {

// Which body part a capsule models; sets its contact rule above.
enum class BodyPart {
  kGirdle,
  kThigh,
  kShin,
  kFoot,
  kTorso,
  kChest,
  kCollar,
  kShoulder,
  kUpperArm,
  kForearm,
  kNeck,
  kHead,
};

// One capsule: the segment between two joints (equal for a sphere), its
// radius tapering linearly from `radius` at `from` to `end_radius` at `to`.
struct BodyCapsule {
  skeleton::Joint from = skeleton::Joint::kPelvis;
  skeleton::Joint to = skeleton::Joint::kPelvis;
  BodyPart part = BodyPart::kTorso;
  float radius = 0.0f;  // [Units: m] for a 1.75 m body
  // [Units: m] at `to`; negative (the default): the same as `radius`.
  float end_radius = -1.0f;
  float EndRadius() const { return end_radius < 0.0f ? radius : end_radius; }
};

inline constexpr int kBodyCapsuleCount = 22;
// The table above, left before right; the index is the capsule id reports use.
const std::array<BodyCapsule, kBodyCapsuleCount>& BodyCapsules();
// "left_thigh", "head", ... for reports.
std::string CapsuleName(int capsule);

struct PenetrationOptions {
  // Depth a capsule may reach into geometry before its frame counts.
  float tolerance = 0.01f;          // [Units: m] [Limit: 0 .. 0.2]
  float contact_tolerance = 0.03f;  // [Units: m] [Limit: 0 .. 0.2] resting capsules
  // false: every capsule gets `tolerance`, contacts or not.
  bool allow_contacts = true;
  float sample_spacing = 0.05f;  // [Units: m] [Limit: 0.005 .. 0.5] along each axis
};

// Errors: InvalidArgument naming the field ("penetration_options.tolerance:
// must be in [0, 0.2], got -1").
absl::Status ValidatePenetrationOptions(const PenetrationOptions& options);

// The deepest capsule (by depth beyond its tolerance) of a clip or pool.
struct WorstPenetration {
  float depth = 0.0f;      // [Units: m] how far the capsule reaches in (> 0)
  float tolerance = 0.0f;  // [Units: m] the tolerance it had
  int capsule = -1;        // into BodyCapsules(); -1: nothing touched geometry
  size_t frame = 0;
  size_t clip = 0;  // pooled results only: index of the clip
};

// The targets (issue 4). Penetration: the paper's figure for its model with
// path planning in a cluttered scene (method.md); recorded data is what the
// model learns from and should be at least that clean.
inline constexpr double kMaxPenetratingShare = 0.038;
// A generated dataset (issue 18) is held to more: at most 3 % of all its
// frames, and at most 5 % of the frames of the clips on any one category
// of furniture (chairs, sofas, beds, ...), so that no kind of seat is
// learned from poor examples behind a good average.
inline constexpr double kMaxDatasetPenetratingShare = 0.03;
inline constexpr double kMaxCategoryPenetratingShare = 0.05;
// Contacts: every label should sit on geometry; the 1 % slack is for hands
// that rest on a cushion's rounded edge, beyond the surface distance the
// check allows.
inline constexpr double kMinContactConsistency = 0.99;

struct ClipPenetration {
  size_t frames = 0;
  size_t penetrating_frames = 0;  // some capsule deeper than its tolerance
  // Frames where some capsule had the contact tolerance (seated, lying,
  // hands or feet resting on furniture), and those of them that penetrate.
  size_t contact_frames = 0;
  size_t penetrating_contact_frames = 0;
  // Per capsule: frames where it was deeper than its tolerance.
  std::array<size_t, kBodyCapsuleCount> frames_per_capsule = {};
  WorstPenetration worst;  // largest depth - tolerance, even if under it
  // penetrating_frames / frames, 0 for an empty clip.
  float PenetratingShare() const;
  bool Passes() const { return PenetratingShare() < kMaxPenetratingShare; }
};

// Measures `clip` against `scene` (the room it was recorded in; the clip's
// own proportions scale the radii). Errors: those of
// ValidatePenetrationOptions and skeleton::ValidateProportions.
absl::StatusOr<ClipPenetration> MeasurePenetration(const clip::Clip& clip,
                                                   const scene::Scene& scene,
                                                   const PenetrationOptions& options = {});

// Sums over clips: frame counts add, the worst is the worst of all
// (`clip` set to its index in `clips`).
ClipPenetration PoolPenetration(absl::Span<const ClipPenetration> clips);

// Contacts consistent with geometry (issue 4): every contact label of 1
// must have its body point on something. The pelvis within 0.25 m (x height
// / 1.75) of a non-floor surface (it sits or lies on it); a wrist within
// 0.1 m of one; a foot (the lower of its ankle and ball) within 0.05 m +
// 0.1 m x height / 1.75 of the floor's height, or 0.1 m of a non-floor
// surface (a rung, a bed). Labels of 0 are not judged.
struct ContactConsistency {
  size_t labels = 0;      // contact labels of 1 checked
  size_t consistent = 0;  // of them, with their point on geometry
  size_t frames = 0;      // frames with any inconsistent label
  double Share() const { return labels == 0 ? 1.0 : static_cast<double>(consistent) / labels; }
  bool Passes() const { return Share() >= kMinContactConsistency; }
};
ContactConsistency MeasureContactConsistency(const clip::Clip& clip, const scene::Scene& scene,
                                             float floor_height = 0.0f);
// Sums over clips.
ContactConsistency PoolContacts(absl::Span<const ContactConsistency> clips);

// Confirms the contact labels against the scene, by the rule above: every
// label of 1 whose body point is on nothing becomes 0 (the synthesis places
// hands and feet by intent, without seeing the geometry; a hand meant for
// a seat that ends beside a narrow one touches nothing). Returns how many
// labels it dropped; afterwards MeasureContactConsistency passes fully.
size_t ConfirmContacts(const scene::Scene& scene, clip::Clip* clip, float floor_height = 0.0f);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_PENETRATION_H_
