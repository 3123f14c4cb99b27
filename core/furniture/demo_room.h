// The shipped demo scene: a furnished room of about 8 x 6 m built from the CC0
// furniture library.
#ifndef SAMP_CORE_FURNITURE_DEMO_ROOM_H_
#define SAMP_CORE_FURNITURE_DEMO_ROOM_H_

#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/furniture/catalog.h"
#include "core/scene/scene.h"

namespace samp::furniture {

// One placed piece of the demo room.
struct PlacedObject {
  std::string id;              // unique in the room, e.g. "sofa"
  scene::ObjectCategory category;
  std::string catalog_id;      // short catalog id, "" for generated geometry
  scene::TriangleMesh local_mesh;  // metres, object-local, floor at y = 0
  geometry::Rigid pose;        // local -> world
};

// The room: floor, four walls, a sofa, an L-shaped sofa, chairs, a bed,
// tables and a few obstacles. Deterministic.
absl::StatusOr<std::vector<PlacedObject>> BuildDemoRoom(const Catalog& catalog);

// Converts placed objects to scene inputs.
std::vector<scene::ObjectInput> ToObjectInputs(const std::vector<PlacedObject>& objects);

}  // namespace samp::furniture

#endif  // SAMP_CORE_FURNITURE_DEMO_ROOM_H_
