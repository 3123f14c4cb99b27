// BuildNavMesh (Recast) and path queries (Detour): the last stage of the scene
// pipeline. The walkable surface is the scene's FLOOR objects (or, when a
// scene has none, every upward-facing surface); everything else is an
// obstacle, so seat and table tops are never walkable.
#ifndef SAMP_CORE_NAV_NAVMESH_H_
#define SAMP_CORE_NAV_NAVMESH_H_

#include <map>
#include <memory>
#include <mutex>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/scene/scene.h"

namespace samp::nav {

using geometry::Vec3;

// The walking character.
struct AgentParams {
  float radius = 0.25f;     // [Units: m] [Limit: 0.05 .. 1.0]
  float height = 1.8f;      // [Units: m] [Limit: 0.5 .. 2.5]
  float max_climb = 0.2f;   // [Units: m] highest step walked onto
  float max_slope_deg = 45.0f;
};

// Validates `agent` against the limits above; errors name the field
// ("agent.radius").
absl::Status ValidateAgent(const AgentParams& agent);

struct NavBuildOptions {
  // Voxel size of the Recast heightfield; 0 = agent radius / 3.
  float cell_size = 0.0f;   // [Units: m]
  float cell_height = 0.02f;  // [Units: m]
  size_t max_heightfield_cells = 16u << 20;  // [Limit: > 0] else ResourceExhausted
};

struct PathLimits {
  int max_search_nodes = 4096;  // Detour node pool: bounds the A* work
  int max_corridor_polys = 512;
  int max_waypoints = 256;
};

struct Path {
  // Start, each corner where the direction changes, end; on the floor.
  std::vector<Vec3> waypoints;
  float length = 0.0f;  // metres along the waypoints
  // The goal is unreachable (or the search ran out of nodes): the path ends
  // at the reachable point nearest to the goal.
  bool partial = false;
  float goal_distance = 0.0f;  // horizontal, requested goal -> end point
};

// What Recast rasterises. Walkable triangles become floor; obstacle triangles
// are solid but never walkable (so seat and table tops stay off the mesh).
struct NavInput {
  scene::TriangleMesh walkable;   // world coordinates
  scene::TriangleMesh obstacles;  // world coordinates
  geometry::Aabb bounds;          // of both meshes
};

// The scene's FLOOR objects are walkable, every other object an obstacle.
// A scene without FLOOR objects marks all its triangles walkable and lets
// Recast's slope test decide (upward faces within max_slope_deg).
NavInput NavInputFromScene(const scene::Scene& scene);

// An immutable navigation mesh for one agent size. FindPath is thread-safe:
// it borrows a Detour query object from an internal pool.
class NavMesh {
 public:
  // Errors: InvalidArgument (bad agent, nothing walkable), ResourceExhausted
  // (heightfield over options.max_heightfield_cells).
  static absl::StatusOr<std::unique_ptr<const NavMesh>> Build(const NavInput& input,
                                                              const AgentParams& agent,
                                                              const NavBuildOptions& options = {});
  ~NavMesh();

  // An obstacle-free path from `start` to `goal`. A goal on or inside
  // furniture is reached at the nearest navigable point next to it.
  // Errors: InvalidArgument naming "start" or "goal" when the point is not
  // finite, outside the scene bounds, or has no navigable floor within 2 m
  // (start only: the goal then yields a partial path).
  absl::StatusOr<Path> FindPath(const Vec3& start, const Vec3& goal,
                                const PathLimits& limits = {}) const;

  const AgentParams& agent() const { return agent_; }
  int polygon_count() const;
  size_t MemoryBytes() const;

  struct Impl;

 private:
  NavMesh(AgentParams agent, std::unique_ptr<Impl> impl);
  AgentParams agent_;
  std::unique_ptr<Impl> impl_;
};

// Navigation meshes of one scene for the agent sizes clients ask for, built
// on first use and kept (at most `max_variants`; sizes are rounded to 1 cm).
// Thread-safe.
class NavMeshSet {
 public:
  NavMeshSet(NavInput input, NavBuildOptions options, size_t max_variants);
  // Error ResourceExhausted when a new size would exceed max_variants.
  absl::StatusOr<std::shared_ptr<const NavMesh>> Get(const AgentParams& agent);
  size_t MemoryBytes() const;

 private:
  NavInput input_;
  NavBuildOptions options_;
  size_t max_variants_;
  mutable std::mutex mu_;
  std::map<std::pair<int, int>, std::shared_ptr<const NavMesh>> meshes_;  // by cm
};

}  // namespace samp::nav

#endif  // SAMP_CORE_NAV_NAVMESH_H_
