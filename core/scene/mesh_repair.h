// RepairMesh: cleans an imported mesh so that distance, inside/outside and
// navigation queries behave.
#ifndef SAMP_CORE_SCENE_MESH_REPAIR_H_
#define SAMP_CORE_SCENE_MESH_REPAIR_H_

#include <cstdint>

#include "absl/status/statusor.h"
#include "core/scene/mesh.h"

namespace samp::scene {

// What repair changed. Counts are of the input mesh.
struct RepairReport {
  uint32_t input_triangles = 0;
  uint32_t output_triangles = 0;
  uint32_t merged_vertices = 0;   // vertices welded into an earlier equal one
  uint32_t degenerate_faces = 0;  // repeated index or zero area: dropped
  uint32_t duplicate_faces = 0;   // same vertex set as an earlier face: dropped
  uint32_t flipped_faces = 0;     // winding reversed to agree with neighbours
  // false if CGAL had to split vertices: a non-manifold or non-orientable
  // surface.
  bool consistently_oriented = true;
};

struct RepairOptions {
  // Vertices closer than this are welded. [Units: m] [Limit: >= 0]
  float weld_distance = 1e-5f;
  // Triangles with a smaller area are degenerate. [Units: m^2]
  float min_area = 1e-12f;
};

struct RepairedMesh {
  TriangleMesh mesh;
  RepairReport report;
};

// Merges duplicate vertices, drops degenerate and duplicate faces, drops
// unused vertices and orients each connected component consistently. When
// some edge is used twice in the same direction or by more than two
// triangles, CGAL::Polygon_mesh_processing::orient_polygon_soup reorients
// the soup (splitting vertices where no manifold orientation exists:
// consistently_oriented is then false); of the two orientations of each
// component, the one agreeing with most of the input area is kept. A soup
// whose edges are already consistent is left as it is.
// Errors: InvalidArgument if the mesh is invalid (ValidateMesh), an option
// is out of range, or nothing is left (every face was degenerate).
// Thread-safe (no shared state).
absl::StatusOr<RepairedMesh> RepairMesh(TriangleMesh mesh, const RepairOptions& options = {});

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_MESH_REPAIR_H_
