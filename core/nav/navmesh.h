// BuildNavMesh (Recast) and path queries (Detour): the last stage of the scene
// pipeline. The walkable surface is the scene's FLOOR objects (or, when a
// scene has none, every upward-facing surface); everything else is an
// obstacle, so seat and table tops are never walkable.
#ifndef SAMP_CORE_NAV_NAVMESH_H_
#define SAMP_CORE_NAV_NAVMESH_H_

#include <cstddef>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"

namespace samp::scene {
class Scene;  // core/scene/scene.h; only NavInputFromScene needs it
}  // namespace samp::scene

namespace samp::nav {

using geometry::Vec3;

// The walking character.
struct AgentParams {
  float radius = 0.25f;         // [Units: m] [Limit: 0.05 .. 1.0]
  float height = 1.8f;          // [Units: m] [Limit: 0.5 .. 2.5]
  float max_climb = 0.2f;       // [Units: m] [Limit: 0 .. 0.5, < height] highest step walked onto
  float max_slope_deg = 45.0f;  // [Units: degrees] [Limit: 0 .. 85]
};

// Validates `agent` against the limits above. Errors: InvalidArgument naming
// the field, e.g. "agent.radius: must be in [0.05, 1], got 2".
absl::Status ValidateAgent(const AgentParams& agent);

struct NavBuildOptions {
  // Voxel size of the Recast heightfield; 0 = min(agent radius / 3, 1/12 m).
  // Paths keep the agent radius exactly, but detour around obstacle corners
  // by up to about one cell.
  float cell_size = 0.0f;     // [Units: m] [Limit: 0, or 0.01 .. 0.5]
  float cell_height = 0.02f;  // [Units: m] [Limit: 0.01 .. 0.1]
  // Columns of the heightfield (width x depth in cells).
  size_t max_heightfield_cells = 16u << 20;  // [Limit: > 0] else ResourceExhausted
  // Work beyond the columns: surfaces stacked above one another cost the
  // square of their count per column (Recast's span lists and filters walk
  // neighbour columns). Rasterisation runs in chunks and stops once the
  // spans (16 bytes each) pass max_spans; then the sum over the columns of
  // their spans squared must be within max_layer_work (a floor slab: 4 a
  // column; 12 slabs over 100 x 100 m: 2 G, 6 s). max_seconds bounds what
  // neither sees (many tiny triangles stacked in a few columns), checked
  // between stages and chunks. Over any: ResourceExhausted naming it.
  double max_spans = 64e6;        // [Limit: > 0]
  double max_layer_work = 256e6;  // [Limit: > 0]
  double max_seconds = 60;        // [Units: s] [Limit: > 0]
};

// The Recast heightfield NavMesh::Build allocates for input bounds `bounds`
// and `agent`: its cell size (options.cell_size, else the automatic one)
// and its columns, width x depth in cells, counted in double so that a huge
// scene cannot overflow. A build's time and memory grow with its columns
// (about 0.3 us and 50 bytes each on a flat floor, docs/reliability.md), so
// callers use this to refuse a build before they pay for it.
struct HeightfieldSize {
  float cell_size = 0.0f;  // [Units: m]
  double width = 1.0;      // cells along x, >= 1
  double depth = 1.0;      // cells along z, >= 1
  double columns() const { return width * depth; }
};
HeightfieldSize HeightfieldSizeFor(const geometry::Aabb& bounds, const AgentParams& agent,
                                   const NavBuildOptions& options);

// Bounds on the work of one FindPath; out-of-range values are InvalidArgument
// naming the field ("limits.max_search_nodes").
struct PathLimits {
  // Bounds the search work: states of the corridor A* (points on polygon
  // edges) and nodes of Detour's search for the nearest reachable point.
  int max_search_nodes = 4096;   // [Limit: 4 .. 65535]
  int max_corridor_polys = 512;  // [Limit: 1 .. 65535] polygons along the path
  int max_waypoints = 256;       // [Limit: 2 .. 65535] a longer path is cut and partial
};

struct Path {
  // Start (snapped onto the mesh), each corner where the direction changes,
  // end; all on the floor (heights from the detail mesh, which Recast rounds
  // up by less than options.cell_height). At least two points: start and end
  // coincide when the goal snaps onto the start.
  std::vector<Vec3> waypoints;
  float length = 0.0f;  // metres along the waypoints
  // The goal is unreachable, has no navigable floor within 2 m, or a limit
  // cut the search (nodes, corridor, waypoints): the path ends at the
  // reachable point nearest to the goal that the bounded search found.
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
  // Runs Recast over one tile covering input.bounds. Errors: InvalidArgument
  // (bad agent or options, naming the field; empty or non-finite input;
  // nothing walkable for this agent), ResourceExhausted (heightfield over
  // options.max_heightfield_cells, or more polygon vertices than one Detour
  // tile holds), Internal (a Recast/Detour stage failed; message from its log),
  // Cancelled (`abandoned`, asked between the stages, said to stop: nobody
  // waits for the mesh any more).
  static absl::StatusOr<std::unique_ptr<const NavMesh>> Build(
      const NavInput& input, const AgentParams& agent, const NavBuildOptions& options = {},
      const std::function<bool()>& abandoned = nullptr);
  ~NavMesh();

  // An obstacle-free path from `start` to `goal` (world coordinates, metres)
  // that keeps at least agent().radius from every obstacle. A goal on or
  // inside furniture is reached at the nearest navigable point next to it
  // (not partial). Errors: InvalidArgument naming "start" or "goal" when the
  // point is not finite or lies outside the input bounds (padded by 0.5 m
  // horizontally; from 0.5 m below to agent height above vertically), or
  // "start" when it has no navigable floor within 2 m (for the goal that
  // yields a partial path); InvalidArgument naming "limits.*" for bad
  // limits. Thread-safe.
  absl::StatusOr<Path> FindPath(const Vec3& start, const Vec3& goal,
                                const PathLimits& limits = {}) const;

  // The navigable point nearest to `p` horizontally, within `max_distance`
  // (and an agent height above or below), on the floor. Errors:
  // InvalidArgument naming "point" (not finite, or outside the volume
  // FindPath accepts) or "max_distance" (outside [0.01, 10] m); NotFound
  // when no navigable floor lies within max_distance. Thread-safe.
  absl::StatusOr<Vec3> NearestNavigable(const Vec3& p, float max_distance = 2.0f) const;

  // Where a body walking from `start` straight toward `end` ends up when it
  // may not leave the navigable surface: it slides along the mesh's
  // boundary (Detour's moveAlongSurface), so the result is on the mesh and
  // at most |end - start| from the start. `start` is first snapped to the
  // nearest navigable point (within 2 m); the height is the floor's. The
  // walk is short-range (Detour explores at most a few dozen polygons):
  // meant for one frame's or one step's movement. `end` may lie outside the
  // scene. Errors: InvalidArgument naming "start" as FindPath's (also when
  // it has no navigable floor within 2 m) or "end" when not finite.
  // Thread-safe.
  absl::StatusOr<Vec3> MoveAlongSurface(const Vec3& start, const Vec3& end) const;

  const AgentParams& agent() const { return agent_; }
  int polygon_count() const;
  // Navmesh tile data plus the pooled query objects.
  size_t MemoryBytes() const;

  struct Impl;

 private:
  NavMesh(AgentParams agent, std::unique_ptr<Impl> impl);
  AgentParams agent_;
  std::unique_ptr<Impl> impl_;
};

// Navigation meshes of one scene for the agent sizes clients ask for, built
// on first use and kept: at most `max_variants` of them, and at most
// `max_total_columns` heightfield columns (HeightfieldSizeFor) over all of
// them together, so that the work one scene can cause is bounded however
// many agent sizes are asked for (a smaller radius means finer cells: a
// 0.05 m agent's heightfield has 25 times the default agent's columns).
// Both are checked before a build starts. Radius, height and climb are
// rounded to 1 cm and the slope to 1 degree; the mesh is built for the
// rounded agent (NavMesh::agent()). Thread-safe: concurrent Gets of a new
// size build it once, outside the lock; other sizes are served meanwhile.
class NavMeshSet {
 public:
  NavMeshSet(NavInput input, NavBuildOptions options, size_t max_variants,
             size_t max_total_columns);
  // Errors: those of ValidateAgent and NavMesh::Build (a failed or abandoned
  // build is not kept and frees what it reserved; `abandoned` is passed to a
  // build this call starts); ResourceExhausted when a new size would exceed
  // max_variants, or its columns with those of the sizes built or being
  // built would exceed max_total_columns (the message names the figures).
  absl::StatusOr<std::shared_ptr<const NavMesh>> Get(
      const AgentParams& agent, const std::function<bool()>& abandoned = nullptr);
  // The input meshes plus every built variant.
  size_t MemoryBytes() const;

 private:
  using Key = std::tuple<int, int, int, int>;  // radius, height, climb (cm), slope (deg)
  using Result = absl::StatusOr<std::shared_ptr<const NavMesh>>;

  const NavInput input_;
  const NavBuildOptions options_;
  const size_t max_variants_;
  const size_t max_total_columns_;
  mutable std::mutex mu_;
  std::map<Key, std::shared_future<Result>> meshes_;  // guarded by mu_
  double columns_ = 0;  // guarded by mu_; of meshes_' sizes, built or being built
};

}  // namespace samp::nav

#endif  // SAMP_CORE_NAV_NAVMESH_H_
