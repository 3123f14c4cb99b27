// The furniture library of the studio (issue 4): every seat and bed of a
// catalog, categorised, rescaled to its catalog size, with the interaction
// goals found from its geometry, checked against it, and a fixed held-out
// test set. docs/furniture.md describes the rules and the measured library.
//
// Frames: object-local, as Catalog::LoadModel returns meshes: metres, +Y up,
// centred on x and z, lowest point at y = 0. The front faces +Z, which is
// Sweet Home 3D's convention and holds for every seat and bed of Debian's
// CC0 library (checked on the models, docs/furniture.md): chairs, stools and
// sofas have their backs toward -Z and are entered from +Z; the corner sofas
// have their long back toward -Z and the short arm's back toward -X or +X;
// beds have their headboard toward -Z. FindGoals does not rely on it (it
// finds backs and headboards in the geometry); the convention only breaks
// ties (a backless bench faces +Z, a bed without a headboard has its head
// toward -Z).
//
// A person's frame at a goal: `forward` is where they face, +Y up, left =
// up x forward (the character's +X, core/geometry).
//
// Thread safety: value types and pure functions; BuildFurnitureLibrary reads
// the (thread-safe) catalog.
#ifndef SAMP_CORE_FURNITURE_SEATS_H_
#define SAMP_CORE_FURNITURE_SEATS_H_

#include <string>
#include <string_view>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "core/furniture/catalog.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"
#include "core/scene/object_category.h"

namespace samp::furniture {

enum class GoalAction { kSit, kLie };

// Where a person's pelvis rests on the object and which way they face.
struct InteractionGoal {
  GoalAction action = GoalAction::kSit;
  // The pelvis joint when seated (kPelvisAboveSurface above the seat
  // surface; for lying, above the mattress), object-local. [Units: m]
  geometry::Vec3 position = geometry::Vec3::Zero();
  // Sit: the direction the person faces (horizontal, unit; away from the
  // back). Lie: from the pelvis toward the head (horizontal, unit).
  geometry::Vec3 forward = geometry::Vec3::UnitZ();
  float surface_height = 0.0f;  // [Units: m] seat or mattress top under the goal
  // A backless stool can be sat on facing any way: `forward` is then only a
  // default, and GoalNet's data rotates it freely.
  bool any_direction = false;
  // Sit goals found against a backrest (always for chairs, armchairs and
  // sofas; for stools and benches when they have one). CheckGoal then
  // requires the back behind the goal.
  bool has_back = false;
  // Lie goals: the usable length along `forward` from the pelvis to the
  // headboard / armrest and to the foot end. [Units: m]
  float head_room = 0.0f;
  float foot_room = 0.0f;
  // Sit goals (not any_direction): the armrests beside the seat, where the
  // hands can rest. Found only when there is one on each side of the goal
  // (an armchair; never a sofa's middle seat, nor an end seat with one arm):
  // geometry whose top lies 0.12-0.35 m above surface_height with 0.15 m
  // free above it, its middle 0.20-0.45 m to the left and right of the
  // pelvis, along the first 0.2 m in front of it. CheckGoal then requires
  // the mesh's top within 2 cm of armrest_height at +-armrest_half_width
  // along left (up x forward). Both 0 when none. [Units: m; height
  // object-local like position, half width horizontal from the pelvis to
  // each armrest's middle]
  float armrest_height = 0.0f;
  float armrest_half_width = 0.0f;
  // Sit goals on a high seat (surface_height >= 0.55 m): the top of a foot
  // rung or footrest bar the feet can rest on: near-horizontal geometry
  // 0.15 m .. surface_height - 0.30 m above the floor, at least 0.10 m
  // wide across the feet, from 0.25 m behind the seat's front edge to
  // 0.05 m past it, with 8 cm free above and in front of it. Of several,
  // the one nearest 0.45 m below the seat (where hanging feet are).
  // rung_distance: along `forward` from the pelvis to the rung's front
  // within 0.1 m to each side of the body's midline (may be negative: a
  // small ring under the pelvis). Any-direction goals: a rung at this
  // height must be found facing each of the eight headings CheckGoal
  // tries, and rung_distance is for `forward` (other headings differ by
  // the rung's shape: a square stool's corners are farther). Both 0 when
  // none. [Units: m; height object-local above the floor, distance
  // horizontal from the pelvis]
  float rung_height = 0.0f;
  float rung_distance = 0.0f;
};

// The pelvis joint's height above the surface it rests on. [Units: m]
inline constexpr float kPelvisAboveSurface = 0.10f;

// One catalog piece as the studio uses it.
struct FurnitureItem {
  std::string short_id;  // catalog short id, e.g. "sofa2"
  std::string name;      // catalog name
  // What CategoriseEntry says the piece is.
  scene::ObjectCategory catalog_category = scene::ObjectCategory::kObstacle;
  // What the studio uses it as: catalog_category, except kObstacle for a
  // seat or bed whose goals could not be found (goal_failure says why).
  scene::ObjectCategory category = scene::ObjectCategory::kObstacle;
  scene::TriangleMesh mesh;            // object-local, catalog size
  geometry::Aabb bounds;               // of mesh
  std::vector<InteractionGoal> goals;  // empty for obstacles and tables
  // Seats and beds whose goals could not be found: why, e.g. "no
  // near-horizontal surface of 0.05 m^2 between 0.20 and 0.90 m". Such
  // items are kept as obstacles, never guessed. "" otherwise.
  std::string goal_failure;
  bool held_out = false;  // in the fixed test set: no training data uses it
};

struct FurnitureLibrary {
  std::vector<FurnitureItem> items;  // catalog order
  // Entries left out entirely and why (licence, unloadable model), e.g.
  // "winchesterArmchair: CC-BY 3.0 upstream, not CC0 (docs data.md)".
  std::vector<std::string> excluded;

  // nullptr if absent.
  const FurnitureItem* Find(std::string_view short_id) const;
};

// The category of a catalog entry. Entries of Debian's CC0 library (ids
// "Blend Swap CC-0#...") are looked up in a table by short id, written from
// inspecting each model (seats.cc documents every choice that differs from
// the catalog's name, e.g. "foldingChair" is a backless stool); other
// entries go by their name's head noun (chair, armchair, stool, bench, sofa
// or couch, "corner" sofa, bed, table, desk) and otherwise are kObstacle.
// Excluded entries (ExclusionReason) are categorised like any other.
scene::ObjectCategory CategoriseEntry(const CatalogEntry& entry);

// Why an entry must stay out of the library ("" if it may be used): the CC0
// library's winchesterArmchair and winchesterSofa are CC-BY 3.0 upstream
// (docs data.md).
std::string_view ExclusionReason(const CatalogEntry& entry);

// The goals of a seat or bed from its mesh alone (docs/furniture.md): seat
// surfaces are the large near-horizontal faces at sitting height with free
// space above, the back is the geometry rising behind them, sofas and
// benches get one goal per ~0.55 m of seat width along their length,
// L-shaped sofas goals along both arms, backless stools one any-direction
// goal, beds and long sofas lie goals; sit goals get their armrests and
// foot rung when the geometry has them. Every goal returned passes
// CheckGoal.
// Deterministic; about 1-60 ms per catalog model. Errors: NotFound with the
// reason when no goal fits the geometry; InvalidArgument for a category
// that has no goals, an invalid mesh, or one wider than 10 m.
absl::StatusOr<std::vector<InteractionGoal>> FindGoals(const scene::TriangleMesh& mesh,
                                                       scene::ObjectCategory category);

// Checks a goal against the mesh, independently of how FindGoals found it:
// a surface lies 0.05-0.2 m under the pelvis; nothing of the mesh is inside
// the body's volume (sitting: hips and torso, thighs; lying: legs to
// shoulders; boxes in docs/furniture.md, every heading for any_direction);
// sit goals with a back (chairs, armchairs, sofas, or has_back) have
// geometry behind the torso (-forward) within 0.6 m; armrests, when set,
// have the mesh's top within 2 cm of armrest_height at +-armrest_half_width
// beside the goal (3 of 5 points along the first 0.2 m ahead, each side);
// a rung, when set, has geometry whose top is within 2 cm of rung_height
// (with 8 cm free above) across 6 cm or more of the feet's region, for
// every heading of an any-direction goal, reaching rung_distance +-3 cm
// along forward; lie goals have the surface along head_room and
// foot_room. Errors: FailedPrecondition naming what is wrong;
// InvalidArgument for a non-finite goal, a forward that is not horizontal,
// armrest_height and armrest_half_width not both positive or both 0,
// armrests on an any-direction goal, a negative rung_height, a
// rung_distance without a rung, armrests or a rung on a lie goal, or a
// category without goals.
absl::Status CheckGoal(const scene::TriangleMesh& mesh, scene::ObjectCategory category,
                       const InteractionGoal& goal);

// How far ahead of sit goal `goal`'s pelvis, along `forward` (object-local,
// horizontal unit), the seat ends: the first distance, probing every 2 cm
// on the body's midline and 0.12 m to each side, where the mesh's top at
// or below the seat surface lies more than 8 cm under it (or there is
// none) on all three lines. A person about to sit stands beyond it (the
// studio's stand points). At most 2 m; 0 for a goal that is not a sit
// goal. Deterministic; one pass over the triangles, then only those in the
// probes' corridor.
float SeatFrontDistance(const scene::TriangleMesh& mesh, const InteractionGoal& goal,
                        const geometry::Vec3& forward);

// The fixed held-out set: short ids of CC0 seats and beds reserved for
// testing (7 of 30, about 1 in 5, with at least one chair, sofa and bed;
// chosen once and written in seats.cc). Thread-safe.
const std::vector<std::string_view>& HeldOutIds();

// Loads every entry, categorises it, finds and checks goals. Errors only for
// the catalog itself (none today: a model that fails to load is recorded in
// `excluded`); per-item problems land in goal_failure / excluded.
absl::StatusOr<FurnitureLibrary> BuildFurnitureLibrary(const Catalog& catalog);

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_SEATS_H_
