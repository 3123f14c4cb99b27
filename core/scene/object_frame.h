// An interactable object's own frame, found from its placed geometry: the
// box that its interaction grid covers (docs/scenes-and-paths.md, "Object
// frames"). The same world geometry gives the same frame however it was
// uploaded (rotation in the transform or in the vertices, Z-up files,
// mirrored placements), so GoalNet and MotionNet see the same grid.
#ifndef SAMP_CORE_SCENE_OBJECT_FRAME_H_
#define SAMP_CORE_SCENE_OBJECT_FRAME_H_

#include "absl/types/span.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"
#include "core/scene/object_category.h"

namespace samp::scene {

// What decided the box's horizontal axes.
enum class AxesFrom {
  kFootprint,    // the one smallest rectangle around the footprint (the
                 // faces disagree, or agree on a worse-fitting direction)
  kFaceNormals,  // the direction the vertical faces' normals agree on
  kBack,         // near-equal rectangles, faces in every direction (a round
                 // chair): the direction in which the piece rises above its
                 // seat (its back)
  kPose,         // none of these decides: the pose's axes (the tie rule)
};

// What decided which side is the front.
enum class FrontFrom {
  kGeometry,  // the heights along the sides (backrest, headboard, pillows),
              // or a wall or tall object right behind one side
  kShape,     // several sides stood out alike; of them, the footprint's
              // shape left one (a corner sofa's long back)
  kPose,      // no side stood out and the shape could not choose either:
              // the side nearest the pose's +Z (the tie rule)
};

struct ObjectFrame {
  // Box-local to world: origin at the centre of the oriented bounding box,
  // +Y up (world up), +Z toward the object's front (the way one faces
  // sitting on it; a bed's foot end), +X = Y x Z. Rigid, right-handed.
  geometry::Rigid box_to_world = geometry::Rigid::Identity();
  // The box's half sizes along its own x, y, z. [Units: m] (>= 0)
  Vec3 half_extents = Vec3::Zero();
  AxesFrom axes_from = AxesFrom::kPose;
  FrontFrom front_from = FrontFrom::kPose;
};

// Other geometry near the object (walls, furniture), in world coordinates;
// `bounds` lets far triangles be skipped unread. Not owned.
struct NearbyMesh {
  const TriangleMesh* mesh = nullptr;
  geometry::Aabb bounds;
};

struct ObjectFrameInput {
  // The object's repaired mesh placed in the world (at least one triangle).
  const TriangleMesh* world_mesh = nullptr;
  // Beds lie along their length (front at a short end); seats face across
  // theirs. Only used where the geometry does not decide.
  ObjectCategory category = ObjectCategory::kObstacle;
  // The client's pose (local -> world): only the last tie rule reads it.
  geometry::Rigid pose = geometry::Rigid::Identity();
  // Geometry of other objects (not the floor): what lies within 0.3 m
  // behind a side and rises 1 m above the object's lowest point counts as a
  // wall behind it. May be empty.
  absl::Span<const NearbyMesh> nearby;
};

// The frame of `input.world_mesh`, in stages (docs/scenes-and-paths.md,
// "Object frames", has the reasons and the measured figures):
// 1. Axes: the smallest-area rectangle enclosing the footprint (the convex
//    hull of the vertices projected on the floor, by rotating calipers),
//    refined to the direction the vertical faces' normals agree on when a
//    rectangle there is within 2 % of the smallest area. Where rectangles
//    more than 2 degrees apart come within 2 % (round, octagonal,
//    square-ish footprints): the normals' direction if they agree, else
//    the direction in which the piece rises above its seat (a round
//    chair's back), else the pose's axes.
// 2. Heights: a 2 cm raster (coarser beyond ~16M cell visits) of the
//    mesh's top per cell, up to 1.6 m above its lowest point. Per side: the
//    mean along the side of how far the highest top in the half of the box
//    nearest it rises above the median top (the seat or mattress), plus
//    5 cm times the share of the side with `nearby` geometry rising 1 m
//    above the object's lowest point within 0.3 m behind it (a wall).
// 3. Front: the side whose opposite side rises most above it. Sides within
//    3 cm of the best are tied; ties go to the long sides for seats and
//    the short ends for beds (footprints 15 % longer than wide), then to
//    the side nearest the pose's +Z (the tie rule: a backless stool or
//    bench, a bed without a headboard follow their pose).
// Deterministic in its input; vertex and triangle order and winding do not
// matter, so the same world geometry gives the same frame however the
// rotation was sent, except where the tie rule decides.
// Cost: linear in the triangles of the mesh and of `nearby` (the demo
// room's bed, 27k triangles: 7 ms). Thread-safe (no shared state).
ObjectFrame FindObjectFrame(const ObjectFrameInput& input);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_OBJECT_FRAME_H_
