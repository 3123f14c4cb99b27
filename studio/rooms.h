// Procedurally furnished rooms for the studio's datasets (issue 4): a floor,
// four walls, a few seats and beds of the furniture library with their
// interaction goals, tables and other clutter, every listed goal reachable
// on the room's navmesh.
//
// The pipeline of one room is a sequence of named stages:
//   draw the size -> place the interactable pieces -> place the clutter ->
//   Scene::Build -> NavMesh::Build -> pick a start point -> check every
//   goal's stand point is reachable and, sitting, that the seated body's
//   floor plan (0.15 m behind the pelvis to 0.5 m ahead, 0.25 m to each
//   side) is inside the walls and off the other pieces -> drop the pieces
//   with no such goal and build again.
//
// Frames: world, right-handed, +Y up, metres. The free interior is x in
// [-width/2, width/2], z in [-depth/2, depth/2], floor top at y = 0; the
// walls stand outside it (as in core/furniture/demo_room.h). Object-local
// frames are those of core/furniture/seats.h (front +Z).
//
// Determinism: the same library, seed and options give the same room, bit
// for bit (all draws come from studio::SeededRandom; Recast and the scene
// build are deterministic).
//
// Thread safety: GenerateRoom is a pure function of its inputs (reads the
// library, which must outlive the call only); a Room is immutable once
// returned, and its Scene and NavMesh are thread-safe to query.
#ifndef SAMP_STUDIO_ROOMS_H_
#define SAMP_STUDIO_ROOMS_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/furniture/seats.h"
#include "core/geometry/geometry.h"
#include "core/nav/navmesh.h"
#include "core/scene/object_category.h"
#include "core/scene/scene.h"
#include "studio/locomotion.h"

namespace samp::studio {

// Which interactable library items a room may draw (the train/test split is
// by object: furniture::FurnitureItem::held_out).
enum class ItemSplit { kTraining, kHeldOut, kAny };

struct RoomOptions {
  // Interior size, drawn uniformly. [Units: m] [Limit: 2 .. 30, min <= max]
  float min_width = 4.0f, max_width = 9.0f;  // along x
  float min_depth = 4.0f, max_depth = 8.0f;  // along z
  // Seats and beds asked for; pieces whose goals turn out unreachable are
  // dropped, so a room has between 1 and max_interactables of them.
  // [Limit: 1 .. 16, min <= max]
  int min_interactables = 1, max_interactables = 4;
  // Tables and obstacles. [Limit: 0 .. 32, min <= max]
  int min_clutter = 1, max_clutter = 4;
  ItemSplit split = ItemSplit::kTraining;
  // Only items of these categories are drawn as interactable pieces; empty
  // means every interactable category.
  std::vector<scene::ObjectCategory> interactable_categories;
  // Short ids of interactable items that must be in the room (placed
  // first, in this order; they must satisfy `split` and the categories),
  // e.g. for a dataset that cycles through every training object.
  // [Limit: <= max_interactables]
  std::vector<std::string> required_items;

  // Pieces keep this much floor between their footprints (bounding boxes
  // turned by their yaw) and from the walls. [Units: m] [Limit: 0 .. 1]
  float piece_gap = 0.10f;
  float wall_gap = 0.05f;  // [Units: m] [Limit: 0 .. 1]
  // Share of pieces placed with their back against a wall (turned to face
  // into the room); the others stand anywhere at any yaw. [Limit: 0 .. 1]
  float wall_share = 0.4f;
  // Every sit goal keeps a free square of this half size centred on its
  // stand point: no other piece may cover it. [Units: m] [Limit: 0 .. 1]
  float approach_half_size = 0.3f;

  // The walking character the navmesh is built for, and the thigh length
  // of the body whose stand points are checked (a 1.75 m body's). The
  // stand point is where the root stands before sitting: in front of the
  // seated pelvis by studio::StandDistance (locomotion.h), beyond the
  // seat's front (SitStandPoint).
  nav::AgentParams agent = {0.25f, 1.8f, 0.2f, 45.0f};
  float thigh_length = 0.40f;  // [Units: m] [Limit: 0.1 .. 1]
  // A goal is reachable when the navmesh path from the start ends within
  // this distance of its stand point (a stand point next to a seat lies
  // closer to the furniture than the agent radius, off the navmesh; on a
  // deep seat it lies under the seat's front), in front of it (within 60
  // degrees of the facing), and the straight step from there to the stand
  // point keeps `step_clearance` from every other piece and the walls.
  // [Units: m] [Limit: 0 .. 1]
  float max_approach_gap = 0.45f;
  float step_clearance = 0.10f;  // [Units: m] [Limit: 0 .. 0.5]
  // Lying: where the character sits on the bed's edge first: the pelvis
  // `edge_inset` inside the edge, `edge_height` above the mattress top.
  // The inset is a hip's depth (0.13 m): at 0.2 m the sloping thighs of a
  // person sitting on a high bed cut through its edge (issue 18).
  float edge_inset = 0.13f;   // [Units: m] [Limit: 0 .. 1]
  float edge_height = 0.12f;  // [Units: m] [Limit: 0 .. 0.5]

  // Free floor points listed per room (all reachable from Room::start).
  int free_points = 16;  // [Limit: 0 .. 1024]
  // Work bounds: random poses tried per piece, and whole layouts tried
  // before GenerateRoom gives up (ResourceExhausted).
  int max_pose_tries = 200;  // [Limit: 1 .. 100000]
  int max_layout_tries = 8;  // [Limit: 1 .. 1000]
  scene::SceneBuildOptions scene_options;
};

// Errors: InvalidArgument naming the field, e.g.
// "room_options.max_width: must be in [2, 30] and >= min_width, got 1".
absl::Status ValidateRoomOptions(const RoomOptions& options);

// Lying: a place on the bed's edge to sit on before lying down.
struct EdgeSeat {
  geometry::Vec3 position = geometry::Vec3::Zero();        // seated pelvis, world
  geometry::Vec3 forward = geometry::Vec3::UnitZ();        // out of the bed, horizontal unit
  geometry::Vec2 stand_point = geometry::Vec2::Zero();     // (x, z) in front of it
  geometry::Vec2 approach_point = geometry::Vec2::Zero();  // where the navmesh path ends
};

// One goal of a piece, in world coordinates.
struct RoomGoal {
  size_t goal_index = 0;  // into the library item's goals
  furniture::GoalAction action = furniture::GoalAction::kSit;
  geometry::Vec3 position = geometry::Vec3::Zero();  // pelvis, world [Units: m]
  // Sit: the direction faced; for an any-direction goal the facing this
  // room drew (one whose stand point is reachable). Lie: toward the head.
  geometry::Vec3 forward = geometry::Vec3::UnitZ();
  float surface_height = 0.0f;  // world y of the seat or mattress top
  // Lie: world y of the highest top under the shoulders and head (pillows,
  // a sofa's armrest cushion), measured in the room; 0 when nothing there
  // rises above the mattress.
  float head_rest_height = 0.0f;
  // Sit: the seat's armrests and foot rung (furniture::InteractionGoal),
  // heights in world y, 0 = none.
  float armrest_height = 0.0f;
  float armrest_half_width = 0.0f;  // [Units: m] from the goal to each armrest's middle
  float rung_height = 0.0f;
  float rung_distance = 0.0f;  // [Units: m] from the goal, ahead, to the rung's front
  // Sit: where the root stands before sitting (in front of `position`
  // along `forward`, see RoomOptions::thigh_length) and where the navmesh
  // path toward it ends. Lie: those of the first edge seat.
  geometry::Vec2 stand_point = geometry::Vec2::Zero();
  geometry::Vec2 approach_point = geometry::Vec2::Zero();
  // Lie: the reachable edge seats (one or two: a side blocked by a
  // backrest, a wall or another piece has none).
  std::vector<EdgeSeat> edges;
};

struct RoomPiece {
  std::string id;         // the scene object's id, e.g. "p2_chair2"
  size_t item_index = 0;  // into FurnitureLibrary::items
  std::string short_id;   // the catalog's
  scene::ObjectCategory category = scene::ObjectCategory::kObstacle;  // as built in the scene
  bool held_out = false;
  geometry::Rigid pose = geometry::Rigid::Identity();  // local -> world (a yaw and a floor point)
  float yaw = 0.0f;                                    // [Units: rad] of `pose`
  // The catalog mesh's scale along its local x, y, z (about the local
  // origin, before `pose`): 1 1 1 in generated rooms; other values in the
  // variants of augmented clips (studio/generate.h). [Limit: 0.5 .. 2]
  geometry::Vec3 scale = geometry::Vec3::Ones();
  std::vector<RoomGoal> goals;  // interactable pieces: every goal reachable, never empty
};

struct Room {
  uint64_t seed = 0;
  float width = 0.0f, depth = 0.0f;  // interior [Units: m]
  // What the scene was built from: "floor", "wall_north" (-z), "wall_south",
  // "wall_west" (-x), "wall_east", then the pieces by their ids.
  std::vector<scene::ObjectInput> inputs;
  std::unique_ptr<const scene::Scene> scene;
  std::unique_ptr<const nav::NavMesh> navmesh;
  std::vector<RoomPiece> interactables;  // seats and beds, each with >= 1 goal
  std::vector<RoomPiece> clutter;        // tables and obstacles, no goals
  // A free navmesh point from which every goal was checked, and free floor
  // points reachable from it (snapped onto the navmesh; includes `start`).
  geometry::Vec2 start = geometry::Vec2::Zero();
  std::vector<geometry::Vec2> free_points;
  int layout_tries = 0;  // layouts drawn before this one was kept (>= 1)
};

// Generates the room of `seed`. Library items are used at catalog size;
// a seat or bed qualifies when it has goals and matches options.split and
// options.interactable_categories; clutter comes from the items without
// goals (tables and obstacles) whose footprint sides lie in 0.2 .. 2.5 m
// and height in 0.3 .. 2.4 m (small things stand on tables, not the floor;
// huge ones fill the room). An item with no goals keeps its category
// unless it is interactable, in which case it is built as kObstacle (it
// gets no interaction grid: nothing can be done with it).
// Errors: those of ValidateRoomOptions; NotFound when the library has no
// item for the split and categories, or a required item is missing or
// does not qualify (naming it); ResourceExhausted when max_layout_tries
// layouts all end with no reachable goal or without a required item;
// errors of Scene::Build and NavMesh::Build.
absl::StatusOr<Room> GenerateRoom(const furniture::FurnitureLibrary& library, uint64_t seed,
                                  const RoomOptions& options = {});

// Goal `goal_index` of the piece's library item (at catalog size, placed
// by piece.pose) as a RoomGoal in world coordinates, measured in `scene`
// (a scene holding the piece): position, facing, surface, armrest and rung
// heights as the item's goal gives them, raised by the floor point. A sit
// goal gets its stand point (StandDistance with options.thigh_length); an
// any-direction sit goal faces `facing` (world, horizontal and unit; other
// goals ignore it). A lie goal gets the edge seats on each side that the
// surface reaches and nothing blocks from above (a backrest, an armrest, a
// wall or a neighbour, probed in `scene`), with their stand points, and
// the head rest measured in `scene`; it may have no edge seat. There is no
// reachability test: approach points are the stand points, and where a
// navmesh path ends is the caller's to find (GenerateRoom keeps a goal only
// when its stand point or an edge's is reachable, and sets the approach
// points then). Deterministic (no draws). Errors: InvalidArgument for an
// item or goal index out of range, a scaled piece (RoomPiece::scale other
// than 1 1 1: ScaleTarget scales a target) or a facing that is not
// horizontal and unit where it is used.
absl::StatusOr<RoomGoal> PieceGoal(const furniture::FurnitureLibrary& library,
                                   const RoomPiece& piece, size_t goal_index,
                                   const scene::Scene& scene, const RoomOptions& options,
                                   const geometry::Vec3& facing = geometry::Vec3::UnitZ());

// Where the root stands before sitting on sit goal `goal_index` of `item`
// placed by `pose` (local -> world), facing `forward` (world, horizontal
// unit): in front of the seated pelvis by StandDistance with
// options.thigh_length, beyond the seat's front edge
// (furniture::SeatFrontDistance plus 0.15 m), so a deep seat's stand point
// is not under its cushion. World (x, z). Precondition: the index is in
// range and names a sit goal.
geometry::Vec2 SitStandPoint(const furniture::FurnitureItem& item, size_t goal_index,
                             const geometry::Rigid& pose, const geometry::Vec3& forward,
                             const RoomOptions& options);

// The category a library item is built with in a room: its own, except
// kObstacle for a seat or bed placed as clutter (not `interactable`), which
// would otherwise get an interaction grid nothing uses.
scene::ObjectCategory BuiltCategory(const furniture::FurnitureItem& item, bool interactable);

// The studio's target for `goal` of `piece` (kSit or kLie move): the goal
// pose and, lying, the edge seat whose stand point is nearest to
// `approach_from` (x, z). Errors: FailedPrecondition for a lie goal with
// no edge seat.
absl::StatusOr<InteractionTarget> ToInteractionTarget(const RoomPiece& piece, const RoomGoal& goal,
                                                      const geometry::Vec2& approach_from);

}  // namespace samp::studio

#endif  // SAMP_STUDIO_ROOMS_H_
