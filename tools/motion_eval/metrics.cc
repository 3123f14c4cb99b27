#include "tools/motion_eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/skeleton/skeleton.h"
#include "studio/penetration.h"

namespace samp::motion_eval {
namespace {

using skeleton::Joint;

constexpr float kPi = 3.14159265358979f;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The joints whose depth below the surface is counted: both ankles and
// both balls of the feet (a foot sinks heel or toe first).
constexpr Joint kFootJoints[] = {Joint::kLeftAnkle, Joint::kLeftFoot, Joint::kRightAnkle,
                                 Joint::kRightFoot};

using geometry::HorizontalDistance;

// `p` in the object's own frame (its pose is rigid).
Vec3 ToLocal(const scene::SceneObject& object, const Vec3& p) { return object.pose.inverse() * p; }

absl::Status RequireSceneParts(const EpisodeScene& scene) {
  if (scene.scene == nullptr) return absl::InvalidArgumentError("scene.scene: must not be null");
  if (scene.navmesh == nullptr) {
    return absl::InvalidArgumentError("scene.navmesh: must not be null");
  }
  if (scene.floor == nullptr) return absl::InvalidArgumentError("scene.floor: must not be null");
  return absl::OkStatus();
}

bool FeetBelowSurface(const clip::Frame& frame, const EpisodeScene& scene,
                      const MetricOptions& options) {
  for (Joint joint : kFootJoints) {
    const Vec3& p = frame.joints.positions[skeleton::Index(joint)];
    if (p.y() < scene.floor->HeightAt(p.x(), p.z()) - options.foot_below_floor_m) return true;
    if (scene.scene->PenetrationDepth(p) > options.foot_in_furniture_m) return true;
  }
  return false;
}

// Where the root is with respect to the navigable floor.
enum class RootPlace { kOnNavmesh, kAtTarget, kOff };

RootPlace PlaceOfRoot(const clip::Frame& frame, const EpisodeScene& scene,
                      const MetricOptions& options) {
  const Vec3 root = frame.root.translation();
  // No navigable floor within 2 m (or a root outside the navmesh's volume)
  // is as off as it gets.
  absl::StatusOr<Vec3> nearest = scene.navmesh->NearestNavigable(root, 2.0f);
  if (nearest.ok() && HorizontalDistance(*nearest, root) <= options.off_navmesh_m) {
    return RootPlace::kOnNavmesh;
  }
  if (scene.target != nullptr &&
      motion::InEngagedRegion(*scene.scene, *scene.floor, scene.navmesh->agent().radius,
                              *scene.target, root)) {
    return RootPlace::kAtTarget;
  }
  return RootPlace::kOff;
}

bool OutsideWalls(const clip::Frame& frame, const scene::Scene& scene) {
  bool has_floor = false;
  for (const scene::SceneObject& object : scene.objects()) {
    has_floor = has_floor || object.category == scene::ObjectCategory::kFloor;
  }
  for (const Vec3& p : frame.joints.positions) {
    if (motion::InsideAWall(scene, p)) return true;
    bool over_floor = !has_floor;
    for (const scene::SceneObject& object : scene.objects()) {
      if (object.category != scene::ObjectCategory::kFloor) continue;
      const geometry::Aabb& b = object.world_bounds;
      over_floor = over_floor || (p.x() >= b.min.x() && p.x() <= b.max.x() && p.z() >= b.min.z() &&
                                  p.z() <= b.max.z());
    }
    if (!over_floor) return true;
  }
  return false;
}

// Adds the mid-stance speeds of one side's foot to `counts`.
void AddStanceSpeeds(const clip::Clip& clip, absl::Span<const motion::Phase> phases,
                     clip::ContactPoint ankle, Joint foot, const MetricOptions& options,
                     EpisodeCounts* counts) {
  const size_t n = clip.frames.size();
  const int c = static_cast<int>(ankle);
  const size_t trim = static_cast<size_t>(std::max(0, options.stance_trim_frames));
  size_t t = 0;
  while (t < n) {
    if (!(clip.frames[t].contacts[c] > options.stance_contact)) {
      ++t;
      continue;
    }
    size_t end = t;  // one past the run's last frame
    while (end < n && clip.frames[end].contacts[c] > options.stance_contact) ++end;
    // The run's middle. A speed needs the frame before: inside the run
    // whenever the trim is at least one frame; frame 0 has none.
    const size_t first = std::max<size_t>(t + trim, 1);
    for (size_t f = first; f + trim < end; ++f) {
      if (StageOf(phases[f]) != Stage::kWalking) continue;
      const Vec3& p = clip.frames[f].joints.positions[skeleton::Index(foot)];
      const Vec3& q = clip.frames[f - 1].joints.positions[skeleton::Index(foot)];
      counts->stance_speed_sum += HorizontalDistance(p, q) * clip.frame_rate;
      ++counts->stance_samples;
    }
    t = end;
  }
}

}  // namespace

Stage StageOf(motion::Phase phase) {
  switch (phase) {
    case motion::Phase::kSittingDown:
    case motion::Phase::kLyingDown:
      return Stage::kGettingDown;
    case motion::Phase::kSeated:
    case motion::Phase::kLying:
      return Stage::kResting;
    case motion::Phase::kStandingUp:
      return Stage::kStandingUp;
    case motion::Phase::kIdle:
    case motion::Phase::kLocomoting:
    case motion::Phase::kNavigating:
    case motion::Phase::kApproaching:
      break;
  }
  return Stage::kWalking;
}

const char* StageName(Stage stage) {
  switch (stage) {
    case Stage::kWalking:
      return "walking";
    case Stage::kGettingDown:
      return "getting down";
    case Stage::kResting:
      return "resting";
    case Stage::kStandingUp:
      return "standing up";
  }
  return "?";
}

bool IsUprightWalkingPhase(motion::Phase phase) {
  return phase == motion::Phase::kIdle || phase == motion::Phase::kLocomoting ||
         phase == motion::Phase::kNavigating;
}

int SpeedBin(float speed_mps) {
  int bin = 0;
  while (bin < kSpeedBinCount - 1 && speed_mps >= kSpeedBinEdges[bin]) ++bin;
  return bin;
}

std::string SpeedBinName(int bin) {
  if (bin == kSpeedBinCount - 1) return absl::StrCat(kSpeedBinEdges[bin - 1], "+");
  return absl::StrCat(bin == 0 ? 0.0f : kSpeedBinEdges[bin - 1], "-", kSpeedBinEdges[bin]);
}

std::vector<float> RootSpeeds(const clip::Clip& clip, int half_window) {
  const size_t n = clip.frames.size();
  const size_t h = static_cast<size_t>(std::max(1, half_window));
  std::vector<float> speeds(n, 0.0f);
  for (size_t f = 0; f < n; ++f) {
    const size_t lo = f >= h ? f - h : 0;
    const size_t hi = std::min(n - 1, f + h);
    if (hi == lo) continue;
    const float seconds = static_cast<float>(hi - lo) / clip.frame_rate;
    speeds[f] =
        HorizontalDistance(clip.frames[hi].root.translation(), clip.frames[lo].root.translation()) /
        seconds;
  }
  return speeds;
}

absl::StatusOr<float> RestPelvisHeight(const skeleton::Proportions& proportions) {
  absl::StatusOr<skeleton::Skeleton> body = skeleton::Skeleton::Create(proportions);
  if (!body.ok()) return body.status();
  return body->RestPosition(Joint::kPelvis).y();
}

float DefaultRestPelvisHeight() {
  // The default proportions are valid by construction.
  return skeleton::Skeleton::Create()->RestPosition(Joint::kPelvis).y();
}

size_t PelvisHeights::TotalFrames() const {
  size_t total = 0;
  for (size_t n : frames) total += n;
  return total;
}

double PelvisHeights::MeanShare(int bin) const {
  if (frames[bin] == 0) return std::numeric_limits<double>::quiet_NaN();
  return share_sum[bin] / static_cast<double>(frames[bin]);
}

double PelvisHeights::MeanHeight(int bin) const {
  return MeanShare(bin) * DefaultRestPelvisHeight();
}

void PelvisHeights::Add(const PelvisHeights& other) {
  for (int b = 0; b < kSpeedBinCount; ++b) {
    frames[b] += other.frames[b];
    share_sum[b] += other.share_sum[b];
  }
}

absl::Status AddPelvisHeights(const clip::Clip& clip, absl::FunctionRef<bool(size_t)> counted,
                              absl::FunctionRef<float(float, float)> floor_height,
                              const MetricOptions& options, PelvisHeights* heights) {
  if (options.speed_half_window < 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("options.speed_half_window: must be >= 1, got ", options.speed_half_window));
  }
  if (!(clip.frame_rate > 0.0f)) {
    return absl::InvalidArgumentError(
        absl::StrCat("clip.frame_rate: must be > 0, got ", clip.frame_rate));
  }
  absl::StatusOr<float> rest = RestPelvisHeight(clip.proportions);
  if (!rest.ok()) return rest.status();
  const std::vector<float> speeds = RootSpeeds(clip, options.speed_half_window);
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    if (!counted(f)) continue;
    const Vec3& pelvis = clip.frames[f].joints.positions[skeleton::Index(Joint::kPelvis)];
    const float height = pelvis.y() - floor_height(pelvis.x(), pelvis.z());
    if (!std::isfinite(height) || !std::isfinite(speeds[f])) continue;
    const int bin = SpeedBin(speeds[f]);
    ++heights->frames[bin];
    heights->share_sum[bin] += static_cast<double>(height) / static_cast<double>(*rest);
  }
  return absl::OkStatus();
}

PelvisComparison ComparePelvisHeights(const PelvisHeights& measured, const PelvisHeights& reference,
                                      const MetricOptions& options) {
  PelvisComparison c;
  c.largest_abs_m = 0.0;
  for (int b = 0; b < kSpeedBinCount; ++b) {
    c.difference_m[b] = std::numeric_limits<double>::quiet_NaN();
    if (measured.frames[b] < options.pelvis_min_frames ||
        reference.frames[b] < options.pelvis_min_frames) {
      continue;
    }
    c.difference_m[b] = measured.MeanHeight(b) - reference.MeanHeight(b);
    ++c.compared_bins;
    if (std::abs(c.difference_m[b]) >= c.largest_abs_m) {
      c.largest_abs_m = std::abs(c.difference_m[b]);
      c.largest_bin = b;
    }
  }
  if (c.compared_bins == 0) {
    c.largest_abs_m = std::numeric_limits<double>::quiet_NaN();
    return c;
  }
  c.within_bar = c.largest_abs_m <= options.pelvis_bar_m;
  return c;
}

float HorizontalAngleDeg(const Vec3& a, const Vec3& b) {
  const Vec3 ha(a.x(), 0, a.z());
  const Vec3 hb(b.x(), 0, b.z());
  if (ha.norm() < 1e-6f || hb.norm() < 1e-6f) return 180.0f;
  const float c = std::clamp(ha.normalized().dot(hb.normalized()), -1.0f, 1.0f);
  return std::acos(c) * 180.0f / kPi;
}

float FacingErrorDeg(const clip::Frame& frame, const motion::InteractionGoal& goal,
                     clip::Action action) {
  if (action == clip::Action::kLieDown) {
    const Vec3 head = frame.joints.positions[skeleton::Index(Joint::kNeck)] -
                      frame.joints.positions[skeleton::Index(Joint::kPelvis)];
    return HorizontalAngleDeg(head, goal.forward);
  }
  return HorizontalAngleDeg(frame.root.linear() * Vec3::UnitZ(), goal.forward);
}

float FootprintDistance(const scene::SceneObject& object, const Vec3& p) {
  const Vec3 local = ToLocal(object, p);
  const geometry::Aabb& b = object.local_bounds;
  const float dx = std::max({b.min.x() - local.x(), 0.0f, local.x() - b.max.x()});
  const float dz = std::max({b.min.z() - local.z(), 0.0f, local.z() - b.max.z()});
  return std::hypot(dx, dz);
}

float SurfaceBelow(const scene::SceneObject& object, float x, float z, float at_or_below) {
  return scene::HighestSurfaceBelow(object.world_mesh, object.world_bounds, x, z, at_or_below);
}

absl::StatusOr<StrictReach> JudgeReach(const clip::Frame& frame,
                                       const motion::InteractionGoal& goal, clip::Action action,
                                       const EpisodeScene& scene, const MetricOptions& options) {
  if (scene.scene == nullptr) return absl::InvalidArgumentError("scene.scene: must not be null");
  if (scene.target == nullptr) {
    return absl::InvalidArgumentError("scene.target: must not be null");
  }
  const Vec3& pelvis = frame.joints.positions[skeleton::Index(Joint::kPelvis)];
  StrictReach r;
  r.horizontal_error_m = HorizontalDistance(pelvis, goal.position);
  const float surface = SurfaceBelow(*scene.target, pelvis.x(), pelvis.z(), pelvis.y());
  r.rest_offset_m = pelvis.y() - options.rest_pelvis_height_m - surface;  // NaN stays NaN
  r.facing_error_deg = FacingErrorDeg(frame, goal, action);
  for (const Vec3& p : frame.joints.positions) {
    r.deepest_joint_m = std::max(r.deepest_joint_m, scene.scene->PenetrationDepth(p));
  }
  r.horizontal = r.horizontal_error_m <= options.reach_horizontal_m;
  r.resting = std::abs(r.rest_offset_m) <= options.rest_tolerance_m;  // false for NaN
  r.facing = r.facing_error_deg <= options.reach_facing_deg;
  r.clear = r.deepest_joint_m <= options.reach_joint_depth_m;
  return r;
}

void EpisodeCounts::Add(const EpisodeCounts& other) {
  frames += other.frames;
  for (int s = 0; s < kStageCount; ++s) {
    stage_frames[s] += other.stage_frames[s];
    penetrating[s] += other.penetrating[s];
  }
  feet_below_surface += other.feet_below_surface;
  stance_speed_sum += other.stance_speed_sum;
  stance_samples += other.stance_samples;
  off_navmesh += other.off_navmesh;
  off_navmesh_at_target += other.off_navmesh_at_target;
  outside_walls += other.outside_walls;
  walking_pelvis.Add(other.walking_pelvis);
}

absl::StatusOr<EpisodeCounts> MeasureEpisode(const clip::Clip& clip,
                                             absl::Span<const motion::Phase> phases,
                                             const EpisodeScene& scene,
                                             const MetricOptions& options) {
  if (phases.size() != clip.frames.size()) {
    return absl::InvalidArgumentError(
        absl::StrCat("phases: ", phases.size(), " for ", clip.frames.size(), " frames"));
  }
  if (absl::Status st = RequireSceneParts(scene); !st.ok()) return st;
  EpisodeCounts counts;
  counts.frames = clip.frames.size();
  // Penetration depends on each frame alone (its pose and labels), so the
  // clip is measured as one sub-clip per stage.
  std::array<clip::Clip, kStageCount> by_stage;
  for (clip::Clip& part : by_stage) {
    part.proportions = clip.proportions;
    part.frame_rate = clip.frame_rate;
  }
  for (size_t f = 0; f < clip.frames.size(); ++f) {
    const clip::Frame& frame = clip.frames[f];
    const int stage = static_cast<int>(StageOf(phases[f]));
    ++counts.stage_frames[stage];
    by_stage[stage].frames.push_back(frame);
    counts.feet_below_surface += FeetBelowSurface(frame, scene, options);
    const RootPlace place = PlaceOfRoot(frame, scene, options);
    counts.off_navmesh += place == RootPlace::kOff;
    counts.off_navmesh_at_target += place == RootPlace::kAtTarget;
    counts.outside_walls += OutsideWalls(frame, *scene.scene);
  }
  for (int s = 0; s < kStageCount; ++s) {
    absl::StatusOr<studio::ClipPenetration> pen =
        studio::MeasurePenetration(by_stage[s], *scene.scene);
    if (!pen.ok()) return pen.status();
    counts.penetrating[s] = pen->penetrating_frames;
  }
  AddStanceSpeeds(clip, phases, clip::ContactPoint::kLeftAnkle, Joint::kLeftFoot, options, &counts);
  AddStanceSpeeds(clip, phases, clip::ContactPoint::kRightAnkle, Joint::kRightFoot, options,
                  &counts);
  const motion::FloorMap& floor = *scene.floor;
  if (absl::Status st = AddPelvisHeights(
          clip, [&](size_t f) { return IsUprightWalkingPhase(phases[f]); },
          [&](float x, float z) { return floor.HeightAt(x, z); }, options, &counts.walking_pelvis);
      !st.ok()) {
    return st;
  }
  return counts;
}

std::string FailureReason(std::string_view detail) {
  std::vector<std::string> words;
  for (absl::string_view word :
       absl::StrSplit(absl::string_view(detail.data(), detail.size()), ' ', absl::SkipEmpty())) {
    const bool digit =
        std::any_of(word.begin(), word.end(), [](char c) { return absl::ascii_isdigit(c); });
    if (digit) break;
    if (absl::EndsWith(word, ":")) {
      word.remove_suffix(1);
      if (!word.empty()) words.emplace_back(word);
      break;
    }
    words.emplace_back(word);
  }
  while (!words.empty() && (words.back() == "of" || words.back() == "the" || words.back() == "a" ||
                            words.back() == "at")) {
    words.pop_back();
  }
  return words.empty() ? "unknown" : absl::StrJoin(words, " ");
}

}  // namespace samp::motion_eval
