#include "core/motion/goals.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/model/feature_layout.h"
#include "core/model/motion_state.h"
#include "core/nn/layers.h"

namespace samp::motion {
namespace {

using clip::Action;
using scene::ObjectCategory;

// The studio's goals put the pelvis this far above the seat or mattress top
// (furniture::kPelvisAboveSurface), so GoalNet learned that height.
constexpr float kPelvisAboveSurface = 0.10f;
// The step of the surface search; a point closer than kContact to a
// surface is on it.
constexpr float kSearchStep = 0.01f;
constexpr float kContact = 0.012f;
// A seat point this far above the surface below it still rests on it
// (cushions are soft, and GoalNet's height is within a few centimetres).
constexpr float kFloatTolerance = 0.12f;
// Candidates drawn per requested goal before the best ones are kept anyway.
constexpr int kCandidatesPerGoal = 4;
// The free radius a pelvis needs: the data's pelvis is 0.10 m above the seat
// and 0.12 m or more in front of the back (docs/furniture.md, "How goals
// are found"; the 46 goals of the CC0 library are 0.089-0.102 m from their
// piece's nearest surface), so this leaves GoalNet 2-3 cm of spread before
// the pelvis is in the cushions. [Units: m]
constexpr float kPelvisClearance = 0.07f;
// A goal short of it moves in steps of kClearanceStep, at most
// kMaxClearanceMove (ClearanceMoves). [Units: m]
constexpr float kClearanceStep = 0.01f;
constexpr float kMaxClearanceMove = 0.20f;
// The moves tried per call, over all its candidates: a bound on the work
// where GoalNet's goals lie deep in geometry (each move costs up to two
// distance queries; a goal 7 cm short of clear takes a few hundred).
constexpr int kMaxClearanceChecks = 1 << 18;

// Whether `p` is inside or on geometry (within kContact of a surface).
bool Solid(const scene::Scene& scene, const Vec3& p) {
  return scene.PenetrationDepth(p) > 0.0f || scene.SurfaceDistance(p) < kContact;
}

// The highest surface under (x, z) from `top` down to `bottom`; nullopt when
// the column meets nothing.
std::optional<float> SurfaceBelow(const scene::Scene& scene, float x, float z, float top,
                                  float bottom) {
  for (float y = top; y >= bottom; y -= kSearchStep) {
    if (Solid(scene, Vec3(x, y, z))) return y;
  }
  return std::nullopt;
}

// The pelvis height that rests the goal on the surface below it. The data's
// goals put the pelvis kPelvisAboveSurface above the seat as the studio
// measured it (cushions included), so a goal whose seat point lies on or
// just above geometry is kept as GoalNet placed it; one whose seat point is
// inside a solid is raised until it clears it, and one with nothing under
// it within kFloatTolerance is lowered onto the first surface below.
float OntoSurface(const scene::Scene& scene, const Vec3& pelvis, const geometry::Aabb& reach) {
  const float x = pelvis.x();
  const float z = pelvis.z();
  const float seat = pelvis.y() - kPelvisAboveSurface;
  if (scene.PenetrationDepth(Vec3(x, seat, z)) > 0.0f) {
    float y = seat;
    while (y < reach.max.y() && scene.PenetrationDepth(Vec3(x, y, z)) > 0.0f) y += kSearchStep;
    return y + kPelvisAboveSurface;
  }
  const std::optional<float> below = SurfaceBelow(scene, x, z, seat, reach.min.y());
  if (!below.has_value() || seat - *below <= kFloatTolerance) return pelvis.y();
  return *below + kPelvisAboveSurface;
}

// Whether a pelvis at `p` is clear of the geometry: outside every solid and
// kPelvisClearance from every surface.
bool Clear(const scene::Scene& scene, const Vec3& p) {
  return scene.PenetrationDepth(p) == 0.0f && scene.SurfaceDistance(p) >= kPelvisClearance;
}

// The moves a goal may make to clear the geometry, shortest first: `up`
// metres up and `out` metres horizontally toward heading `heading` x 45
// degrees from the goal's `away` direction (forward for sitting, away from
// the back; toward the feet for lying), in kClearanceStep steps and at most
// kMaxClearanceMove long. Equal lengths prefer up, then `away`: a pelvis
// in the seat rises, one in the backrest moves forward, one lying against a
// sofa's back moves sideways.
struct ClearanceMove {
  float up;
  float out;
  int heading;  // 0 .. 7
};
const std::vector<ClearanceMove>& ClearanceMoves() {
  static const std::vector<ClearanceMove>* moves = [] {
    auto* m = new std::vector<ClearanceMove>;
    const int steps = static_cast<int>(std::lround(kMaxClearanceMove / kClearanceStep));
    for (int u = 0; u <= steps; ++u) {
      for (int o = 0; o <= steps; ++o) {
        if ((u == 0 && o == 0) || u * u + o * o > steps * steps) continue;
        for (int heading = 0; heading < (o == 0 ? 1 : 8); ++heading) {
          m->push_back({u * kClearanceStep, o * kClearanceStep, heading});
        }
      }
    }
    std::stable_sort(m->begin(), m->end(), [](const ClearanceMove& x, const ClearanceMove& y) {
      const float lx = std::hypot(x.up, x.out), ly = std::hypot(y.up, y.out);
      if (lx != ly) return lx < ly;
      return x.out < y.out;
    });
    return m;
  }();
  return *moves;
}

// `goal` moved the least to clear the geometry (ClearanceMoves), each move
// tried costing one of `*checks_left`; false when no move does (or the
// checks run out), leaving it where it was.
bool MoveClear(const scene::Scene& scene, Action action, InteractionGoal* goal, int* checks_left) {
  if (Clear(scene, goal->position)) return true;
  const Vec3 away = action == Action::kLieDown ? Vec3(-goal->forward) : goal->forward;
  const Vec3 left = Vec3::UnitY().cross(away);
  std::array<Vec3, 8> headings;
  for (int k = 0; k < 8; ++k) {
    const float angle = static_cast<float>(k) * static_cast<float>(M_PI / 4);
    headings[static_cast<size_t>(k)] = std::cos(angle) * away + std::sin(angle) * left;
  }
  for (const ClearanceMove& move : ClearanceMoves()) {
    if (*checks_left <= 0) return false;
    --*checks_left;
    const Vec3 p = goal->position + move.up * Vec3::UnitY() +
                   move.out * headings[static_cast<size_t>(move.heading)];
    if (Clear(scene, p)) {
      goal->position = p;
      return true;
    }
  }
  return false;
}

// How much a goal looks like sitting (positive) rather than lying
// (negative): a sitting pelvis has a backrest behind it and free air ahead
// over the seat's front edge, where the legs go; a lying pelvis on a sofa
// has cushion and armrest along its forward (toward the head) and nothing
// high behind it. GoalNet is not told the action (the studio's data mixes
// a sofa's sit and lie goals), so goals of a sofa are sorted by this.
float SitLikeness(const scene::Scene& scene, const InteractionGoal& goal) {
  const Vec3 up = Vec3::UnitY();
  float score = 0.0f;
  for (float back : {0.25f, 0.35f, 0.45f}) {
    if (Solid(scene, goal.position - back * goal.forward + 0.25f * up)) score += 1.0f;
  }
  for (float ahead : {0.55f, 0.7f, 0.85f}) {
    if (Solid(scene, goal.position + ahead * goal.forward - 0.08f * up)) score -= 1.0f;
  }
  return score;
}

}  // namespace

bool Affords(ObjectCategory category, Action action) {
  // What the studio's data holds (core/furniture/seats.cc, GoalsOn): sit
  // goals on every seat, lie goals on beds and on sofas long enough, and
  // beds only lie goals (a bed is sat on at its edge on the way to lying,
  // never as a goal of its own).
  switch (action) {
    case Action::kSit:
      return category == ObjectCategory::kChair || category == ObjectCategory::kArmchair ||
             category == ObjectCategory::kStool || category == ObjectCategory::kBench ||
             category == ObjectCategory::kSofa || category == ObjectCategory::kLShapedSofa;
    case Action::kLieDown:
      return category == ObjectCategory::kBed || category == ObjectCategory::kSofa ||
             category == ObjectCategory::kLShapedSofa;
    case Action::kIdle:
    case Action::kWalk:
    case Action::kRun:
      return false;
  }
  return false;
}

absl::StatusOr<std::vector<InteractionGoal>> SampleInteractionGoals(
    const scene::Scene& scene, const scene::SceneObject& object, Action action, int count,
    const model::GoalNet& goal_net, base::SeededRandom* random) {
  if (!Affords(object.category, action)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "action: object '", object.id, "' (", std::string(scene::CategoryName(object.category)),
        ") does not afford this action"));
  }
  if (!object.grid.has_value()) {
    return absl::InvalidArgumentError(
        absl::StrCat("action: object '", object.id, "' has no interaction grid"));
  }
  if (count < 1 || count > model::GoalNetLimits::kMaxGoals) {
    return absl::InvalidArgumentError(absl::StrFormat("count: must be in [1, %d], got %d",
                                                      model::GoalNetLimits::kMaxGoals, count));
  }
  const scene::InteractionGrid& grid = *object.grid;
  const geometry::Rigid& box = grid.box_to_world();
  nn::Vector features(model::FeatureLayout::kInteractionSize);
  grid.Query(box, absl::MakeSpan(features.data(), features.size()));

  const bool sort_by_action =
      object.category == ObjectCategory::kSofa || object.category == ObjectCategory::kLShapedSofa;
  const int candidates = sort_by_action ? count * kCandidatesPerGoal : count;
  model::GoalNetScratch scratch;
  nn::Matrix raw;
  if (absl::Status s = goal_net.SampleGoals(features, candidates, random, &scratch, &raw);
      !s.ok()) {
    return s;
  }

  const geometry::Aabb reach = object.world_bounds.Padded(0.2f);
  struct Scored {
    InteractionGoal goal;
    bool clear;
    float score;
    int index;
  };
  std::vector<Scored> scored;
  scored.reserve(static_cast<size_t>(candidates));
  int checks_left = kMaxClearanceChecks;
  for (int g = 0; g < candidates; ++g) {
    const model::GoalPose pose = model::DecodeGoalNetGoal(
        absl::MakeConstSpan(raw.col(g).data(), static_cast<size_t>(raw.rows())), box);
    InteractionGoal goal;
    goal.position = pose.position;
    Vec3 forward(pose.forward.x(), 0.0f, pose.forward.z());
    if (!forward.allFinite() || forward.norm() < 1e-4f) {
      forward = box.linear() * Vec3::UnitZ();
      forward.y() = 0.0f;
    }
    goal.forward = forward.norm() > 1e-6f ? forward.normalized() : Vec3::UnitZ();
    goal.position.x() = std::clamp(goal.position.x(), reach.min.x(), reach.max.x());
    goal.position.z() = std::clamp(goal.position.z(), reach.min.z(), reach.max.z());
    goal.position.y() = std::clamp(goal.position.y(), reach.min.y(), reach.max.y());
    goal.position.y() = OntoSurface(scene, goal.position, reach);
    const bool clear = MoveClear(scene, action, &goal, &checks_left);
    float score = 0.0f;
    if (sort_by_action) {
      score = SitLikeness(scene, goal);
      if (action == Action::kLieDown) score = -score;
    }
    scored.push_back({goal, clear, score, g});
  }
  // Clear goals first, then the best score, draw order among equals:
  // deterministic.
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& a, const Scored& b) {
    if (a.clear != b.clear) return a.clear;
    return a.score > b.score;
  });
  std::vector<InteractionGoal> goals;
  goals.reserve(static_cast<size_t>(count));
  for (int g = 0; g < count; ++g) goals.push_back(scored[static_cast<size_t>(g)].goal);
  return goals;
}

}  // namespace samp::motion
