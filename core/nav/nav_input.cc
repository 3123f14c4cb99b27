// NavInputFromScene: which scene triangles Recast walks on.
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"

namespace samp::nav {

NavInput NavInputFromScene(const scene::Scene& scene) {
  bool has_floor = false;
  for (const scene::SceneObject& object : scene.objects()) {
    has_floor = has_floor || object.category == scene::ObjectCategory::kFloor;
  }
  NavInput input;
  for (const scene::SceneObject& object : scene.objects()) {
    // Without a floor object nothing says what the floor is: every surface
    // is offered and Recast's slope and clearance tests decide.
    const bool walkable = !has_floor || object.category == scene::ObjectCategory::kFloor;
    (walkable ? input.walkable : input.obstacles).Append(object.world_mesh);
  }
  input.bounds = input.walkable.Bounds();
  input.bounds.Extend(input.obstacles.Bounds());
  return input;
}

}  // namespace samp::nav
