#include "studio/rooms.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "core/base/status_macros.h"
#include "studio/style.h"

namespace samp::studio {
namespace {

using furniture::FurnitureItem;
using furniture::FurnitureLibrary;
using furniture::GoalAction;
using furniture::InteractionGoal;
using geometry::Aabb;
using geometry::Rigid;
using geometry::Vec2;
using geometry::Vec3;
using scene::ObjectCategory;

constexpr float kPi = 3.14159265358979f;
constexpr float kWallThickness = 0.1f;   // [Units: m]
constexpr float kWallHeight = 2.6f;      // [Units: m]
constexpr float kFloorThickness = 0.1f;  // [Units: m]
// Clutter stands on the floor: smaller things belong on tables, larger
// ones would fill the room. [Units: m]
constexpr float kMinClutterSide = 0.2f, kMaxClutterSide = 2.5f;
constexpr float kMinClutterHeight = 0.3f, kMaxClutterHeight = 2.4f;
// A navmesh point snaps onto itself; one on furniture or too close to it
// snaps elsewhere. [Units: m]
constexpr float kSnapTolerance = 0.01f;
// Start points tried when the first leaves some piece unreachable (it may
// lie in a pocket between furniture and a wall).
constexpr int kMaxStarts = 4;
constexpr int kMaxStartDraws = 64;
// Facings tried for an any-direction seat, a quarter-eighth turn apart.
constexpr int kAnyDirectionFacings = 8;
// A high bed's edge seat perches nearer the edge (PlaceGoal).
constexpr float kHighEdgePerch = 0.32f;  // [Units: m of inset per m of height]
constexpr float kMinEdgeInset = 0.05f;   // [Units: m]
// The seated body's floor plan, in the goal's frame (metres from the
// pelvis): from the back of the torso to past the knees, and the arms'
// reach to either side. Walls and other pieces must stay out of it: a
// stool in a corner has room for the seat but not for the shoulders.
constexpr float kBodyBehind = 0.15f, kBodyAhead = 0.50f, kBodySide = 0.25f;
// Rebuilds after dropping pieces: removing furniture only frees floor, so
// one is normally enough; the bound guards against a navmesh that
// re-triangulates differently.
constexpr int kMaxRebuilds = 3;
// Is there geometry above a bed's edge (a sofa's back, an armrest, a
// neighbour)? Probed at these heights above the mattress, this close.
constexpr float kEdgeProbeHeights[] = {0.15f, 0.35f};
constexpr float kEdgeProbeClearance = 0.04f;  // [Units: m]
constexpr float kEdgeProbeStep = 0.05f;       // [Units: m]
constexpr float kStepSample = 0.05f;          // [Units: m] along the last step
// The last step toward a stand point keeps within 60 degrees of the
// facing's reverse.
constexpr float kMinStepCosine = 0.5f;

Vec2 Xz(const Vec3& p) { return Vec2(p.x(), p.z()); }

Vec3 OnFloor(const Vec2& p) { return Vec3(p.x(), 0.0f, p.y()); }

// A rectangle on the floor: centre, unit axes (u, v) and half extents
// along them.
struct Footprint {
  Vec2 centre = Vec2::Zero();
  Vec2 u = Vec2::UnitX();
  Vec2 v = Vec2::UnitY();
  Vec2 half = Vec2::Zero();

  float Radius(const Vec2& axis) const {
    return half.x() * std::fabs(u.dot(axis)) + half.y() * std::fabs(v.dot(axis));
  }
  // Separating axis test: the rectangles are closer than `margin` along
  // every candidate axis.
  bool Overlaps(const Footprint& o, float margin) const {
    const Vec2 d = o.centre - centre;
    for (const Vec2& axis : {u, v, o.u, o.v}) {
      if (std::fabs(d.dot(axis)) > Radius(axis) + o.Radius(axis) + margin) return false;
    }
    return true;
  }
  float Distance(const Vec2& p) const {
    const Vec2 d = p - centre;
    const float dx = std::max(0.0f, std::fabs(d.dot(u)) - half.x());
    const float dz = std::max(0.0f, std::fabs(d.dot(v)) - half.y());
    return std::hypot(dx, dz);
  }
  // Inside the axis-aligned box |x| <= hx, |z| <= hz.
  bool InsideBox(float hx, float hz) const {
    return Radius(Vec2::UnitX()) <= hx - std::fabs(centre.x()) &&
           Radius(Vec2::UnitY()) <= hz - std::fabs(centre.y());
  }
};

// The footprint of local bounds placed by `pose` (a yaw and a floor point).
Footprint PlacedFootprint(const Aabb& local, const Rigid& pose) {
  Footprint f;
  const Vec3 c = local.Centre();
  f.centre = Xz(pose * Vec3(c.x(), 0.0f, c.z()));
  f.u = Xz(pose.linear() * Vec3::UnitX()).normalized();
  f.v = Xz(pose.linear() * Vec3::UnitZ()).normalized();
  const Vec3 size = local.Size();
  f.half = Vec2(size.x() / 2, size.z() / 2);
  return f;
}

// The square kept free around a stand point, aligned with the facing.
Footprint ApproachZone(const Vec2& stand_point, const Vec2& facing, float half) {
  Footprint f;
  f.centre = stand_point;
  f.v = facing.normalized();
  f.u = Vec2(f.v.y(), -f.v.x());
  f.half = Vec2(half, half);
  return f;
}

scene::ObjectInput Generated(std::string id, ObjectCategory category, const Vec3& min,
                             const Vec3& max) {
  scene::ObjectInput input;
  input.id = std::move(id);
  input.category = category;
  input.local_mesh = scene::BoxMesh(min, max);
  return input;
}

// Floor slab and walls around the interior, as the demo room builds them.
std::vector<scene::ObjectInput> Shell(float width, float depth) {
  const float hx = width / 2, hz = depth / 2, t = kWallThickness, h = kWallHeight;
  std::vector<scene::ObjectInput> shell;
  shell.push_back(Generated("floor", ObjectCategory::kFloor,
                            Vec3(-hx - t, -kFloorThickness, -hz - t), Vec3(hx + t, 0.0f, hz + t)));
  // North and south span the corners; west and east fit between them.
  shell.push_back(Generated("wall_north", ObjectCategory::kWall, Vec3(-hx - t, 0.0f, -hz - t),
                            Vec3(hx + t, h, -hz)));
  shell.push_back(Generated("wall_south", ObjectCategory::kWall, Vec3(-hx - t, 0.0f, hz),
                            Vec3(hx + t, h, hz + t)));
  shell.push_back(
      Generated("wall_west", ObjectCategory::kWall, Vec3(-hx - t, 0.0f, -hz), Vec3(-hx, h, hz)));
  shell.push_back(
      Generated("wall_east", ObjectCategory::kWall, Vec3(hx, 0.0f, -hz), Vec3(hx + t, h, hz)));
  return shell;
}

std::string SceneId(size_t index, const std::string& short_id) {
  std::string id = absl::StrCat("p", index, "_");
  for (char c : short_id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '.' || c == '-';
    id.push_back(ok ? c : '_');
  }
  // Scene ids hold at most 128 characters.
  if (id.size() > 128) id.resize(128);
  return id;
}

Aabb BoundsOf(const FurnitureItem& item) {
  return item.bounds.Empty() ? item.mesh.Bounds() : item.bounds;
}

bool HasSitGoalWithFacing(const FurnitureItem& item) {
  for (const InteractionGoal& g : item.goals) {
    if (g.action == GoalAction::kSit && !g.any_direction) return true;
  }
  return false;
}

bool Qualifies(const FurnitureItem& item, const RoomOptions& options) {
  if (item.goals.empty() || item.mesh.triangles.empty() || !scene::IsInteractable(item.category)) {
    return false;
  }
  if (options.split == ItemSplit::kTraining && item.held_out) return false;
  if (options.split == ItemSplit::kHeldOut && !item.held_out) return false;
  if (options.interactable_categories.empty()) return true;
  return std::find(options.interactable_categories.begin(), options.interactable_categories.end(),
                   item.category) != options.interactable_categories.end();
}

bool IsClutter(const FurnitureItem& item) {
  if (!item.goals.empty() || item.mesh.triangles.empty()) return false;
  const Vec3 size = BoundsOf(item).Size();
  return size.x() >= kMinClutterSide && size.x() <= kMaxClutterSide &&
         size.z() >= kMinClutterSide && size.z() <= kMaxClutterSide &&
         size.y() >= kMinClutterHeight && size.y() <= kMaxClutterHeight;
}

// Geometry just above the mattress beside a bed's edge (a backrest, an
// armrest, a wall or a neighbour) leaves no room to sit there.
bool EdgeBlocked(const scene::Scene& scene, const Vec3& edge, const Vec3& outward,
                 float surface_height, float reach) {
  for (float h : kEdgeProbeHeights) {
    for (float t = 0.0f; t <= reach + 1e-4f; t += kEdgeProbeStep) {
      Vec3 q = edge + t * outward;
      q.y() = surface_height + h;
      if (scene.SurfaceDistance(q) < kEdgeProbeClearance || scene.PenetrationDepth(q) > 0.0f) {
        return true;
      }
    }
  }
  return false;
}

// How far from `from` along the horizontal unit `direction` the surface
// at `surface_height` goes on (at most `limit`): probes walk out until no
// geometry lies within 12 cm under the surface height there (a mattress
// top dips and bulges by several centimetres).
float SurfaceExit(const scene::Scene& scene, const Vec3& from, const Vec3& direction,
                  float surface_height, float limit) {
  constexpr float kStep = 0.02f;
  for (float d = 0.0f; d < limit; d += kStep) {
    bool under = false;
    for (float depth : {0.02f, 0.07f, 0.12f}) {
      Vec3 q = from + d * direction;
      q.y() = surface_height - depth;
      under = under || scene.PenetrationDepth(q) > 0.0f || scene.SurfaceDistance(q) <= 0.03f;
    }
    if (!under) return d;
  }
  return limit;
}

// The top of whatever lies under a lying body's shoulders and head
// (pillows), above `surface_height`: probes on three lines along the body
// from 0.25 m past the pelvis toward the head, each scanned down from
// kMaxHeadRestRise. 0 when nothing rises 1 cm above the mattress.
float HeadRestHeight(const scene::Scene& scene, const Vec3& pelvis, const Vec3& toward_head,
                     float surface_height, float head_room) {
  const Vec3 along = Vec3(toward_head.x(), 0.0f, toward_head.z()).normalized();
  const Vec3 lateral = Vec3::UnitY().cross(along);
  const float reach = std::min(0.7f, head_room - 0.05f);
  float top = surface_height;
  for (float d = 0.25f; d <= reach + 1e-4f; d += 0.05f) {
    for (float side : {-0.15f, 0.0f, 0.15f}) {
      const Vec3 xz = pelvis + d * along + side * lateral;
      for (float y = surface_height + kMaxHeadRestRise; y > top; y -= 0.01f) {
        const Vec3 q(xz.x(), y, xz.z());
        if (scene.PenetrationDepth(q) > 0.0f || scene.SurfaceDistance(q) < 0.01f) {
          top = y;
          break;
        }
      }
    }
  }
  return top > surface_height + 0.01f ? top : 0.0f;
}

// How far in front of sit goal `goal`'s pelvis the root stands, for a seat
// whose front is `seat_front` ahead of it: one rule for the rooms, their
// placement and the twins (the body's own StandDistance, a 1.75 m body's
// thigh and scale, with the seat front that keeps the calves out of a deep
// seat).
float SitStandDistance(const InteractionGoal& goal, float seat_front, const RoomOptions& options) {
  return StandDistance(options.thigh_length, goal.surface_height, seat_front, 1.0f);
}

// The seat front of goal `g` of `item` facing `local_forward` (object-local).
float LocalSeatFront(const FurnitureItem& item, size_t g, const Vec3& local_forward) {
  return furniture::SeatFrontDistance(item.mesh, item.goals[g], local_forward);
}

// The world form of goal `g` of `item` placed by `pose` in `scene` (see
// PieceGoal, which checks the arguments this takes on trust).
RoomGoal PlaceGoal(const FurnitureItem& item, size_t g, const Rigid& pose,
                   const scene::Scene& scene, const RoomOptions& options, const Vec3& facing) {
  const InteractionGoal& goal = item.goals[g];
  const float floor_y = pose.translation().y();
  RoomGoal out;
  out.goal_index = g;
  out.action = goal.action;
  out.position = pose * goal.position;
  out.surface_height = goal.surface_height + floor_y;
  // 0 means none: only a feature that is there moves with the floor.
  out.armrest_height = goal.armrest_height > 0.0f ? goal.armrest_height + floor_y : 0.0f;
  out.armrest_half_width = goal.armrest_half_width;
  out.rung_height = goal.rung_height > 0.0f ? goal.rung_height + floor_y : 0.0f;
  out.rung_distance = goal.rung_distance;
  Vec3 local_forward = Vec3(goal.forward.x(), 0.0f, goal.forward.z());
  if (local_forward.norm() < 1e-6f) local_forward = Vec3::UnitZ();
  local_forward.normalize();
  out.forward = pose.linear() * local_forward;
  if (goal.action == GoalAction::kSit) {
    if (goal.any_direction) out.forward = facing;
    out.stand_point = SitStandPoint(item, g, pose, out.forward, options);
    out.approach_point = out.stand_point;
    return out;
  }
  // Lying: an edge seat on each side of the bed across `forward`, at the
  // mattress edge (from the item's bounds) less the inset. Above knee
  // height the feet still reach the floor only with the thighs sloping
  // down, which cut through the edge unless the pelvis perches nearer it:
  // the inset shrinks by kHighEdgePerch a metre of height over 0.5 m, to
  // kMinEdgeInset.
  const float inset =
      std::max(std::min(options.edge_inset, kMinEdgeInset),
               options.edge_inset - kHighEdgePerch * std::max(0.0f, goal.surface_height - 0.5f));
  const Aabb local = BoundsOf(item);
  const Vec3 lateral = Vec3::UnitY().cross(local_forward).normalized();
  for (float sign : {1.0f, -1.0f}) {
    const Vec3 out_dir = sign * lateral;
    // Distance from the goal to the bounds along out_dir (a unit
    // horizontal vector), by slab.
    float exit = geometry::kInfinity;
    for (int axis : {0, 2}) {
      const float d = out_dir[axis];
      if (std::fabs(d) < 1e-6f) continue;
      const float bound = d > 0 ? local.max[axis] : local.min[axis];
      exit = std::min(exit, (bound - goal.position[axis]) / d);
    }
    if (!std::isfinite(exit) || exit <= inset) continue;
    // The bounds are the edge only where the surface reaches them: an
    // L-shaped sofa's box spans its empty corner, and an edge there would
    // seat the character on air. Such a side has no edge seat.
    if (SurfaceExit(scene, out.position, pose.linear() * out_dir, out.surface_height, exit) <
        exit - inset) {
      continue;
    }
    Vec3 edge_local = goal.position + (exit - inset) * out_dir;
    edge_local.y() = goal.surface_height + options.edge_height;
    EdgeSeat edge;
    edge.position = pose * edge_local;
    edge.forward = pose.linear() * out_dir;
    if (EdgeBlocked(scene, edge.position, edge.forward, out.surface_height, inset + 0.1f)) {
      continue;
    }
    edge.stand_point =
        Xz(edge.position) +
        StandDistance(options.thigh_length, goal.surface_height, 0.0f, 0.0f) * Xz(edge.forward);
    edge.approach_point = edge.stand_point;
    out.edges.push_back(edge);
  }
  if (!out.edges.empty()) {
    out.head_rest_height =
        HeadRestHeight(scene, out.position, out.forward, out.surface_height, goal.head_room);
    out.stand_point = out.edges.front().stand_point;
    out.approach_point = out.edges.front().approach_point;
  }
  return out;
}

// A piece during layout.
struct Placement {
  size_t item_index = 0;
  bool interactable = false;
  Rigid pose = Rigid::Identity();
  float yaw = 0.0f;
  Footprint footprint;
  std::vector<Footprint> zones;  // approach squares of its sit goals
};

class RoomGenerator {
 public:
  RoomGenerator(const FurnitureLibrary& library, uint64_t seed, const RoomOptions& options)
      : library_(library), options_(options), seed_(seed), rng_(seed) {}

  absl::StatusOr<Room> Generate() {
    std::vector<size_t> seats, clutter;
    for (size_t i = 0; i < library_.items.size(); ++i) {
      if (Qualifies(library_.items[i], options_)) seats.push_back(i);
      if (IsClutter(library_.items[i])) clutter.push_back(i);
    }
    if (seats.empty()) {
      return absl::NotFoundError(
          "room: the furniture library has no seat or bed with goals for the requested split "
          "and categories");
    }
    std::vector<size_t> required;
    for (const std::string& id : options_.required_items) {
      size_t found = library_.items.size();
      for (size_t i = 0; i < library_.items.size(); ++i) {
        if (library_.items[i].short_id == id) found = i;
      }
      if (found == library_.items.size()) {
        return absl::NotFoundError(
            absl::StrCat("room_options.required_items: '", id, "' is not in the library"));
      }
      if (!Qualifies(library_.items[found], options_)) {
        return absl::NotFoundError(absl::StrCat(
            "room_options.required_items: '", id,
            "' is not a seat or bed with goals of the requested split and categories"));
      }
      required.push_back(found);
    }

    for (int layout = 1; layout <= options_.max_layout_tries; ++layout) {
      SAMP_ASSIGN_OR_RETURN(std::optional<Room> room, TryLayout(seats, clutter, required));
      if (room.has_value()) {
        room->layout_tries = layout;
        return std::move(*room);
      }
    }
    return absl::ResourceExhaustedError(absl::StrCat(
        "room seed ", seed_, ": no layout in ", options_.max_layout_tries,
        " tries had a reachable goal", required.empty() ? "" : " and every required item"));
  }

 private:
  // One layout: nullopt when it ends with no reachable piece or without a
  // required one.
  absl::StatusOr<std::optional<Room>> TryLayout(const std::vector<size_t>& seats,
                                                const std::vector<size_t>& clutter,
                                                const std::vector<size_t>& required) {
    width_ = rng_.Uniform(options_.min_width, options_.max_width);
    depth_ = rng_.Uniform(options_.min_depth, options_.max_depth);
    placements_.clear();

    const int wanted =
        std::max(rng_.UniformInt(options_.min_interactables, options_.max_interactables),
                 static_cast<int>(required.size()));
    for (int k = 0; k < wanted; ++k) {
      const bool is_required = static_cast<size_t>(k) < required.size();
      const size_t item =
          is_required ? required[k] : seats[rng_.UniformInt(0, static_cast<int>(seats.size()) - 1)];
      std::optional<Placement> p = Place(item, /*interactable=*/true);
      if (p.has_value()) {
        placements_.push_back(std::move(*p));
      } else if (is_required) {
        return std::optional<Room>();
      }
    }
    if (placements_.empty()) return std::optional<Room>();
    if (!clutter.empty()) {
      const int pieces = rng_.UniformInt(options_.min_clutter, options_.max_clutter);
      for (int k = 0; k < pieces; ++k) {
        const size_t item = clutter[rng_.UniformInt(0, static_cast<int>(clutter.size()) - 1)];
        std::optional<Placement> p = Place(item, /*interactable=*/false);
        if (p.has_value()) placements_.push_back(std::move(*p));
      }
    }
    // Ids follow the order of placement, and stay with a piece when others
    // are dropped.
    ids_.clear();
    for (size_t i = 0; i < placements_.size(); ++i) {
      ids_.push_back(SceneId(i, library_.items[placements_[i].item_index].short_id));
    }
    std::vector<bool> kept(placements_.size(), true);

    for (int build = 0; build <= kMaxRebuilds; ++build) {
      Room room;
      room.seed = seed_;
      room.width = width_;
      room.depth = depth_;
      room.inputs = Shell(width_, depth_);
      for (size_t i = 0; i < placements_.size(); ++i) {
        if (!kept[i]) continue;
        const Placement& p = placements_[i];
        const FurnitureItem& item = library_.items[p.item_index];
        scene::ObjectInput input;
        input.id = ids_[i];
        input.category = BuiltCategory(item, p.interactable);
        input.local_mesh = item.mesh;
        input.pose = p.pose;
        room.inputs.push_back(std::move(input));
      }
      SAMP_ASSIGN_OR_RETURN(room.scene, scene::Scene::Build(room.inputs, options_.scene_options));
      SAMP_ASSIGN_OR_RETURN(
          room.navmesh, nav::NavMesh::Build(nav::NavInputFromScene(*room.scene), options_.agent));

      // Goals of every kept interactable piece from the best start point.
      std::vector<std::optional<RoomPiece>> best;
      std::optional<Vec2> best_start;
      int best_reached = -1, pieces = 0;
      for (size_t i = 0; i < placements_.size(); ++i)
        pieces += kept[i] && placements_[i].interactable;
      int draws = 0;
      for (int s = 0; s < kMaxStarts && best_reached < pieces; ++s) {
        std::optional<Vec2> start;
        while (!start.has_value() && draws < kMaxStartDraws) {
          ++draws;
          start = FreeFloorAt(*room.navmesh, DrawInteriorPoint());
        }
        if (!start.has_value()) break;
        std::vector<std::optional<RoomPiece>> reached;
        int count = 0;
        for (size_t i = 0; i < placements_.size(); ++i) {
          if (!kept[i] || !placements_[i].interactable) {
            reached.emplace_back();
            continue;
          }
          reached.push_back(CheckGoals(i, kept, *start, room));
          count += reached.back().has_value();
        }
        if (count > best_reached) {
          best_reached = count;
          best = std::move(reached);
          best_start = start;
        }
      }
      if (!best_start.has_value() || best_reached <= 0) return std::optional<Room>();

      bool dropped = false;
      for (size_t i = 0; i < placements_.size(); ++i) {
        if (kept[i] && placements_[i].interactable && !best[i].has_value()) {
          kept[i] = false;
          dropped = true;
        }
      }
      if (dropped) {
        for (size_t r : required) {
          bool present = false;
          for (size_t i = 0; i < placements_.size(); ++i) {
            present = present || (kept[i] && placements_[i].item_index == r);
          }
          if (!present) return std::optional<Room>();
        }
        continue;  // rebuild without the dropped pieces
      }

      room.start = *best_start;
      for (size_t i = 0; i < placements_.size(); ++i) {
        if (!kept[i]) continue;
        if (placements_[i].interactable) {
          room.interactables.push_back(std::move(*best[i]));
        } else {
          room.clutter.push_back(PieceOf(i, room.inputs));
        }
      }
      CollectFreePoints(&room);
      return std::optional<Room>(std::move(room));
    }
    return std::optional<Room>();
  }

  Vec2 DrawInteriorPoint() {
    const float hx = width_ / 2 - options_.agent.radius;
    const float hz = depth_ / 2 - options_.agent.radius;
    const float x = rng_.Uniform(-hx, hx);
    const float z = rng_.Uniform(-hz, hz);
    return Vec2(x, z);
  }

  // The navmesh point at `p` if `p` is free floor (it snaps onto itself).
  static std::optional<Vec2> FreeFloorAt(const nav::NavMesh& navmesh, const Vec2& p) {
    absl::StatusOr<nav::Path> path = navmesh.FindPath(OnFloor(p), OnFloor(p));
    if (!path.ok()) return std::nullopt;
    const Vec2 snapped = Xz(path->waypoints.front());
    if ((snapped - p).norm() >= kSnapTolerance) return std::nullopt;
    return snapped;
  }

  // A pose for `item` that keeps its footprint (and the approach squares of
  // its sit goals) inside the room and clear of the pieces placed so far.
  std::optional<Placement> Place(size_t item_index, bool interactable) {
    const FurnitureItem& item = library_.items[item_index];
    const Aabb local = BoundsOf(item);
    const bool faces_room = interactable && HasSitGoalWithFacing(item);
    const float hx = width_ / 2 - options_.wall_gap, hz = depth_ / 2 - options_.wall_gap;
    for (int attempt = 0; attempt < options_.max_pose_tries; ++attempt) {
      Placement p;
      p.item_index = item_index;
      p.interactable = interactable;
      Vec2 centre;
      if (rng_.Uniform() < options_.wall_share) {
        // Back (-Z) to one of the walls, front facing into the room.
        const int wall = rng_.UniformInt(0, 3);
        constexpr float kWallYaw[] = {0.0f, kPi, kPi / 2, -kPi / 2};  // north, south, west, east
        p.yaw = kWallYaw[wall];
        p.pose = geometry::YawTranslation(p.yaw, Vec3::Zero());
        const Footprint f = PlacedFootprint(local, p.pose);
        const float rx = f.Radius(Vec2::UnitX()), rz = f.Radius(Vec2::UnitY());
        const float along = rng_.Uniform();
        if (wall < 2) {
          if (rx > hx) continue;
          centre = Vec2((2 * along - 1) * (hx - rx), wall == 0 ? -hz + rz : hz - rz);
        } else {
          if (rz > hz) continue;
          centre = Vec2(wall == 2 ? -hx + rx : hx - rx, (2 * along - 1) * (hz - rz));
        }
      } else {
        p.yaw = rng_.Uniform(-kPi, kPi);
        p.pose = geometry::YawTranslation(p.yaw, Vec3::Zero());
        const Footprint f = PlacedFootprint(local, p.pose);
        const float rx = f.Radius(Vec2::UnitX()), rz = f.Radius(Vec2::UnitY());
        if (rx > hx || rz > hz) continue;
        const float x = rng_.Uniform(-(hx - rx), hx - rx);
        const float z = rng_.Uniform(-(hz - rz), hz - rz);
        centre = Vec2(x, z);
        // Seats face into the room: their front toward its centre.
        if (faces_room && f.v.dot(-centre) <= 0.0f) continue;
      }
      // Move the footprint's centre (which need not be the local origin) to
      // `centre`.
      const Vec3 c = local.Centre();
      const Vec2 offset = Xz(p.pose.linear() * Vec3(c.x(), 0.0f, c.z()));
      p.pose = geometry::YawTranslation(p.yaw, OnFloor(centre - offset));
      p.footprint = PlacedFootprint(local, p.pose);
      if (!p.footprint.InsideBox(hx + 1e-4f, hz + 1e-4f)) continue;
      bool fits = true;
      if (interactable) {
        for (size_t gi = 0; gi < item.goals.size(); ++gi) {
          const InteractionGoal& g = item.goals[gi];
          if (g.action != GoalAction::kSit || g.any_direction) continue;
          const Vec2 forward = Xz(p.pose.linear() * g.forward).normalized();
          const Vec2 stand = Xz(p.pose * g.position) +
                             SitStandDistance(g, SeatFront(p.item_index, gi), options_) * forward;
          Footprint zone = ApproachZone(stand, forward, options_.approach_half_size);
          fits = fits && zone.InsideBox(width_ / 2, depth_ / 2);
          p.zones.push_back(zone);
        }
      }
      for (const Placement& q : placements_) {
        if (!fits) break;
        fits = !p.footprint.Overlaps(q.footprint, options_.piece_gap);
        for (const Footprint& z : q.zones) fits = fits && !p.footprint.Overlaps(z, 0.0f);
        for (const Footprint& z : p.zones) fits = fits && !z.Overlaps(q.footprint, 0.0f);
      }
      if (fits) return p;
    }
    return std::nullopt;
  }

  RoomPiece PieceOf(size_t i, const std::vector<scene::ObjectInput>& inputs) const {
    const Placement& p = placements_[i];
    const FurnitureItem& item = library_.items[p.item_index];
    RoomPiece piece;
    piece.id = ids_[i];
    piece.item_index = p.item_index;
    piece.short_id = item.short_id;
    for (const scene::ObjectInput& input : inputs) {
      if (input.id == piece.id) piece.category = input.category;
    }
    piece.held_out = item.held_out;
    piece.pose = p.pose;
    piece.yaw = p.yaw;
    return piece;
  }

  // Whether the root can walk from `start` to `stand`: a complete navmesh
  // path ending near it, then a straight step that clears every other
  // kept piece and the walls. Sets *approach to the path's end.
  bool Reachable(const Room& room, size_t own, const std::vector<bool>& kept, const Vec2& start,
                 const Vec2& stand, const Vec2& facing, Vec2* approach) const {
    const float c = options_.step_clearance;
    if (std::fabs(stand.x()) > width_ / 2 - c || std::fabs(stand.y()) > depth_ / 2 - c) {
      return false;
    }
    absl::StatusOr<nav::Path> path = room.navmesh->FindPath(OnFloor(start), OnFloor(stand));
    if (!path.ok() || path->partial) return false;
    const Vec2 end = Xz(path->waypoints.back());
    const float gap = (stand - end).norm();
    if (gap > options_.max_approach_gap) return false;
    // The last step comes from in front: a path ending beside or behind the
    // piece would step through it.
    if (gap > kSnapTolerance && (end - stand).dot(facing.normalized()) < kMinStepCosine * gap) {
      return false;
    }
    const int samples = 1 + static_cast<int>(std::ceil(gap / kStepSample));
    for (int s = 0; s <= samples; ++s) {
      const Vec2 q = end + (stand - end) * (static_cast<float>(s) / samples);
      for (size_t i = 0; i < placements_.size(); ++i) {
        if (i == own || !kept[i]) continue;
        if (placements_[i].footprint.Distance(q) < c) return false;
      }
    }
    *approach = end;
    return true;
  }

  // The seat front of a fixed-facing goal, measured once per item and goal
  // (placement tries many poses).
  float SeatFront(size_t item_index, size_t g) {
    auto [it, added] = seat_fronts_.emplace(std::make_pair(item_index, g), 0.0f);
    if (added) {
      const FurnitureItem& item = library_.items[item_index];
      it->second = LocalSeatFront(item, g, item.goals[g].forward);
    }
    return it->second;
  }

  // Whether the seated body's floor plan (kBodyBehind .. kBodyAhead, +-
  // kBodySide) at `pelvis` facing `facing` lies inside the walls and off
  // every other kept piece.
  bool SeatedBodyFits(size_t own, const std::vector<bool>& kept, const Vec2& pelvis,
                      const Vec2& facing) const {
    Footprint body;
    body.v = facing.normalized();
    body.u = Vec2(body.v.y(), -body.v.x());
    body.centre = pelvis + (kBodyAhead - kBodyBehind) / 2 * body.v;
    body.half = Vec2(kBodySide, (kBodyAhead + kBodyBehind) / 2);
    if (!body.InsideBox(width_ / 2, depth_ / 2)) return false;
    for (size_t i = 0; i < placements_.size(); ++i) {
      if (i != own && kept[i] && body.Overlaps(placements_[i].footprint, 0.0f)) return false;
    }
    return true;
  }

  // The piece with its reachable goals, or nullopt if it has none.
  std::optional<RoomPiece> CheckGoals(size_t i, const std::vector<bool>& kept, const Vec2& start,
                                      const Room& room) {
    const Placement& p = placements_[i];
    const FurnitureItem& item = library_.items[p.item_index];
    RoomPiece piece = PieceOf(i, room.inputs);
    for (size_t g = 0; g < item.goals.size(); ++g) {
      const InteractionGoal& goal = item.goals[g];
      if (goal.action == GoalAction::kSit) {
        // Any-direction seats: try facings from a drawn one round the circle.
        const int facings = goal.any_direction ? kAnyDirectionFacings : 1;
        const float yaw0 = goal.any_direction ? rng_.Uniform(-kPi, kPi) : 0.0f;
        for (int k = 0; k < facings; ++k) {
          const float yaw = yaw0 + 2 * kPi * k / facings;
          RoomGoal out = PlaceGoal(item, g, p.pose, *room.scene, options_,
                                   Vec3(std::sin(yaw), 0.0f, std::cos(yaw)));
          if (SeatedBodyFits(i, kept, Xz(out.position), Xz(out.forward)) &&
              Reachable(room, i, kept, start, out.stand_point, Xz(out.forward),
                        &out.approach_point)) {
            piece.goals.push_back(std::move(out));
            break;
          }
        }
        continue;
      }
      RoomGoal out = PlaceGoal(item, g, p.pose, *room.scene, options_, Vec3::UnitZ());
      std::vector<EdgeSeat> reachable;
      for (EdgeSeat& edge : out.edges) {
        if (Reachable(room, i, kept, start, edge.stand_point, Xz(edge.forward),
                      &edge.approach_point)) {
          reachable.push_back(edge);
        }
      }
      if (reachable.empty()) continue;
      out.edges = std::move(reachable);
      out.stand_point = out.edges.front().stand_point;
      out.approach_point = out.edges.front().approach_point;
      piece.goals.push_back(std::move(out));
    }
    if (piece.goals.empty()) return std::nullopt;
    return piece;
  }

  void CollectFreePoints(Room* room) {
    room->free_points.push_back(room->start);
    const int wanted = options_.free_points;
    for (int draw = 0;
         draw < 8 * wanted + 64 && static_cast<int>(room->free_points.size()) < std::max(wanted, 1);
         ++draw) {
      const std::optional<Vec2> p = FreeFloorAt(*room->navmesh, DrawInteriorPoint());
      if (!p.has_value()) continue;
      absl::StatusOr<nav::Path> path = room->navmesh->FindPath(OnFloor(room->start), OnFloor(*p));
      if (path.ok() && !path->partial) room->free_points.push_back(*p);
    }
    if (wanted == 0) room->free_points.clear();
  }

  const FurnitureLibrary& library_;
  const RoomOptions& options_;
  const uint64_t seed_;
  SeededRandom rng_;
  std::map<std::pair<size_t, size_t>, float> seat_fronts_;
  float width_ = 0.0f, depth_ = 0.0f;
  std::vector<Placement> placements_;
  std::vector<std::string> ids_;
};

absl::Status FieldError(absl::string_view field, absl::string_view rule, float value) {
  return absl::InvalidArgumentError(
      absl::StrCat("room_options.", field, ": must be ", rule, ", got ", value));
}

absl::Status CheckRange(absl::string_view field, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {
    return FieldError(field, absl::StrCat("in [", lo, ", ", hi, "]"), value);
  }
  return absl::OkStatus();
}

absl::Status CheckPair(absl::string_view min_field, float min, absl::string_view max_field,
                       float max, float lo, float hi) {
  SAMP_RETURN_IF_ERROR(CheckRange(min_field, min, lo, hi));
  if (!(max >= lo && max <= hi && max >= min)) {
    return FieldError(max_field, absl::StrCat("in [", lo, ", ", hi, "] and >= ", min_field), max);
  }
  return absl::OkStatus();
}

}  // namespace

absl::Status ValidateRoomOptions(const RoomOptions& o) {
  SAMP_RETURN_IF_ERROR(CheckPair("min_width", o.min_width, "max_width", o.max_width, 2, 30));
  SAMP_RETURN_IF_ERROR(CheckPair("min_depth", o.min_depth, "max_depth", o.max_depth, 2, 30));
  SAMP_RETURN_IF_ERROR(CheckPair("min_interactables", static_cast<float>(o.min_interactables),
                                 "max_interactables", static_cast<float>(o.max_interactables), 1,
                                 16));
  SAMP_RETURN_IF_ERROR(CheckPair("min_clutter", static_cast<float>(o.min_clutter), "max_clutter",
                                 static_cast<float>(o.max_clutter), 0, 32));
  if (o.required_items.size() > static_cast<size_t>(o.max_interactables)) {
    return FieldError("required_items", "at most max_interactables items",
                      static_cast<float>(o.required_items.size()));
  }
  SAMP_RETURN_IF_ERROR(CheckRange("piece_gap", o.piece_gap, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("wall_gap", o.wall_gap, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("wall_share", o.wall_share, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("approach_half_size", o.approach_half_size, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("thigh_length", o.thigh_length, 0.1f, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("max_approach_gap", o.max_approach_gap, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("step_clearance", o.step_clearance, 0, 0.5f));
  SAMP_RETURN_IF_ERROR(CheckRange("edge_inset", o.edge_inset, 0, 1));
  SAMP_RETURN_IF_ERROR(CheckRange("edge_height", o.edge_height, 0, 0.5f));
  SAMP_RETURN_IF_ERROR(CheckRange("free_points", static_cast<float>(o.free_points), 0, 1024));
  SAMP_RETURN_IF_ERROR(
      CheckRange("max_pose_tries", static_cast<float>(o.max_pose_tries), 1, 100000));
  SAMP_RETURN_IF_ERROR(
      CheckRange("max_layout_tries", static_cast<float>(o.max_layout_tries), 1, 1000));
  if (absl::Status s = nav::ValidateAgent(o.agent); !s.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("room_options.", s.message()));
  }
  return absl::OkStatus();
}

absl::StatusOr<Room> GenerateRoom(const FurnitureLibrary& library, uint64_t seed,
                                  const RoomOptions& options) {
  SAMP_RETURN_IF_ERROR(ValidateRoomOptions(options));
  RoomGenerator generator(library, seed, options);
  return generator.Generate();
}

Vec2 SitStandPoint(const FurnitureItem& item, size_t goal_index, const Rigid& pose,
                   const Vec3& forward, const RoomOptions& options) {
  const InteractionGoal& goal = item.goals[goal_index];
  const float front = LocalSeatFront(item, goal_index, pose.linear().transpose() * forward);
  return Xz(pose * goal.position) +
         SitStandDistance(goal, front, options) * Xz(forward).normalized();
}

absl::StatusOr<RoomGoal> PieceGoal(const FurnitureLibrary& library, const RoomPiece& piece,
                                   size_t goal_index, const scene::Scene& scene,
                                   const RoomOptions& options, const Vec3& facing) {
  if (piece.item_index >= library.items.size()) {
    return absl::InvalidArgumentError(absl::StrCat("piece.item_index: ", piece.item_index,
                                                   " is not in the library (", library.items.size(),
                                                   " items)"));
  }
  const FurnitureItem& item = library.items[piece.item_index];
  if (goal_index >= item.goals.size()) {
    return absl::InvalidArgumentError(absl::StrCat("goal_index: ", goal_index,
                                                   " is out of range ('", item.short_id, "' has ",
                                                   item.goals.size(), " goals)"));
  }
  if (piece.scale != Vec3::Ones()) {
    return absl::InvalidArgumentError(
        absl::StrCat("piece.scale: '", piece.id,
                     "' is scaled; goals are placed at catalog size (ScaleTarget "
                     "scales a target)"));
  }
  const InteractionGoal& goal = item.goals[goal_index];
  if (goal.action == GoalAction::kSit && goal.any_direction &&
      !(std::fabs(facing.y()) < 1e-4f && std::fabs(facing.norm() - 1.0f) < 1e-4f)) {
    return absl::InvalidArgumentError(absl::StrCat("facing: must be horizontal and unit, got (",
                                                   facing.x(), ", ", facing.y(), ", ", facing.z(),
                                                   ")"));
  }
  return PlaceGoal(item, goal_index, piece.pose, scene, options, facing);
}

scene::ObjectCategory BuiltCategory(const FurnitureItem& item, bool interactable) {
  return interactable || !scene::IsInteractable(item.category) ? item.category
                                                               : ObjectCategory::kObstacle;
}

absl::StatusOr<InteractionTarget> ToInteractionTarget(const RoomPiece& piece, const RoomGoal& goal,
                                                      const Vec2& approach_from) {
  InteractionTarget target;
  target.object_id = piece.id;
  target.object_transform = piece.pose;
  target.goal_position = goal.position;
  target.goal_forward = goal.forward;
  target.surface_height = goal.surface_height;
  if (goal.action == GoalAction::kSit) {
    target.armrest_height = goal.armrest_height;
    target.armrest_half_width = goal.armrest_half_width;
    target.rung_height = goal.rung_height;
    target.rung_distance = goal.rung_distance;
    return target;
  }
  if (goal.edges.empty()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "room piece '", piece.id, "' goal ", goal.goal_index, ": a lie goal without an edge seat"));
  }
  const EdgeSeat* nearest = &goal.edges.front();
  for (const EdgeSeat& edge : goal.edges) {
    if ((edge.stand_point - approach_from).norm() < (nearest->stand_point - approach_from).norm()) {
      nearest = &edge;
    }
  }
  target.edge_position = nearest->position;
  target.edge_forward = nearest->forward;
  target.head_rest_height = goal.head_rest_height;
  return target;
}

}  // namespace samp::studio
