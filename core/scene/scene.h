// A built scene: repaired object meshes, the occupancy field, interaction
// grids for interactable objects, and geometric queries. Built once per
// SetScene, then immutable and shared by all threads.
#ifndef SAMP_CORE_SCENE_SCENE_H_
#define SAMP_CORE_SCENE_SCENE_H_

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "core/scene/interaction_grid.h"
#include "core/scene/mesh.h"
#include "core/scene/mesh_repair.h"
#include "core/scene/object_category.h"
#include "core/scene/occupancy.h"

namespace samp::scene {

// One object as the client described it, its mesh already in object-local
// coordinates (see LocalFromFile).
struct ObjectInput {
  std::string id;
  ObjectCategory category = ObjectCategory::kObstacle;
  TriangleMesh local_mesh;
  geometry::Rigid pose = geometry::Rigid::Identity();  // local -> world
};

struct SceneBuildOptions {
  float occupancy_cell_size = 0.05f;   // [Units: m] [Limit: 0.01 .. 1]
  size_t max_occupancy_cells = 64u << 20;  // [Limit: > 0] else ResourceExhausted
  size_t max_total_triangles = 4'000'000;  // [Limit: > 0] else ResourceExhausted
  RepairOptions repair;
};

struct SceneObject {
  std::string id;
  ObjectCategory category;
  geometry::Rigid pose;        // local -> world
  geometry::Aabb local_bounds;  // of the repaired mesh, object-local
  geometry::Aabb world_bounds;
  TriangleMesh world_mesh;     // repaired
  RepairReport repair;
  std::optional<InteractionGrid> grid;  // set iff IsInteractable(category)
};

class SurfaceIndex;  // CGAL distance structure; defined in scene_index.h

class Scene {
 public:
  // Repairs every mesh, builds the occupancy field over all non-floor
  // geometry and the interaction grid of each interactable object.
  // Errors: InvalidArgument naming the object ("objects[3] 'sofa': ...") for
  // empty/degenerate meshes, duplicate ids or non-finite poses;
  // ResourceExhausted when over `options` limits.
  static absl::StatusOr<std::unique_ptr<const Scene>> Build(std::vector<ObjectInput> objects,
                                                            const SceneBuildOptions& options);
  ~Scene();

  const std::vector<SceneObject>& objects() const { return objects_; }
  // nullptr if no object has that id.
  const SceneObject* FindObject(std::string_view id) const;
  // Bounds of all geometry (floor included).
  const geometry::Aabb& bounds() const { return bounds_; }
  const OccupancyField& occupancy() const { return *occupancy_; }
  size_t triangle_count() const;

  // Distance from `p` to the nearest non-floor surface (metres).
  float SurfaceDistance(const Vec3& p) const;
  // How deep `p` lies inside non-floor geometry: the distance to the nearest
  // surface if `p` is inside a solid, else 0. Thread-safe.
  float PenetrationDepth(const Vec3& p) const;

  // Approximate resident size, for the scene store's memory limit.
  size_t MemoryBytes() const;

 private:
  Scene();
  std::vector<SceneObject> objects_;
  geometry::Aabb bounds_;
  std::unique_ptr<OccupancyField> occupancy_;
  std::unique_ptr<SurfaceIndex> surface_index_;
};

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_SCENE_H_
