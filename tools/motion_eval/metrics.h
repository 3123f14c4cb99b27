// The figures samp-motion-eval reports per episode (docs/quality.md,
// "Measuring on any room"), computed from the episode's frames and the scene
// alone so that a test can feed hand-made frames.
//
// An episode is what a user runs: the character starts idle, is given an
// Interact command, holds the pose and (with --stand_up) stands up. Its
// frames are a clip::Clip (world positions of the 22 joints, root, contact
// labels and action weights per frame) plus the controller's phase of each
// frame. The measures:
// - JudgeReach: the strict reach rule, on the frame the controller reports
//   the task reached;
// - MeasureEpisode: per-frame counts over the whole episode (penetration by
//   stage, feet below the surface, mid-stance foot speed, the root off the
//   navigable floor, joints outside the walls, the walking pelvis height by
//   speed);
// - AddPelvisHeights / ComparePelvisHeights: the pelvis height above the
//   floor by horizontal root speed, of any clip (the runtime's episodes,
//   the studio's training clips: tools/motion_eval/pelvis_reference.h), and
//   how far one set of bins lies from another;
// - FailureReason: the leading words of a TaskStatus detail, to group
//   failures by.
//
// Frames: world, right-handed, +Y up, metres (core/geometry); the clip's
// frame_rate gives speeds. Thread safety: pure functions; the scene, navmesh
// and floor map are only queried (all thread-safe).
#ifndef SAMP_TOOLS_MOTION_EVAL_METRICS_H_
#define SAMP_TOOLS_MOTION_EVAL_METRICS_H_

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "absl/functional/function_ref.h"
#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/clip/clip.h"
#include "core/geometry/geometry.h"
#include "core/motion/character.h"
#include "core/motion/goals.h"
#include "core/motion/world.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"

namespace samp::motion_eval {

using geometry::Vec3;

// The parts of an episode the penetration figures are split by.
enum class Stage {
  kWalking,      // idle, locomoting, navigating, approaching
  kGettingDown,  // sitting down, lying down
  kResting,      // seated, lying
  kStandingUp,
};
inline constexpr int kStageCount = 4;
Stage StageOf(motion::Phase phase);
const char* StageName(Stage stage);  // "walking", "getting down", "resting", "standing up"

// The phases whose pelvis height is compared with the data's walking:
// idle, locomoting and navigating (to the stand point and the turn there).
// Approaching is left out: its sit or lie goal is on and the body may
// begin to lower before the sit weight marks it as sitting down.
bool IsUprightWalkingPhase(motion::Phase phase);

// Thresholds of the measures. Defaults are the ones docs/quality.md reports.
struct MetricOptions {
  // Strict reach (JudgeReach).
  float reach_horizontal_m = 0.08f;  // [Units: m] pelvis to goal, horizontal
  float reach_facing_deg = 15.0f;    // [Units: degrees]
  // Resting: the studio's goals put the pelvis 0.10 m above the seat or
  // mattress (core/furniture/seats.h), so the surface under the pelvis
  // should lie that far below it, within rest_tolerance_m either way.
  float rest_pelvis_height_m = 0.10f;               // [Units: m]
  float rest_tolerance_m = motion::kRestingHeight;  // [Units: m] the controller's own
  float reach_joint_depth_m = 0.03f;                // [Units: m] deepest joint inside furniture
  // Feet below the surface: a foot joint (ankle or ball) this far below the
  // floor under it, or this deep inside furniture.
  float foot_below_floor_m = 0.01f;   // [Units: m]
  float foot_in_furniture_m = 0.01f;  // [Units: m]
  // Mid-stance foot speed: frames of a contact run (the ankle's label above
  // stance_contact) without its first and last stance_trim_frames.
  float stance_contact = 0.5f;
  int stance_trim_frames = 3;
  // The root off the navigable floor: further than this from the nearest
  // navigable point and, on a task at an object, outside that object's
  // engaged region (motion::InEngagedRegion, the controller's own).
  float off_navmesh_m = 0.05f;  // [Units: m] horizontal
  // Walking pelvis height (RootSpeeds, AddPelvisHeights,
  // ComparePelvisHeights): the root speed's half window, the frames a bin
  // needs on both sides to be compared, and issue 15's bar on the largest
  // difference.
  int speed_half_window = 3;      // [Units: frames] [Limit: >= 1]
  size_t pelvis_min_frames = 30;  // [Limit: >= 1]
  float pelvis_bar_m = 0.03f;     // [Units: m]
};

// What an episode is measured against. scene, navmesh and floor are
// required (non-null); target is the object of the Interact command, null
// for go-to, locomote and idle tasks.
struct EpisodeScene {
  const scene::Scene* scene = nullptr;
  const nav::NavMesh* navmesh = nullptr;
  const motion::FloorMap* floor = nullptr;
  const scene::SceneObject* target = nullptr;
};

// Horizontal angle between two directions (their x-z projections), in
// [0, 180] degrees; 180 when either has no horizontal extent.
float HorizontalAngleDeg(const Vec3& a, const Vec3& b);

// How far the body faces from the goal, in degrees. Sitting: the root's
// forward (+Z of frame.root) against goal.forward; lying: pelvis to neck
// (goal.forward points toward the head).
float FacingErrorDeg(const clip::Frame& frame, const motion::InteractionGoal& goal,
                     clip::Action action);

// Horizontal distance from `p` to the object's footprint: its local
// bounding box's x-z rectangle placed by its pose (exact for any yaw);
// 0 inside it.
float FootprintDistance(const scene::SceneObject& object, const Vec3& p);

// The highest point of `object`'s world mesh on the vertical line through
// (x, z) at or below height `at_or_below`; NaN when the line meets none of
// its triangles there.
float SurfaceBelow(const scene::SceneObject& object, float x, float z, float at_or_below);

// The strict reach rule, judged on one frame (the one where the controller
// reports the task reached). Each part, and its measured value:
struct StrictReach {
  float horizontal_error_m = 0.0f;  // pelvis to goal, horizontal
  // Pelvis height - rest_pelvis_height_m - the target's surface under the
  // pelvis (SurfaceBelow at the pelvis height): positive floats, negative
  // sinks in; NaN when no surface of the target lies under the pelvis.
  float rest_offset_m = 0.0f;
  float facing_error_deg = 0.0f;  // FacingErrorDeg
  float deepest_joint_m = 0.0f;   // max Scene::PenetrationDepth over the 22 joints
  bool horizontal = false;        // horizontal_error_m <= reach_horizontal_m
  bool resting = false;           // |rest_offset_m| <= rest_tolerance_m
  bool facing = false;            // facing_error_deg <= reach_facing_deg
  bool clear = false;             // deepest_joint_m <= reach_joint_depth_m
  bool Passes() const { return horizontal && resting && facing && clear; }
};
// Errors: InvalidArgument naming "scene.scene" / "scene.target" when null
// (a strict reach needs the target's surface).
absl::StatusOr<StrictReach> JudgeReach(const clip::Frame& frame,
                                       const motion::InteractionGoal& goal, clip::Action action,
                                       const EpisodeScene& scene,
                                       const MetricOptions& options = {});

// ---------------------------------------------------------------------------
// The walking pelvis height by speed (issue 15: the walking pelvis within
// 3 cm of the training data's height at that speed).
//
// Speed bins, by horizontal root speed: bin i holds [edge i-1, edge i) of
// kSpeedBinEdges (bin 0 from 0: standing, stepping round, the first and last
// steps), the last one everything from 2.5 m/s (running). [Units: m/s]
inline constexpr int kSpeedBinCount = 7;
inline constexpr std::array<float, kSpeedBinCount - 1> kSpeedBinEdges = {0.3f, 0.7f, 1.0f,
                                                                         1.3f, 1.7f, 2.5f};
// The bin of a speed in m/s (below 0, and NaN: bin 0).
int SpeedBin(float speed_mps);
// "0-0.3", "0.3-0.7", ..., "1.7-2.5", "2.5+" (m/s). Precondition: 0 <= bin
// < kSpeedBinCount.
std::string SpeedBinName(int bin);

// The horizontal speed of each frame's root (the x-z of Frame::root's
// translation): the distance between the roots half_window frames before
// and after the frame over the time between them, the window cut to the
// clip near its ends (0 for a clip of one frame). Centred over a few
// frames, it reads the body's travel rather than the root's sway within a
// step or frame-to-frame jitter. [Units: m/s]; one per frame.
// Precondition: half_window >= 1, clip.frame_rate > 0.
std::vector<float> RootSpeeds(const clip::Clip& clip, int half_window);

// The pelvis height of the body that performed a clip, at rest
// (skeleton::Skeleton::Create(proportions)): what heights are shares of.
// [Units: m] Errors: those of skeleton::ValidateProportions.
absl::StatusOr<float> RestPelvisHeight(const skeleton::Proportions& proportions);
// RestPelvisHeight of the default body (skeleton::Proportions{}), the
// runtime character's: about 0.95 m. Heights are reported in its metres.
float DefaultRestPelvisHeight();

// Pelvis heights above the floor, pooled per speed bin. A frame adds its
// pelvis height (the pelvis joint's y minus the floor's under it) as a
// share of its body's RestPelvisHeight, so that bodies of other heights and
// leg lengths compare; means are read back in metres of the default body.
struct PelvisHeights {
  std::array<size_t, kSpeedBinCount> frames = {};
  std::array<double, kSpeedBinCount> share_sum = {};  // sum of height / rest height

  size_t TotalFrames() const;
  // The bin's mean share, NaN without frames.
  double MeanShare(int bin) const;
  // MeanShare x DefaultRestPelvisHeight(): [Units: m] NaN without frames.
  double MeanHeight(int bin) const;
  void Add(const PelvisHeights& other);
};

// Adds to `heights` every frame f of `clip` with counted(f), in the bin of
// its RootSpeeds (options.speed_half_window); floor_height(x, z) gives the
// floor's world y under the pelvis. Frames with a non-finite pelvis, floor
// or speed are skipped. Errors: InvalidArgument naming
// "options.speed_half_window" below 1 or "clip.frame_rate" not above 0;
// those of RestPelvisHeight for the clip's proportions.
absl::Status AddPelvisHeights(const clip::Clip& clip, absl::FunctionRef<bool(size_t)> counted,
                              absl::FunctionRef<float(float, float)> floor_height,
                              const MetricOptions& options, PelvisHeights* heights);

// How far measured pelvis heights lie from a reference, bin by bin.
struct PelvisComparison {
  // measured MeanHeight - reference MeanHeight, [Units: m] of the default
  // body; NaN where either side has fewer than options.pelvis_min_frames.
  std::array<double, kSpeedBinCount> difference_m = {};
  int compared_bins = 0;
  // The largest |difference_m| over the compared bins and its bin; NaN and
  // -1 when no bin is compared.
  double largest_abs_m = std::numeric_limits<double>::quiet_NaN();
  int largest_bin = -1;
  // Within options.pelvis_bar_m over every compared bin (false when none is
  // compared: nothing was shown).
  bool within_bar = false;
};
PelvisComparison ComparePelvisHeights(const PelvisHeights& measured, const PelvisHeights& reference,
                                      const MetricOptions& options = {});

// Per-frame counts over an episode. Pooled over episodes with Add.
struct EpisodeCounts {
  size_t frames = 0;
  std::array<size_t, kStageCount> stage_frames = {};
  // studio::MeasurePenetration's penetrating frames (capsules, default
  // tolerances, contacts from the clip's labels), by the frame's stage.
  std::array<size_t, kStageCount> penetrating = {};
  // Frames with a foot joint (left/right ankle, left/right foot) more than
  // foot_below_floor_m below FloorMap::HeightAt under it, or deeper than
  // foot_in_furniture_m by Scene::PenetrationDepth.
  size_t feet_below_surface = 0;
  // Mid-stance foot speed: per side, the ball joint's (left_foot /
  // right_foot) horizontal speed, (p[t] - p[t-1]) x frame_rate, summed over
  // the walking-stage frames of that side's ankle-contact runs that are
  // neither among the run's first nor its last stance_trim_frames frames.
  double stance_speed_sum = 0.0;  // [Units: m/s] summed over samples
  size_t stance_samples = 0;      // (side, frame) pairs
  // Frames whose root is off the navigable floor: further than
  // off_navmesh_m horizontally from NavMesh::NearestNavigable (or with no
  // navigable point within 2 m) and not in the target's engaged region.
  size_t off_navmesh = 0;
  // Frames whose root is that far off the navmesh but in the target's
  // engaged region (not counted above): the last steps to a stand point,
  // which lies closer to the furniture than the agent radius, the turn
  // there, sitting or lying on the target and getting up from it.
  size_t off_navmesh_at_target = 0;
  // Frames with a joint outside every FLOOR object's horizontal bounds or
  // inside a WALL object's box (its local bounds placed by its pose); a
  // scene without FLOOR objects has only the wall test.
  size_t outside_walls = 0;
  // The pelvis height above FloorMap::HeightAt by root speed
  // (AddPelvisHeights), over the frames of IsUprightWalkingPhase.
  PelvisHeights walking_pelvis;

  double MeanStanceSpeed() const {
    return stance_samples == 0 ? 0.0 : stance_speed_sum / static_cast<double>(stance_samples);
  }
  void Add(const EpisodeCounts& other);
};

// Measures `clip` (one frame per entry of `phases`) against `scene`.
// Errors: InvalidArgument when phases and frames differ in count, or naming
// "scene.scene" / "scene.navmesh" / "scene.floor" when null; those of
// studio::MeasurePenetration and AddPelvisHeights.
absl::StatusOr<EpisodeCounts> MeasureEpisode(const clip::Clip& clip,
                                             absl::Span<const motion::Phase> phases,
                                             const EpisodeScene& scene,
                                             const MetricOptions& options = {});

// The leading words of a failure's TaskStatus::detail, which name its kind:
// the words before the first one that holds a digit or ends in ':' (that
// one is kept without the colon), trailing "of", "the", "a" and "at"
// dropped. "time budget of 30 s exhausted 0.84 m from the goal" -> "time
// budget"; "no path: the target is not reachable" -> "no path"; "" ->
// "unknown".
std::string FailureReason(std::string_view detail);

}  // namespace samp::motion_eval

#endif  // SAMP_TOOLS_MOTION_EVAL_METRICS_H_
