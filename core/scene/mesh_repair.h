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
  uint32_t merged_vertices = 0;       // vertices welded into an earlier equal one
  uint32_t degenerate_faces = 0;      // repeated index or zero area: dropped
  uint32_t duplicate_faces = 0;       // same vertex set as an earlier face: dropped
  uint32_t flipped_faces = 0;         // winding reversed to agree with neighbours
  bool consistently_oriented = true;  // false if the surface is non-orientable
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
// unused vertices and orients each connected component consistently (CGAL).
// Errors: InvalidArgument if nothing is left (every face was degenerate).
absl::StatusOr<RepairedMesh> RepairMesh(TriangleMesh mesh, const RepairOptions& options = {});

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_MESH_REPAIR_H_
