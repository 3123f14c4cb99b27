// What every character in one scene shares: the scene, its navigation mesh,
// the floor heights and the networks. Immutable after construction and shared
// by all threads (characters hold a shared_ptr to it).
#ifndef SAMP_CORE_MOTION_WORLD_H_
#define SAMP_CORE_MOTION_WORLD_H_

#include <memory>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"

namespace samp::motion {

using geometry::Vec3;

// Heights of the walkable floor: a grid over the scene's horizontal bounds
// holding, per cell, the highest FLOOR-object surface below 0.5 m above the
// scene's lowest floor point (so a table top never counts as floor). A
// scene without FLOOR objects is taken as a level floor at bounds().min.y().
// Thread-safe (immutable).
class FloorMap {
 public:
  static constexpr float kDefaultCellSize = 0.05f;  // [Units: m]
  static constexpr size_t kMaxCells = 16u << 20;

  // Errors: InvalidArgument for a cell size outside [0.01, 1];
  // ResourceExhausted when the grid would exceed kMaxCells.
  static absl::StatusOr<std::unique_ptr<const FloorMap>> Build(const scene::Scene& scene,
                                                               float cell_size = kDefaultCellSize);

  // The floor's world height under (x, z); outside the grid, the height of
  // the nearest cell. Cells no floor triangle covers take the nearest
  // covered cell's height.
  float HeightAt(float x, float z) const;
  // Whether a floor triangle covers the cell of (x, z); true everywhere for
  // a scene without FLOOR objects (a level floor without edges).
  bool Covers(float x, float z) const;

  // Resident size, for the scene store's memory limit: 4 bytes and a bit
  // per cell (a 10 x 10 m scene at 5 cm: 160 KB; up to kMaxCells: 66 MB).
  size_t MemoryBytes() const;

 private:
  FloorMap() = default;
  float min_x_ = 0, min_z_ = 0, cell_size_ = kDefaultCellSize;
  int columns_ = 1, rows_ = 1;
  std::vector<float> heights_;  // rows_ x columns_, row-major (z slowest)
  std::vector<bool> covered_;   // the same cells; empty: all covered
};

// Whether `p` lies inside a WALL object's box (its local bounds placed by
// its pose, so exact for a turned wall).
bool InsideAWall(const scene::Scene& scene, const Vec3& p);

// The engaged region of `object`: where the root of a character at it
// (walking its last steps to it, seated or lying on it, getting up from it)
// may be off the navigation mesh. The mesh keeps a walking root the agent
// radius from everything, but people about to sit stand with their calves
// at the seat, and a seated or lying root is over the object itself. The
// region is the object's world bounds padded horizontally by
// `agent_radius` plus kEngagedPad, where `floor` covers the floor, outside
// every WALL object's world bounds. The controller keeps a root on the
// navmesh or in its object's engaged region (docs/quality.md, "Motion that
// respects the world"); samp-motion-eval counts the same region as the
// navigable floor of a task at that object.
inline constexpr float kEngagedPad = 0.1f;  // [Units: m]
bool InEngagedRegion(const scene::Scene& scene, const FloorMap& floor, float agent_radius,
                     const scene::SceneObject& object, const Vec3& p);

// Everything a Character reads besides its own state. All members non-null.
struct World {
  std::shared_ptr<const scene::Scene> scene;
  std::shared_ptr<const nav::NavMesh> navmesh;  // for the characters' agent size
  std::shared_ptr<const FloorMap> floor;
  std::shared_ptr<const model::MotionNet> motion_net;
  std::shared_ptr<const model::GoalNet> goal_net;
};

// A World over `scene`: its navigation mesh for `agent` (nav::NavMesh::Build
// of NavInputFromScene with default options) and its FloorMap at the default
// cell size, with the given networks. Errors: InvalidArgument naming
// "motion_net" / "goal_net" when null; those of NavMesh::Build and
// FloorMap::Build.
absl::StatusOr<std::shared_ptr<const World>> BuildWorld(
    std::shared_ptr<const scene::Scene> scene, const nav::AgentParams& agent,
    std::shared_ptr<const model::MotionNet> motion_net,
    std::shared_ptr<const model::GoalNet> goal_net);

}  // namespace samp::motion

#endif  // SAMP_CORE_MOTION_WORLD_H_
