// Where samp-motion-eval's runs start in a room that has no fixed starts:
// points drawn from a seed on the navigable floor, away from the object the
// run goes to, with random headings.
//
// Frames: world, +Y up, metres; headings in degrees about +Y, 0 faces +Z
// (core/motion/character.h). Thread safety: pure functions; the navmesh and
// floor map are only queried (thread-safe).
#ifndef SAMP_TOOLS_MOTION_EVAL_STARTS_H_
#define SAMP_TOOLS_MOTION_EVAL_STARTS_H_

#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "core/geometry/geometry.h"
#include "core/motion/world.h"
#include "core/nav/navmesh.h"
#include "core/scene/scene.h"

namespace samp::motion_eval {

struct Start {
  float x = 0.0f, z = 0.0f;  // [Units: m] on the floor
  float heading_deg = 0.0f;  // [Units: degrees] about +Y, 0 faces +Z
};

struct StartOptions {
  // Horizontal distance from the target's footprint (FootprintDistance,
  // metrics.h). [Units: m] [Limit: >= 0]
  float min_target_distance = 1.5f;
  // A drawn point counts as on the navigable floor when
  // NavMesh::NearestNavigable finds a point this close to it; it is then
  // moved there. [Units: m] [Limit: 0.01 .. 10]
  float on_mesh_tolerance = 0.01f;
  int max_draws = 100000;  // [Limit: > 0] points tried before giving up
};

// `count` starts for runs toward `target` (null: no distance condition).
// Each is the next point of a uniform draw over `area`'s x-z rectangle
// (the floor's bounds) that lies on the navigable floor, outside the
// footprint of every object of `scene` but its floors (Recast finds floor
// with headroom inside a closed piece taller than the agent: an island no
// path reaches) and at least options.min_target_distance from the target's
// footprint (FootprintDistance, metrics.h), with a heading
// uniform in [-180, 180). The draws come from base::SeededRandom seeded by
// `seed` and the target's id, so start r does not depend on `count` (a
// longer list extends a shorter one) nor on the other tasks of a run, and
// sitting and lying on one object start from the same points.
// Errors: InvalidArgument naming "count" (negative) or "area" (empty);
// ResourceExhausted when options.max_draws draws yield fewer than `count`
// starts (naming the target).
absl::StatusOr<std::vector<Start>> DrawStarts(const scene::Scene& scene,
                                              const nav::NavMesh& navmesh,
                                              const motion::FloorMap& floor,
                                              const geometry::Aabb& area,
                                              const scene::SceneObject* target, uint64_t seed,
                                              int count, const StartOptions& options = {});

// The x-z bounds of the scene's FLOOR objects (all geometry's when it has
// none), with the height range of the scene: where DrawStarts draws.
geometry::Aabb FloorArea(const scene::Scene& scene);

}  // namespace samp::motion_eval

#endif  // SAMP_TOOLS_MOTION_EVAL_STARTS_H_
