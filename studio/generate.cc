#include "studio/generate.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <string_view>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/progress_bar.h"
#include "core/base/status_macros.h"
#include "core/model/dataset.h"
#include "core/model/feature_layout.h"
#include "core/model/motion_state.h"
#include "core/scene/interaction_grid.h"
#include "core/scene/scene.h"
#include "studio/augment.h"
#include "studio/contact_sheet.h"
#include "studio/room_file.h"
#include "studio/style.h"

namespace samp::studio {
namespace {

using geometry::Vec3;
using model::FeatureLayout;

constexpr float kPi = 3.14159265358979f;
constexpr int kMaxPathTries = 8;  // goals or destinations tried per clip
constexpr int kMaxFailedRooms = 20;
// Augmented twins: the range of scales drawn per axis, and the floor an
// enlarged piece keeps from its neighbours and the walls. [Units: m]
constexpr float kMinAugmentScale = 0.85f, kMaxAugmentWidth = 1.05f, kMaxAugmentHeight = 1.15f;
constexpr float kAugmentClearance = 0.01f;
constexpr float kMinPieceScale = 0.5f, kMaxPieceScale = 2.0f;  // ScaleTarget's
// Salts of the per-clip generators, so that the draws of retakes and of
// augmentation never shift the plan's.
constexpr uint64_t kRetakeSalt = 0x7265746b;        // "retk"
constexpr uint64_t kAugmentSalt = 0x6175676d;       // "augm"
constexpr uint64_t kTwinRetakeSalt = 0x74776e72;    // "twnr"
constexpr uint64_t kSwitchSalt = 0x73776963;        // "swic"
constexpr uint64_t kSwitchRetakeSalt = 0x73777274;  // "swrt"
// Switched twins: candidate items tried per twin (each try builds a
// variant scene), and the least cosine between the original goal's facing
// and the new one's (60 degrees): the route ends in front of the original.
constexpr int kMaxSwitchTries = 3;
constexpr float kMinSwitchFacingCosine = 0.5f;

absl::Status FieldError(const std::string& field, const std::string& what) {
  return absl::InvalidArgumentError(absl::StrCat("generate_options.", field, ": ", what));
}

uint64_t Mix(uint64_t a, uint64_t b) {
  SeededRandom random(a * 0x9e3779b97f4a7c15ull ^ (b + 0x632be59bd9b4e019ull));
  return random.NextBits();
}

// The navmesh path from `from` to `to` as route points after the start, or
// nothing when the path is partial (the destination is not reachable).
std::optional<std::vector<Vec2>> Route(const nav::NavMesh& navmesh, const Vec2& from,
                                       const Vec2& to) {
  absl::StatusOr<nav::Path> path =
      navmesh.FindPath(Vec3(from.x(), 0.0f, from.y()), Vec3(to.x(), 0.0f, to.y()));
  if (!path.ok() || path->partial) return std::nullopt;
  std::vector<Vec2> route;
  for (size_t i = 1; i < path->waypoints.size(); ++i) {
    route.emplace_back(path->waypoints[i].x(), path->waypoints[i].z());
  }
  if (route.empty()) route.push_back(to);
  return route;
}

// The seat's front edge, base and backrest around a seated pelvis,
// measured in the room: points just under the seat surface walk forward
// until they leave the geometry; points at shin height find the farthest
// geometry ahead; points at chest height walk back until they meet it.
void MeasureSeat(const scene::Scene& scene, InteractionTarget* target, bool lie) {
  const Vec3& pelvis = lie ? target->edge_position : target->goal_position;
  const Vec3& facing = lie ? target->edge_forward : target->goal_forward;
  const Vec3 forward = Vec3(facing.x(), 0.0f, facing.z()).normalized();
  constexpr float kStep = 0.02f;
  for (float d = 0.0f; d <= 1.0f; d += kStep) {
    const Vec3 p = Vec3(pelvis.x(), target->surface_height - 0.02f, pelvis.z()) + d * forward;
    if (scene.PenetrationDepth(p) == 0.0f && scene.SurfaceDistance(p) > 0.03f) {
      target->seat_front = d;
      break;
    }
  }
  // The base: the farthest geometry ahead at shin height, where the
  // shins of a person standing to sit would be (a chair's front legs, a
  // stool's rung, an armchair's sloped front).
  const Vec3 lateral = Vec3::UnitY().cross(forward);
  const float floor = target->object_transform.translation().y();
  // Only the target's own geometry: a neighbour ahead is the navmesh's
  // business, not the seat's base.
  const scene::SceneObject* object = scene.FindObject(target->object_id);
  auto own = [&](const Vec3& p) {
    if (object == nullptr) return false;
    const geometry::Aabb& b = object->world_bounds;
    return (p.array() >= b.min.array() - 0.03f).all() && (p.array() <= b.max.array() + 0.03f).all();
  };
  for (float d = 0.0f; d <= 0.8f; d += kStep) {
    // Up to the seat's own front lip: a rounded or overhanging cushion
    // reaches further forward below the seat surface than at it.
    for (int k = 1; floor + 0.05f * k < target->surface_height; ++k) {
      const float h = floor + 0.05f * k;
      for (float side : {-0.12f, 0.12f}) {
        const Vec3 p = Vec3(pelvis.x(), h, pelvis.z()) + d * forward + side * lateral;
        if (own(p) && (scene.PenetrationDepth(p) > 0.0f || scene.SurfaceDistance(p) < 0.03f)) {
          target->base_front = d;
        }
      }
    }
  }
  if (lie) return;
  for (float d = 0.0f; d <= 0.8f; d += kStep) {
    const Vec3 p = pelvis + Vec3(0.0f, 0.25f, 0.0f) - d * forward;
    if (scene.PenetrationDepth(p) > 0.0f || scene.SurfaceDistance(p) < 0.02f) {
      target->back_distance = std::max(d, kStep);
      break;
    }
  }
}

// Names a room's files: its clips are "<name>-c<index>", its room file
// "<name>.room" (what `samp-studio check --room=auto` looks for).
std::string RoomName(uint64_t seed, uint64_t room_seed) {
  return absl::StrFormat("gen-s%d-r%d", seed, room_seed);
}

// Library objects each room is given in turn (GenerateDatasets).
constexpr size_t kCycledPerRoom = 2;

// A uniform index in [0, count), count > 0.
size_t PickIndex(SeededRandom* random, size_t count) {
  return std::min(count - 1, static_cast<size_t>(random->Uniform() * static_cast<float>(count)));
}

SitStyle DrawSitStyle(SeededRandom* random, float seat_height) {
  SitStyle style;
  style.posture = static_cast<SitPosture>(PickIndex(random, 3));
  style.hands = static_cast<SitHands>(PickIndex(random, 5));
  int legs = static_cast<int>(PickIndex(random, 4));
  // Crossed legs need a seat of 0.4 m or more (studio/locomotion tests).
  if (legs == static_cast<int>(SitLegs::kCrossed) && seat_height < 0.4f) legs = 0;
  style.legs = static_cast<SitLegs>(legs);
  style.hands_support = random->Uniform() < 0.4f;
  return style;
}

constexpr int kMaxTakes = 6;
// A take is clean when fewer of its frames penetrate than this.
constexpr double kCleanTakeShare = 0.02;

// The interactions of `script` in another style for retake `take` (>= 1):
// the first retakes draw new styles; the last one takes the style least
// likely to touch anything (upright, feet where they stood, hands on the
// lap, lying on the back).
void RestyleInteractions(int take, SeededRandom* random, LocomotionScript* script) {
  for (Move& m : script->moves) {
    if (m.kind != Move::Kind::kSit && m.kind != Move::Kind::kLie) continue;
    if (take == kMaxTakes - 1) {
      m.sit_style = SitStyle();
      m.lie_side = LieSide::kBack;
      continue;
    }
    m.sit_style = DrawSitStyle(random, m.target.surface_height);
    m.lie_side = static_cast<LieSide>(PickIndex(random, 3));
  }
}

// One clip's results, computed on a worker and written in clip order.
struct ClipResult {
  absl::Status status;
  std::string sequence_id;
  std::string object_id;
  scene::ObjectCategory category = scene::ObjectCategory::kObstacle;
  clip::Clip clip;
  ClipReport report;
  ClipPenetration penetration;
  ContactConsistency claimed_contacts;  // as synthesised, before ConfirmContacts
  ContactConsistency contacts;          // as written
  int takes = 1;                        // performances until this one was kept
  std::vector<float> x, y;              // frames x 647
  // I as the dataset stores it: per frame the index of its target's grid
  // into `grids` (or model::kNoGrid) and its root; the grids in world
  // coordinates, 2048 floats each (model::MotionDatasetWriter::AddGrid).
  std::vector<uint32_t> grid;
  std::vector<geometry::Rigid> root;
  std::vector<std::vector<float>> grids;
  std::array<uint64_t, clip::kActionCount> actions = {};
  // Which clip this is: an original or one of its twins.
  enum class Kind { kOriginal, kScaled, kSwitched };
  Kind kind = Kind::kOriginal;
  // An augmented twin's variant room, where it was measured and encoded.
  std::optional<Room> variant;
  // An original drawn for a switched twin that got none.
  bool switch_skipped = false;
  float approach_deg = -1.0f;  // PlannedClip's; -1 for tours and twins
};

// X, Y and I of every frame but the last (Y needs the next frame). I is the
// target object's grid relative to the frame's root, or the empty grid;
// each target's grid is kept once, in world coordinates.
absl::Status EncodeClipFrames(const clip::Clip& clip, const Room& room, ClipResult* out) {
  const size_t frames = clip.frames.size() < 2 ? 0 : clip.frames.size() - 1;
  out->x.resize(frames * FeatureLayout::kMotionSize);
  out->y.resize(frames * FeatureLayout::kMotionSize);
  out->grid.assign(frames, model::kNoGrid);
  out->root.resize(frames);
  std::map<const scene::SceneObject*, uint32_t> grid_of;
  for (size_t t = 0; t < frames; ++t) {
    absl::Span<float> x(out->x.data() + t * FeatureLayout::kMotionSize, FeatureLayout::kMotionSize);
    absl::Span<float> y(out->y.data() + t * FeatureLayout::kMotionSize, FeatureLayout::kMotionSize);
    if (absl::Status s = model::EncodeTrainingPair(clip, t, x, y); !s.ok()) return s;
    const clip::Frame& f = clip.frames[t];
    out->root[t] = f.root;
    const scene::SceneObject* object =
        f.target.has_value() ? room.scene->FindObject(f.target->id) : nullptr;
    if (object != nullptr && object->grid.has_value()) {
      auto [it, added] = grid_of.emplace(object, static_cast<uint32_t>(out->grids.size()));
      if (added) {
        // The grid in world coordinates: expressed in the identity frame.
        std::vector<float>& world = out->grids.emplace_back(FeatureLayout::kInteractionSize);
        object->grid->Query(geometry::Rigid::Identity(), absl::MakeSpan(world));
      }
      out->grid[t] = it->second;
    }
    const auto strongest = std::max_element(f.actions.begin(), f.actions.end());
    ++out->actions[static_cast<size_t>(strongest - f.actions.begin())];
  }
  return absl::OkStatus();
}

// The take kept of a clip, and the script that performed it.
struct KeptTake {
  clip::Clip clip;
  ClipPenetration penetration;
  LocomotionScript script;
  int takes = 1;
};

// Takes, as in a capture session: a take whose body runs into the furniture
// of `scene` (an arm through a sofa's back, shins into a stool's frame, a
// shoulder into a mattress) is performed again in another style, up to
// kMaxTakes times; the first clean take is kept, else the cleanest.
absl::StatusOr<KeptTake> PerformTakes(LocomotionScript script, const LocomotionStyle& style,
                                      const scene::Scene& scene, SeededRandom* retakes) {
  std::optional<KeptTake> best;
  for (int take = 0; take < kMaxTakes; ++take) {
    if (take > 0) RestyleInteractions(take, retakes, &script);
    SAMP_ASSIGN_OR_RETURN(clip::Clip clip, Locomote(script, style));
    SAMP_ASSIGN_OR_RETURN(ClipPenetration penetration, MeasurePenetration(clip, scene));
    const double share = penetration.PenetratingShare();
    if (!best.has_value() || share < best->penetration.PenetratingShare()) {
      best = KeptTake{std::move(clip), penetration, script, take + 1};
    }
    if (share < kCleanTakeShare) break;
  }
  return *std::move(best);
}

// The kept take's quality figures and frames, measured in `room`.
absl::Status FinishClip(const Room& room, KeptTake take, ClipResult* r) {
  r->clip = std::move(take.clip);
  r->penetration = take.penetration;
  r->takes = take.takes;
  SAMP_ASSIGN_OR_RETURN(r->report, CheckClip(r->clip));
  // The synthesis labels contacts by intent; the room confirms them.
  r->claimed_contacts = MeasureContactConsistency(r->clip, *room.scene);
  ConfirmContacts(*room.scene, &r->clip);
  r->contacts = MeasureContactConsistency(r->clip, *room.scene);
  return EncodeClipFrames(r->clip, room, r);
}

// The index of the script's sit or lie move, if it has one.
std::optional<size_t> InteractionMove(const LocomotionScript& script) {
  for (size_t i = 0; i < script.moves.size(); ++i) {
    const Move::Kind kind = script.moves[i].kind;
    if (kind == Move::Kind::kSit || kind == Move::Kind::kLie) return i;
  }
  return std::nullopt;
}

geometry::Aabb ItemBounds(const furniture::FurnitureItem& item) {
  return item.bounds.Empty() ? item.mesh.Bounds() : item.bounds;
}

// The interactable piece of `room` that move `m` targets, or null.
const RoomPiece* TargetPiece(const Room& room, const Move& m) {
  for (const RoomPiece& p : room.interactables) {
    if (p.id == m.target.object_id) return &p;
  }
  return nullptr;
}

// Twin `twin` (its kind, object id and category set) performed: `kept`
// with move `move` aimed at `target`, whose seat is measured in `variant`,
// with the same retakes as any clip (drawn from `retake_seed`), then
// measured and encoded in `variant`.
void PerformTwin(Room variant, InteractionTarget target, const LocomotionScript& kept, size_t move,
                 const LocomotionStyle& style, std::string_view suffix, uint64_t retake_seed,
                 ClipResult* twin) {
  MeasureSeat(*variant.scene, &target, kept.moves[move].kind == Move::Kind::kLie);
  absl::StatusOr<LocomotionScript> script = Retarget(kept, move, target, suffix);
  if (!script.ok()) {
    twin->status = script.status();
    return;
  }
  twin->sequence_id = script->sequence_id;
  SeededRandom retakes(retake_seed);
  absl::StatusOr<KeptTake> take = PerformTakes(*std::move(script), style, *variant.scene, &retakes);
  if (!take.ok()) {
    twin->status = take.status();
    return;
  }
  twin->status = FinishClip(variant, *std::move(take), twin);
  twin->variant = std::move(variant);
}

// The augmented twin of `original` (performed by script `kept`, whose sit
// or lie move is `move`): the same script and style aimed at the object
// scaled by a drawn factor, performed in the room where that piece is
// scaled alike.
ClipResult MakeScaledTwin(const furniture::FurnitureLibrary& library, const Room& room,
                          const ClipResult& original, const LocomotionScript& kept, size_t move,
                          const LocomotionStyle& style, const RoomOptions& room_options,
                          uint64_t clip_seed, SeededRandom* augment) {
  ClipResult twin;
  twin.kind = ClipResult::Kind::kScaled;
  twin.object_id = original.object_id;
  twin.category = original.category;
  const Move& m = kept.moves[move];
  const RoomPiece* piece = TargetPiece(room, m);
  if (piece == nullptr) {
    twin.status = absl::InternalError(
        absl::StrCat(original.sequence_id, ": target '", m.target.object_id, "' is not a piece"));
    return twin;
  }
  const Vec3 scale =
      DrawAugmentScale(ItemBounds(library.items[piece->item_index]), room_options, augment);
  PieceChange change;
  change.scale = scale;
  absl::StatusOr<Room> variant = VariantRoom(library, room, piece->id, change, room_options);
  absl::StatusOr<InteractionTarget> target = ScaleTarget(m.target, scale);
  if (!variant.ok() || !target.ok()) {
    twin.status = variant.ok() ? target.status() : variant.status();
    return twin;
  }
  // The seat's front edge, base and backrest move with the scaled geometry.
  target->seat_front = 0.0f;
  target->back_distance = 0.0f;
  target->base_front = 0.0f;
  PerformTwin(*std::move(variant), *std::move(target), kept, move, style, "-scaled",
              clip_seed ^ kTwinRetakeSalt, &twin);
  return twin;
}

// The switched twin of `original` (performed by `kept`, whose sit or lie
// move is `move`): the same script and style aimed at the matching goal
// (SwitchGoal) of another library item put in the original's place
// (SwitchCandidates), drawn from `draws`, performed in the room holding
// it. nullopt when no candidate tried has its goal there.
std::optional<ClipResult> MakeSwitchedTwin(const furniture::FurnitureLibrary& library,
                                           const Room& room, const ClipResult& original,
                                           const LocomotionScript& kept, size_t move,
                                           const LocomotionStyle& style,
                                           const RoomOptions& room_options, uint64_t clip_seed,
                                           SeededRandom* draws) {
  ClipResult twin;
  twin.kind = ClipResult::Kind::kSwitched;
  const Move& m = kept.moves[move];
  const bool lie = m.kind == Move::Kind::kLie;
  const RoomPiece* piece = TargetPiece(room, m);
  const RoomGoal* goal = nullptr;
  if (piece != nullptr) {
    for (const RoomGoal& g : piece->goals) {
      if (g.position.isApprox(m.target.goal_position, 1e-4f)) goal = &g;
    }
  }
  if (goal == nullptr) {
    twin.status = absl::InternalError(absl::StrCat(original.sequence_id, ": target '",
                                                   m.target.object_id, "' is not a piece's goal"));
    return twin;
  }
  // Where the original stood before sitting: the new edge seat is taken on
  // the same side of a bed.
  Vec2 stand = goal->stand_point;
  for (const EdgeSeat& edge : goal->edges) {
    if (lie && edge.position.isApprox(m.target.edge_position, 1e-4f)) stand = edge.stand_point;
  }
  std::vector<size_t> candidates = SwitchCandidates(library, *piece, *goal, room_options);
  for (int attempt = 0; attempt < kMaxSwitchTries && !candidates.empty(); ++attempt) {
    const size_t pick = PickIndex(draws, candidates.size());
    const size_t item_index = candidates[pick];
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(pick));
    const furniture::FurnitureItem& item = library.items[item_index];
    const std::optional<size_t> goal_index = SwitchGoal(item, *piece, *goal, room_options);
    if (!goal_index.has_value()) continue;  // SwitchCandidates keeps only items with one
    PieceChange change;
    change.item_index = item_index;
    absl::StatusOr<Room> variant = VariantRoom(library, room, piece->id, change, room_options);
    if (!variant.ok()) {
      twin.status = variant.status();
      return twin;
    }
    RoomPiece* switched = nullptr;
    for (RoomPiece& p : variant->interactables) {
      if (p.id == piece->id) switched = &p;
    }
    absl::StatusOr<RoomGoal> placed =
        PieceGoal(library, *switched, *goal_index, *variant->scene, room_options, goal->forward);
    if (!placed.ok()) {
      twin.status = placed.status();
      return twin;
    }
    if (lie) {
      // The edge seat on the original's side, as near its stand point as
      // a path's end may be to a stand point in rooms.
      float nearest = geometry::kInfinity;
      for (const EdgeSeat& edge : placed->edges) {
        nearest = std::min(nearest, (edge.stand_point - stand).norm());
      }
      if (nearest > room_options.max_approach_gap) continue;
    }
    absl::StatusOr<InteractionTarget> target = ToInteractionTarget(*switched, *placed, stand);
    if (!target.ok()) {
      twin.status = target.status();
      return twin;
    }
    // The variant's piece lists the goal as the twin used it (an
    // any-direction seat faces the original's way).
    for (RoomGoal& g : switched->goals) {
      if (g.goal_index == placed->goal_index) g = *placed;
    }
    twin.object_id = item.short_id;
    twin.category = item.category;
    PerformTwin(*std::move(variant), *std::move(target), kept, move, style, "-switched",
                clip_seed ^ kSwitchRetakeSalt, &twin);
    return twin;
  }
  return std::nullopt;
}

// Clip `clip_index` of `room`, then its twins when it interacts and the
// draws ask for them (options.augment_share, options.switch_share): the
// scaled one first, then the switched one.
std::vector<ClipResult> MakeClip(const furniture::FurnitureLibrary& library, const Room& room,
                                 uint64_t clip_index, const GenerateOptions& options) {
  std::vector<ClipResult> out(1);
  ClipResult& r = out.front();
  absl::StatusOr<PlannedClip> plan = PlanClip(room, clip_index, options.seed);
  if (!plan.ok()) {
    r.status = plan.status();
    return out;
  }
  r.sequence_id = plan->script.sequence_id;
  r.object_id = plan->object_id;
  r.approach_deg = plan->approach_deg;
  for (const RoomPiece& piece : room.interactables) {
    if (piece.short_id == r.object_id) r.category = piece.category;
  }
  const uint64_t clip_seed = Mix(Mix(options.seed, room.seed), clip_index);
  SeededRandom retakes(clip_seed ^ kRetakeSalt);
  absl::StatusOr<KeptTake> take = PerformTakes(plan->script, plan->style, *room.scene, &retakes);
  if (!take.ok()) {
    r.status = take.status();
    return out;
  }
  const LocomotionScript kept_script = take->script;
  r.status = FinishClip(room, *std::move(take), &r);
  const std::optional<size_t> move = InteractionMove(kept_script);
  if (!r.status.ok() || !move.has_value()) return out;
  SeededRandom augment(clip_seed ^ kAugmentSalt);
  if (augment.Uniform() < options.augment_share) {
    ClipResult twin = MakeScaledTwin(library, room, out.front(), kept_script, *move, plan->style,
                                     options.room, clip_seed, &augment);
    out.push_back(std::move(twin));
  }
  SeededRandom switching(clip_seed ^ kSwitchSalt);
  if (switching.Uniform() < options.switch_share) {
    std::optional<ClipResult> twin =
        MakeSwitchedTwin(library, room, out.front(), kept_script, *move, plan->style, options.room,
                         clip_seed, &switching);
    if (twin.has_value()) {
      out.push_back(*std::move(twin));
    } else {
      out.front().switch_skipped = true;
    }
  }
  return out;
}

// Runs `count` clips of `room` on `threads` workers; results by index.
// Each clip comes with its twin, if it has one.
std::vector<std::vector<ClipResult>> MakeClips(const furniture::FurnitureLibrary& library,
                                               const Room& room, int count,
                                               const GenerateOptions& options) {
  std::vector<std::vector<ClipResult>> results(static_cast<size_t>(count));
  std::atomic<int> next{0};
  auto work = [&] {
    for (int k = next++; k < count; k = next++) {
      results[static_cast<size_t>(k)] = MakeClip(library, room, static_cast<uint64_t>(k), options);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < std::min(options.threads, count); ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  return results;
}

void PrintProgress(std::FILE* out, uint64_t done, uint64_t total, uint64_t rooms, double seconds) {
  if (out == nullptr) return;
  const double share = std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const double eta = share > 0.0 ? seconds * (1.0 - share) / share : 0.0;
  std::fprintf(out, "\rgenerate %s %3.0f%% %llu/%llu frames, %llu rooms, %.0f s, ETA %.0f s ",
               base::ProgressBar(share).c_str(), 100.0 * share,
               static_cast<unsigned long long>(done), static_cast<unsigned long long>(total),
               static_cast<unsigned long long>(rooms), seconds, eta);
  std::fflush(out);
}

// GoalNet samples of one library item: its interaction grid relative to its
// centre, scaled along x, y, z by factors in [0.8, 1.2] (the paper's
// augmentation), with one of its goals scaled alike. Occupancy is per cell,
// so a scaled object keeps its cells' values while their centres stretch.
absl::Status AddGoalSamples(const furniture::FurnitureItem& item, uint32_t object, int samples,
                            uint64_t seed, model::GoalDatasetWriter* writer) {
  scene::ObjectInput input;
  input.id = "object";
  input.category = item.category;
  input.local_mesh = item.mesh;
  std::vector<scene::ObjectInput> inputs;
  inputs.push_back(std::move(input));
  absl::StatusOr<std::unique_ptr<const scene::Scene>> scene =
      scene::Scene::Build(std::move(inputs), scene::SceneBuildOptions{});
  if (!scene.ok()) return scene.status();
  const scene::SceneObject& built = (*scene)->objects().front();
  if (!built.grid.has_value()) {
    return absl::InternalError(absl::StrCat(item.short_id, ": no interaction grid"));
  }
  const scene::InteractionGrid& grid = *built.grid;
  const Vec3 centre = grid.box_to_world().translation();
  SeededRandom random(Mix(seed, std::hash<std::string>{}(item.short_id)));
  std::array<float, FeatureLayout::kInteractionSize> features;
  std::array<float, FeatureLayout::kGoalNetGoalSize> goal_features;
  for (int s = 0; s < samples; ++s) {
    const Vec3 scale(random.Uniform(0.8f, 1.2f), random.Uniform(0.8f, 1.2f),
                     random.Uniform(0.8f, 1.2f));
    const furniture::InteractionGoal& goal = item.goals[static_cast<size_t>(s) % item.goals.size()];
    const scene::InteractionGrid scaled(geometry::Rigid::Identity(),
                                        grid.half_extents().cwiseProduct(scale), grid.occupancy());
    scaled.Query(geometry::Rigid::Identity(), absl::MakeSpan(features));
    const Vec3 position = (goal.position - centre).cwiseProduct(scale);
    Vec3 forward = goal.forward.cwiseQuotient(scale);
    if (goal.any_direction) {
      const float yaw = random.Uniform(-kPi, kPi);
      forward = Vec3(std::sin(yaw), 0.0f, std::cos(yaw));
    }
    forward.y() = 0.0f;
    forward.normalize();
    model::EncodeGoalNetGoal(position, forward, geometry::Rigid::Identity(),
                             absl::MakeSpan(goal_features));
    if (absl::Status st = writer->AddSample(object, scale, features, goal_features); !st.ok()) {
      return st;
    }
  }
  return absl::OkStatus();
}

}  // namespace

float MaxTwinGrowth(const RoomOptions& room) {
  return std::max(0.0f, std::min(room.piece_gap, room.wall_gap) - kAugmentClearance) /
         std::sqrt(2.0f);
}

Vec3 DrawAugmentScale(const geometry::Aabb& local_bounds, const RoomOptions& room,
                      SeededRandom* random) {
  const float growth = MaxTwinGrowth(room);
  auto top = [&](int axis) {
    const float extent =
        std::max(std::fabs(local_bounds.min[axis]), std::fabs(local_bounds.max[axis]));
    return extent > 0.0f ? std::min(kMaxAugmentWidth, 1.0f + growth / extent) : kMaxAugmentWidth;
  };
  const float x = random->Uniform(kMinAugmentScale, top(0));
  const float y = random->Uniform(kMinAugmentScale, kMaxAugmentHeight);
  const float z = random->Uniform(kMinAugmentScale, top(2));
  return Vec3(x, y, z);
}

std::optional<size_t> SwitchGoal(const furniture::FurnitureItem& item, const RoomPiece& piece,
                                 const RoomGoal& goal, const RoomOptions& room) {
  const geometry::Rigid& pose = piece.pose;
  const Vec3 local_goal = pose.inverse() * goal.position;
  const Vec2 facing = Vec2(goal.forward.x(), goal.forward.z()).normalized();
  std::optional<size_t> best;
  float best_distance = geometry::kInfinity;
  for (size_t g = 0; g < item.goals.size(); ++g) {
    const furniture::InteractionGoal& candidate = item.goals[g];
    if (candidate.action != goal.action) continue;
    Vec3 forward = pose.linear() * Vec3(candidate.forward.x(), 0.0f, candidate.forward.z());
    if (candidate.action == furniture::GoalAction::kSit && candidate.any_direction) {
      forward = goal.forward;
    }
    const Vec2 heading = Vec2(forward.x(), forward.z());
    if (heading.norm() < 1e-6f || heading.normalized().dot(facing) < kMinSwitchFacingCosine) {
      continue;
    }
    if (candidate.action == furniture::GoalAction::kSit) {
      const Vec2 stand = SitStandPoint(item, g, pose, Vec3(heading.x(), 0.0f, heading.y()), room);
      if ((stand - goal.stand_point).norm() > room.approach_half_size) continue;
    }
    const float distance = (candidate.position - local_goal).norm();
    if (distance < best_distance) {
      best_distance = distance;
      best = g;
    }
  }
  return best;
}

std::vector<size_t> SwitchCandidates(const furniture::FurnitureLibrary& library,
                                     const RoomPiece& piece, const RoomGoal& goal,
                                     const RoomOptions& room) {
  std::vector<size_t> out;
  if (piece.item_index >= library.items.size()) return out;
  const geometry::Aabb own = ItemBounds(library.items[piece.item_index]);
  const float growth = MaxTwinGrowth(room);
  for (size_t i = 0; i < library.items.size(); ++i) {
    const furniture::FurnitureItem& item = library.items[i];
    if (i == piece.item_index || item.category != piece.category ||
        item.held_out != piece.held_out || item.goals.empty() || item.mesh.triangles.empty()) {
      continue;
    }
    const geometry::Aabb bounds = ItemBounds(item);
    bool fits = true;
    for (int axis : {0, 2}) {
      fits = fits && bounds.min[axis] >= own.min[axis] - growth &&
             bounds.max[axis] <= own.max[axis] + growth;
    }
    if (fits && SwitchGoal(item, piece, goal, room).has_value()) out.push_back(i);
  }
  return out;
}

absl::StatusOr<Room> VariantRoom(const furniture::FurnitureLibrary& library, const Room& room,
                                 const std::string& piece_id, const PieceChange& change,
                                 const RoomOptions& options) {
  const Vec3& scale = change.scale;
  if (!scale.allFinite() || scale.minCoeff() < kMinPieceScale ||
      scale.maxCoeff() > kMaxPieceScale) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "scale: must be in [0.5, 2] per axis, got (%g, %g, %g)", scale.x(), scale.y(), scale.z()));
  }
  const furniture::FurnitureItem* item = nullptr;
  if (change.item_index.has_value()) {
    if (*change.item_index >= library.items.size()) {
      return absl::InvalidArgumentError(
          absl::StrFormat("change.item_index: %d is not in the library (%d items)",
                          *change.item_index, library.items.size()));
    }
    item = &library.items[*change.item_index];
    if (item->mesh.triangles.empty()) {
      return absl::InvalidArgumentError(
          absl::StrCat("change.item_index: '", item->short_id, "' has no mesh"));
    }
    if (scale != Vec3::Ones()) {
      return absl::InvalidArgumentError(
          "change: a switched piece is used at catalog size, not scaled as well");
    }
  }
  Room out;
  out.seed = room.seed;
  out.width = room.width;
  out.depth = room.depth;
  out.inputs = room.inputs;
  out.interactables = room.interactables;
  out.clutter = room.clutter;
  out.start = room.start;
  out.free_points = room.free_points;
  out.layout_tries = room.layout_tries;
  RoomPiece* changed = nullptr;
  bool interactable = false;
  for (std::vector<RoomPiece>* pieces : {&out.interactables, &out.clutter}) {
    for (RoomPiece& piece : *pieces) {
      if (piece.id != piece_id) continue;
      changed = &piece;
      interactable = pieces == &out.interactables;
    }
  }
  if (changed == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("piece_id: '", piece_id, "' is not a piece of room ", room.seed));
  }
  changed->scale = changed->scale.cwiseProduct(scale);
  if (item != nullptr) {
    changed->item_index = *change.item_index;
    changed->short_id = item->short_id;
    changed->category = BuiltCategory(*item, interactable);
    changed->held_out = item->held_out;
  }
  for (scene::ObjectInput& input : out.inputs) {
    if (input.id != piece_id) continue;
    if (item != nullptr) {
      input.local_mesh = item->mesh;
      input.category = changed->category;
    }
    for (Vec3& v : input.local_mesh.vertices) v = v.cwiseProduct(scale);
  }
  SAMP_ASSIGN_OR_RETURN(out.scene, scene::Scene::Build(out.inputs, options.scene_options));
  if (item != nullptr && interactable) {
    changed->goals.clear();
    for (size_t g = 0; g < item->goals.size(); ++g) {
      const furniture::InteractionGoal& goal = item->goals[g];
      Vec3 facing = Vec3(goal.forward.x(), 0.0f, goal.forward.z());
      facing = changed->pose.linear() *
               (facing.norm() > 1e-6f ? Vec3(facing.normalized()) : Vec3(Vec3::UnitZ()));
      SAMP_ASSIGN_OR_RETURN(RoomGoal placed,
                            PieceGoal(library, *changed, g, *out.scene, options, facing));
      if (placed.action == furniture::GoalAction::kLie && placed.edges.empty()) continue;
      changed->goals.push_back(std::move(placed));
    }
  }
  return out;
}

absl::Status ValidateGenerateOptions(const GenerateOptions& o) {
  if (o.out_dir.empty()) return FieldError("out_dir", "must not be empty");
  if (o.target_frames < 100 || o.target_frames > 2'000'000) {
    return FieldError("target_frames",
                      absl::StrFormat("must be in [100, 2000000], got %d", o.target_frames));
  }
  if (o.clips_per_room < 1 || o.clips_per_room > 100) {
    return FieldError("clips_per_room",
                      absl::StrFormat("must be in [1, 100], got %d", o.clips_per_room));
  }
  if (o.test_room_every < 2 || o.test_room_every > 100) {
    return FieldError("test_room_every",
                      absl::StrFormat("must be in [2, 100], got %d", o.test_room_every));
  }
  if (o.goal_samples_per_object < 1 || o.goal_samples_per_object > 100'000) {
    return FieldError("goal_samples_per_object",
                      absl::StrFormat("must be in [1, 100000], got %d", o.goal_samples_per_object));
  }
  if (o.threads < 1 || o.threads > 64) {
    return FieldError("threads", absl::StrFormat("must be in [1, 64], got %d", o.threads));
  }
  if (!(o.augment_share >= 0.0f && o.augment_share <= 1.0f)) {
    return FieldError("augment_share",
                      absl::StrFormat("must be in [0, 1], got %g", o.augment_share));
  }
  if (!(o.switch_share >= 0.0f && o.switch_share <= 1.0f)) {
    return FieldError("switch_share", absl::StrFormat("must be in [0, 1], got %g", o.switch_share));
  }
  return ValidateRoomOptions(o.room);
}

absl::StatusOr<PlannedClip> PlanClip(const Room& room, uint64_t clip_index, uint64_t seed) {
  if (room.free_points.empty()) {
    return absl::FailedPreconditionError("room: has no free floor points");
  }
  SeededRandom random(Mix(Mix(seed, room.seed), clip_index));
  PlannedClip out;
  out.style = DrawStyle(random.NextBits());
  auto pick_free = [&] { return room.free_points[PickIndex(&random, room.free_points.size())]; };
  LocomotionScript& s = out.script;
  s.start = pick_free();
  s.start_yaw = random.Uniform(-kPi, kPi);
  s.sequence_id = absl::StrFormat("%s-c%d", RoomName(seed, room.seed), clip_index);
  s.moves.push_back(IdleMove(random.Uniform(0.5f, 1.5f)));
  Vec2 here = s.start;

  auto walk_to = [&](const Vec2& to, bool may_run) -> bool {
    std::optional<std::vector<Vec2>> route = Route(*room.navmesh, here, to);
    if (!route.has_value()) return false;
    Move m = FollowMove(*std::move(route));
    float length = 0.0f;
    float sharpest = 0.0f;  // the largest turn between legs [rad]
    Vec2 p = here;
    Vec2 heading = Vec2::Zero();
    for (const Vec2& q : m.route) {
      const Vec2 leg = q - p;
      length += leg.norm();
      if (leg.norm() > 1e-3f) {
        if (heading.norm() > 0.0f) {
          sharpest =
              std::max(sharpest, std::acos(std::clamp(heading.dot(leg.normalized()), -1.0f, 1.0f)));
        }
        heading = leg.normalized();
      }
      p = q;
    }
    // Running only where there is room to speed up and slow down, and no
    // corner a runner would have to take at walking pace.
    m.gait = may_run && length > 3.0f && sharpest < 0.8f && random.Uniform() < 0.7f ? Gait::kRun
                                                                                    : Gait::kWalk;
    s.moves.push_back(std::move(m));
    here = to;
    return true;
  };

  const bool tour = room.interactables.empty() || clip_index % 3 == 2;
  if (tour) {
    const int legs = 2 + static_cast<int>(PickIndex(&random, 3));
    for (int leg = 0; leg < legs; ++leg) {
      for (int attempt = 0; attempt < kMaxPathTries; ++attempt) {
        const Vec2 to = pick_free();
        if ((to - here).norm() > 1.0f && walk_to(to, true)) break;
      }
      if (random.Uniform() < 0.4f) s.moves.push_back(IdleMove(random.Uniform(0.5f, 2.0f)));
    }
  } else {
    bool planned = false;
    // Lying is rarer among a room's goals than sitting: two clips in five
    // lie when the room has a bed (or long sofa).
    std::vector<const RoomPiece*> lie_pieces;
    for (const RoomPiece& piece : room.interactables) {
      for (const RoomGoal& goal : piece.goals) {
        if (goal.action == furniture::GoalAction::kLie) {
          lie_pieces.push_back(&piece);
          break;
        }
      }
    }
    const bool want_lie = !lie_pieces.empty() && random.Uniform() < 0.4f;
    // The room's interaction clips take its pieces in turn first (the
    // pieces the dataset's cycle required come first), so every piece
    // placed is used; a piece with no way there falls back to a draw.
    const uint64_t turn = clip_index - clip_index / 3;
    for (int attempt = 0; attempt < kMaxPathTries && !planned; ++attempt) {
      const size_t count = want_lie ? lie_pieces.size() : room.interactables.size();
      const size_t index = attempt == 0 ? turn % count : PickIndex(&random, count);
      const RoomPiece& piece = want_lie ? *lie_pieces[index] : room.interactables[index];
      std::vector<const RoomGoal*> goals;
      for (const RoomGoal& g : piece.goals) {
        if (!want_lie || g.action == furniture::GoalAction::kLie) goals.push_back(&g);
      }
      const RoomGoal& goal = *goals[PickIndex(&random, goals.size())];
      absl::StatusOr<InteractionTarget> target = ToInteractionTarget(piece, goal, here);
      if (!target.ok()) continue;
      // The approach ends where the navmesh path toward the stand point
      // ends (for lying, at the edge seat ToInteractionTarget chose).
      Vec2 approach = goal.approach_point;
      Vec2 stand = goal.stand_point;
      if (goal.action == furniture::GoalAction::kLie) {
        for (const EdgeSeat& edge : goal.edges) {
          if (edge.position.isApprox(target->edge_position, 1e-4f)) {
            approach = edge.approach_point;
            stand = edge.stand_point;
          }
        }
      }
      std::optional<std::vector<Vec2>> route = Route(*room.navmesh, here, approach);
      if (!route.has_value()) continue;
      {
        const Vec2 last = route->back();
        const Vec2 before = route->size() >= 2 ? (*route)[route->size() - 2] : here;
        const Vec3& f = goal.action == furniture::GoalAction::kLie ? target->edge_forward
                                                                   : target->goal_forward;
        const Vec2 step = last - before, in = -Vec2(f.x(), f.z()).normalized();
        out.approach_deg =
            step.norm() < 1e-4f
                ? 0.0f
                : static_cast<float>(std::acos(std::clamp(step.normalized().dot(in), -1.0f, 1.0f)) *
                                     180.0 / M_PI);
      }
      Move m;
      m.kind = goal.action == furniture::GoalAction::kLie ? Move::Kind::kLie : Move::Kind::kSit;
      m.route = *std::move(route);
      m.target = *std::move(target);
      MeasureSeat(*room.scene, &m.target, m.kind == Move::Kind::kLie);
      m.sit_style = DrawSitStyle(&random, m.target.surface_height);
      m.lie_side = static_cast<LieSide>(PickIndex(&random, 3));
      m.duration_s =
          m.kind == Move::Kind::kLie ? random.Uniform(3.0f, 8.0f) : random.Uniform(2.0f, 6.0f);
      s.moves.push_back(std::move(m));
      here = stand;
      out.object_id = piece.short_id;
      planned = true;
    }
    if (!planned) {
      return absl::NotFoundError(absl::StrFormat("room %d clip %d: no reachable goal in %d tries",
                                                 room.seed, clip_index, kMaxPathTries));
    }
    for (int attempt = 0; attempt < kMaxPathTries; ++attempt) {
      const Vec2 to = pick_free();
      if ((to - here).norm() > 1.0f && walk_to(to, true)) break;
    }
  }
  s.moves.push_back(IdleMove(random.Uniform(0.5f, 1.5f)));
  return out;
}

absl::StatusOr<GenerateReport> GenerateDatasets(const furniture::FurnitureLibrary& library,
                                                const GenerateOptions& options,
                                                std::FILE* progress) {
  if (absl::Status s = ValidateGenerateOptions(options); !s.ok()) return s;
  const auto started = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  std::error_code error;
  std::filesystem::create_directories(options.out_dir, error);
  if (error) {
    return absl::InternalError(absl::StrCat(options.out_dir, ": ", error.message()));
  }
  if (options.write_clips) std::filesystem::create_directories(options.out_dir + "/clips", error);

  GenerateReport report;
  report.motion_path = options.out_dir + "/motionnet.sampds";
  report.goal_path = options.out_dir + "/goalnet.sampds";
  absl::StatusOr<std::unique_ptr<model::MotionDatasetWriter>> motion =
      model::MotionDatasetWriter::Create(report.motion_path);
  if (!motion.ok()) return motion.status();

  std::vector<ClipReport> reports;
  std::vector<ClipPenetration> penetrations;
  // Per object sat or lain on: its clips' measures (the categories' are
  // pooled from these at the end).
  struct ObjectClips {
    GenerateReport::ObjectCount count;
    std::vector<ClipReport> reports;
    std::vector<ClipPenetration> penetrations;
  };
  std::map<std::string, ObjectClips> object_clips;
  // The contact sheet: a seeded reservoir of kSheetPerCategory clips per
  // category, so that every category shows whatever the dataset's size.
  std::map<scene::ObjectCategory, std::vector<SheetFrame>> sheet_frames;
  std::map<scene::ObjectCategory, uint64_t> sheet_seen;
  SeededRandom sheet_random(Mix(options.seed, 0x5ee7));
  std::vector<ContactConsistency> contacts, claimed_contacts;
  std::vector<std::string> train_items, test_items;
  for (const furniture::FurnitureItem& item : library.items) {
    if (item.goals.empty()) continue;
    (item.held_out ? test_items : train_items).push_back(item.short_id);
  }
  uint64_t train_rooms = 0, test_rooms = 0;
  uint64_t room_index = 0;
  int failed_rooms = 0;
  // Twins come on top: the rooms, and so every object the originals cycle
  // through, are the same whatever the augment and switch shares.
  auto original_frames = [&] {
    return report.frames - report.augmented_frames - report.switched_frames;
  };
  while (original_frames() < options.target_frames) {
    RoomOptions room_options = options.room;
    const bool test = room_index % static_cast<uint64_t>(options.test_room_every) ==
                      static_cast<uint64_t>(options.test_room_every - 1);
    room_options.split = test ? ItemSplit::kHeldOut : ItemSplit::kTraining;
    // Each room holds the next kCycledPerRoom objects of its split in turn,
    // so every seat and bed of the library is used, not only the likeliest
    // draws (a few hundred parametric pieces need two a room to be reached).
    const std::vector<std::string>& cycle = test ? test_items : train_items;
    if (!cycle.empty() && room_options.required_items.empty()) {
      const uint64_t turn = test ? test_rooms++ : train_rooms++;
      const size_t count = std::min<size_t>(
          {kCycledPerRoom, cycle.size(), static_cast<size_t>(room_options.max_interactables)});
      for (size_t k = 0; k < count; ++k) {
        room_options.required_items.push_back(cycle[(turn * count + k) % cycle.size()]);
      }
    }
    const uint64_t room_seed = Mix(options.seed, room_index);
    ++room_index;
    absl::StatusOr<Room> room = GenerateRoom(library, room_seed, room_options);
    if (!room.ok() && absl::IsResourceExhausted(room.status()) &&
        room_options.required_items.size() > 1) {
      // Two large pieces may not both fit: the room keeps the first.
      room_options.required_items.resize(1);
      room = GenerateRoom(library, room_seed, room_options);
    }
    if (!room.ok()) {
      if (absl::IsResourceExhausted(room.status()) && ++failed_rooms < kMaxFailedRooms) continue;
      return room.status();
    }
    failed_rooms = 0;
    ++report.rooms;
    if (options.write_clips) {
      SAMP_RETURN_IF_ERROR(WriteRoomFile(
          *room,
          absl::StrCat(options.out_dir, "/clips/", RoomName(options.seed, room->seed), ".room")));
    }
    const model::Split split = test ? model::Split::kTest : model::Split::kTrain;
    std::vector<std::vector<ClipResult>> made =
        MakeClips(library, *room, options.clips_per_room, options);
    std::vector<ClipResult> clips;
    for (std::vector<ClipResult>& results : made) {
      for (ClipResult& c : results) clips.push_back(std::move(c));
    }
    made.clear();
    for (ClipResult& c : clips) {
      if (!c.status.ok()) {
        if (absl::IsNotFound(c.status)) continue;  // a clip with no reachable goal: skip it
        return c.status;
      }
      absl::StatusOr<uint32_t> sequence =
          (*motion)->BeginSequence(c.sequence_id, c.object_id, split);
      if (!sequence.ok()) return sequence.status();
      const size_t frames = c.x.size() / FeatureLayout::kMotionSize;
      std::vector<uint32_t> file_grid(c.grids.size());
      for (size_t g = 0; g < c.grids.size(); ++g) {
        absl::StatusOr<uint32_t> index = (*motion)->AddGrid(c.grids[g]);
        if (!index.ok()) return index.status();
        file_grid[g] = *index;
      }
      for (size_t t = 0; t < frames; ++t) {
        absl::Status added = (*motion)->AddFrame(
            absl::MakeConstSpan(c.x.data() + t * FeatureLayout::kMotionSize,
                                FeatureLayout::kMotionSize),
            absl::MakeConstSpan(c.y.data() + t * FeatureLayout::kMotionSize,
                                FeatureLayout::kMotionSize),
            c.grid[t] == model::kNoGrid ? model::kNoGrid : file_grid[c.grid[t]], c.root[t]);
        if (!added.ok()) return added;
      }
      report.frames += frames;
      (test ? report.test_frames : report.train_frames) += frames;
      if (c.kind == ClipResult::Kind::kScaled) {
        ++report.augmented_clips;
        report.augmented_frames += frames;
      } else if (c.kind == ClipResult::Kind::kSwitched) {
        ++report.switched_clips;
        report.switched_frames += frames;
      }
      if (c.switch_skipped) ++report.switch_skipped;
      for (int a = 0; a < clip::kActionCount; ++a) report.frames_per_action[a] += c.actions[a];
      ++report.clips;
      report.takes += static_cast<uint64_t>(c.takes);
      if (c.takes > 1) ++report.retaken_clips;
      reports.push_back(c.report);
      penetrations.push_back(c.penetration);
      contacts.push_back(c.contacts);
      claimed_contacts.push_back(c.claimed_contacts);
      if (c.kind == ClipResult::Kind::kOriginal && c.approach_deg >= 0.0f) {
        ++report.approaches[std::min<size_t>(3, static_cast<size_t>(c.approach_deg / 45.0f))];
      }
      if (!c.object_id.empty()) {
        ObjectClips& o = object_clips[c.object_id];
        o.count.object_id = c.object_id;
        o.count.category = c.category;
        o.count.test = test;
        ++o.count.clips;
        o.count.frames += frames;
        for (int a = 0; a < clip::kActionCount; ++a) o.count.frames_per_action[a] += c.actions[a];
        o.reports.push_back(c.report);
        o.penetrations.push_back(c.penetration);
        const uint64_t seen = sheet_seen[c.category]++;
        std::vector<SheetFrame>& kept = sheet_frames[c.category];
        const size_t slot = seen < kSheetPerCategory
                                ? seen
                                : PickIndex(&sheet_random, static_cast<size_t>(seen + 1));
        if (slot < kSheetPerCategory && !c.clip.frames.empty()) {
          const Room& where = c.variant.has_value() ? *c.variant : *room;
          SheetFrame frame = MakeSheetFrame(c.clip, InteractionFrame(c.clip), where.inputs,
                                            absl::StrCat(c.object_id, test ? " (test)" : ""));
          if (slot < kept.size()) {
            kept[slot] = std::move(frame);
          } else {
            kept.push_back(std::move(frame));
          }
        }
      }
      if (options.write_clips) {
        const std::string stem = absl::StrCat(options.out_dir, "/clips/", c.sequence_id);
        SAMP_RETURN_IF_ERROR(clip::WriteClipFile(c.clip, stem + ".sampclip"));
        // A twin's own room: `check --room=auto` looks for "<clip>.room"
        // before the room of the clip's name.
        if (c.variant.has_value()) SAMP_RETURN_IF_ERROR(WriteRoomFile(*c.variant, stem + ".room"));
      }
      c = ClipResult();  // frees the clip, its frames and a twin's room
    }
    PrintProgress(progress, original_frames(), options.target_frames, report.rooms, elapsed());
  }
  std::vector<SheetFrame> sheet;
  for (auto& [category, frames] : sheet_frames) {
    for (SheetFrame& f : frames) sheet.push_back(std::move(f));
  }
  if (!sheet.empty()) {
    report.contact_sheet_path = options.out_dir + "/contact_sheet.png";
    SAMP_RETURN_IF_ERROR(
        WriteContactSheet(sheet,
                          absl::StrCat("samp-studio generate --seed=", options.seed, ": ",
                                       sheet.size(), " sampled clips on their furniture, up to ",
                                       kSheetPerCategory, " per category"),
                          report.contact_sheet_path));
  }
  absl::StatusOr<model::MotionDatasetSummary> motion_summary = (*motion)->Finish();
  if (!motion_summary.ok()) return motion_summary.status();
  if (progress != nullptr) std::fprintf(progress, "\n");

  // GoalNet: every seat and bed with goals, in its split.
  absl::StatusOr<std::unique_ptr<model::GoalDatasetWriter>> goals =
      model::GoalDatasetWriter::Create(report.goal_path);
  if (!goals.ok()) return goals.status();
  // Each object's clips pooled, then each category's from its objects.
  std::map<scene::ObjectCategory, GenerateReport::CategoryCount> categories;
  std::map<scene::ObjectCategory, std::vector<ClipReport>> category_reports;
  std::map<scene::ObjectCategory, std::vector<ClipPenetration>> category_penetrations;
  for (auto& [id, o] : object_clips) {
    GenerateReport::ObjectCount& count = o.count;
    count.goals = CombineReports(o.reports).goals;
    count.penetration = PoolPenetration(o.penetrations);
    if (const furniture::FurnitureItem* item = library.Find(id);
        item != nullptr && !item->goals.empty()) {
      count.surface_height = item->goals.front().surface_height;
      for (const furniture::InteractionGoal& goal : item->goals) {
        if (goal.action != furniture::GoalAction::kSit) continue;
        count.seat_front = furniture::SeatFrontDistance(item->mesh, goal, goal.forward);
        break;
      }
    }
    GenerateReport::CategoryCount& c = categories[count.category];
    const bool first = c.train_objects + c.test_objects == 0;
    c.category = count.category;
    (count.test ? c.test_objects : c.train_objects) += 1;
    c.clips += count.clips;
    c.frames += count.frames;
    c.min_surface = first ? count.surface_height : std::min(c.min_surface, count.surface_height);
    c.max_surface = first ? count.surface_height : std::max(c.max_surface, count.surface_height);
    c.min_front = first ? count.seat_front : std::min(c.min_front, count.seat_front);
    c.max_front = first ? count.seat_front : std::max(c.max_front, count.seat_front);
    std::vector<ClipReport>& reports_of = category_reports[count.category];
    reports_of.insert(reports_of.end(), o.reports.begin(), o.reports.end());
    std::vector<ClipPenetration>& penetrations_of = category_penetrations[count.category];
    penetrations_of.insert(penetrations_of.end(), o.penetrations.begin(), o.penetrations.end());
    report.objects.push_back(std::move(count));
  }
  for (const furniture::FurnitureItem& item : library.items) {
    if (item.goals.empty()) continue;
    const model::Split split = item.held_out ? model::Split::kTest : model::Split::kTrain;
    absl::StatusOr<uint32_t> object = (*goals)->AddObject(item.short_id, split);
    if (!object.ok()) return object.status();
    if (absl::Status s = AddGoalSamples(item, *object, options.goal_samples_per_object,
                                        options.seed, goals->get());
        !s.ok()) {
      return s;
    }
    ++report.goal_objects;
    GenerateReport::CategoryCount& c = categories[item.category];
    c.category = item.category;
    c.goal_samples += static_cast<uint64_t>(options.goal_samples_per_object);
  }
  absl::StatusOr<model::GoalDatasetSummary> goal_summary = (*goals)->Finish();
  if (!goal_summary.ok()) return goal_summary.status();
  report.goal_samples = goal_summary->samples;
  report.goal_train_samples = goal_summary->train_samples;
  report.goal_test_samples = goal_summary->test_samples;
  for (auto& [category, count] : categories) {
    if (auto found = category_reports.find(category); found != category_reports.end()) {
      count.goals = CombineReports(found->second).goals;
      count.penetration = PoolPenetration(category_penetrations[category]);
    }
    report.categories.push_back(count);
  }
  report.quality = CombineReports(reports);
  report.penetration = PoolPenetration(penetrations);
  report.contacts = PoolContacts(contacts);
  report.claimed_contacts = PoolContacts(claimed_contacts);
  report.seconds = elapsed();
  return report;
}

}  // namespace samp::studio
