// A built scene: repaired object meshes, the occupancy field, interaction
// grids for interactable objects, and geometric queries. Built once per
// SetScene, then immutable and shared by all threads.
#ifndef SAMP_CORE_SCENE_SCENE_H_
#define SAMP_CORE_SCENE_SCENE_H_

#include <memory>
#include <optional>
#include <string>
#include <string_view>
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
  float occupancy_cell_size = 0.05f;       // [Units: m] [Limit: 0.01 .. 1]
  size_t max_occupancy_cells = 64u << 20;  // [Limit: > 0] else ResourceExhausted
  size_t max_total_triangles = 4'000'000;  // [Limit: > 0] else ResourceExhausted
  // The voxeliser's work bound (see VoxelizeOptions).
  size_t max_distance_evaluations = 1u << 28;  // [Limit: > 0] else ResourceExhausted
  RepairOptions repair;
};

struct SceneObject {
  std::string id;
  ObjectCategory category;
  geometry::Rigid pose;         // local -> world, as the client sent it
  geometry::Aabb local_bounds;  // of the repaired mesh, object-local
  geometry::Aabb world_bounds;
  TriangleMesh world_mesh;  // repaired
  RepairReport repair;
  // Set iff IsInteractable(category). Its box_to_world is the object's
  // frame (front +Z, FindObjectFrame), which need not be `pose`.
  std::optional<InteractionGrid> grid;
};

class SurfaceIndex;  // CGAL distance structure; defined in scene_index.h

// FLOOR objects are the walkable surface: they are kept (world_mesh, bounds,
// navigation) but take no part in occupancy, SurfaceDistance or
// PenetrationDepth, so standing on the floor is not a collision.
class Scene {
 public:
  // Validates and repairs every mesh (RepairMesh), places it by its pose,
  // voxelises all non-floor geometry (VoxelizeMeshes: see its comment for
  // how inside is decided, and why one closed mesh around the whole room
  // would make the room solid), indexes the non-floor triangles for
  // distance queries and precomputes the interaction grid of each
  // interactable object over the box FindObjectFrame finds from its placed
  // geometry and the walls and objects around it (object_frame.h): front
  // +Z, whatever rotation, up axis or mirror its upload carried.
  // Ids must be non-empty, unique, at most 128 characters of
  // [A-Za-z0-9_.-]; poses finite rigid transforms.
  // Errors: InvalidArgument naming the object ("objects[3] 'sofa': ...") for
  // bad ids, categories, poses and empty/degenerate meshes, or naming the
  // option; ResourceExhausted when over `options` limits.
  static absl::StatusOr<std::unique_ptr<const Scene>> Build(std::vector<ObjectInput> objects,
                                                            const SceneBuildOptions& options);
  ~Scene();

  const std::vector<SceneObject>& objects() const { return objects_; }
  // nullptr if no object has that id. O(number of objects).
  const SceneObject* FindObject(std::string_view id) const;
  // Bounds of all geometry (floor included).
  const geometry::Aabb& bounds() const { return bounds_; }
  // Over the non-floor geometry padded by two cells; empty if there is none.
  const OccupancyField& occupancy() const { return *occupancy_; }
  // Triangles of all repaired world meshes, floor included.
  size_t triangle_count() const;

  // Distance from `p` to the nearest non-floor surface (metres, exact over
  // the repaired triangles); geometry::kInfinity if there is no non-floor
  // geometry. Thread-safe.
  float SurfaceDistance(const Vec3& p) const;
  // How deep `p` lies inside non-floor geometry: the distance to the nearest
  // surface if `p` is inside a solid (the occupancy field's inside flag of
  // the cell holding `p`, so resolved to one cell), else 0. Thread-safe.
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
