// The shipped demo scene: a furnished room of 8 x 6 m built from the CC0
// furniture library.
#ifndef SAMP_CORE_FURNITURE_DEMO_ROOM_H_
#define SAMP_CORE_FURNITURE_DEMO_ROOM_H_

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/furniture/catalog.h"
#include "core/scene/scene.h"

namespace samp::furniture {

// The room's free interior is x in [-kDemoRoomWidth/2, +kDemoRoomWidth/2],
// z in [-kDemoRoomDepth/2, +kDemoRoomDepth/2], centred on the origin, floor
// top at y = 0; the walls stand outside it. [Units: m]
inline constexpr float kDemoRoomWidth = 8.0f;
inline constexpr float kDemoRoomDepth = 6.0f;
inline constexpr float kDemoWallThickness = 0.1f;
inline constexpr float kDemoWallHeight = 2.6f;
inline constexpr float kDemoFloorThickness = 0.1f;

// One placed piece of the demo room.
struct PlacedObject {
  std::string id;  // unique in the room, e.g. "sofa"
  scene::ObjectCategory category = scene::ObjectCategory::kObstacle;
  std::string catalog_id;          // short catalog id, "" for generated geometry
  scene::TriangleMesh local_mesh;  // metres, object-local, floor at y = 0
  geometry::Rigid pose = geometry::Rigid::Identity();  // local -> world
};

// The room: a floor slab ("floor", top at y = 0), four walls ("wall_north"
// at -z, "wall_south", "wall_west" at -x, "wall_east"), a sofa ("sofa"), an
// L-shaped corner sofa ("corner_sofa"), three chairs around a dining table
// ("chair_1".."chair_3", "dining_table"), a bed with a bedside table ("bed",
// "bedside_table") and obstacles ("bookcase", "plant", "shelves"). Pieces
// are turned by multiples of 90 degrees about +Y, keep at least 5 cm from the
// walls and 0.9 m corridors between the groups, so that a character of radius
// 0.25 m can walk from the centre of the room to every seat and the bed.
// Deterministic: the same catalog gives the same room.
// Errors: NotFound if the catalog lacks a model the room uses; errors of
// Catalog::LoadModel.
absl::StatusOr<std::vector<PlacedObject>> BuildDemoRoom(const Catalog& catalog);

// Converts placed objects to scene inputs (same ids, categories, meshes and
// poses).
std::vector<scene::ObjectInput> ToObjectInputs(const std::vector<PlacedObject>& objects);

// The demo room of the default CC0 library (kDefaultCc0Library) built as a
// scene with default SceneBuildOptions: what the studio's room recordings,
// the controller's tests and samp-motion-eval run in. Errors: those of
// Catalog::Open (NotFound without the library), BuildDemoRoom and
// scene::Scene::Build.
absl::StatusOr<std::unique_ptr<const scene::Scene>> BuildDemoScene();

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_DEMO_ROOM_H_
