// Triangle meshes: the one in-memory mesh type of core.
#ifndef SAMP_CORE_SCENE_MESH_H_
#define SAMP_CORE_SCENE_MESH_H_

#include <array>
#include <cstdint>
#include <vector>

#include "absl/status/status.h"
#include "core/geometry/geometry.h"

namespace samp::scene {

using geometry::Vec3;

// An indexed triangle mesh. Triangles are counter-clockwise seen from the
// outside. Invariant (checked by ValidateMesh): every index < vertices.size()
// and every coordinate finite. Plain value type: copyable, not thread-safe to
// mutate.
struct TriangleMesh {
  std::vector<Vec3> vertices;                      // metres
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into vertices

  geometry::Aabb Bounds() const;
  // Appends `other`, offsetting its indices.
  void Append(const TriangleMesh& other);
};

// Checks the invariant: every index < vertices.size(), every coordinate
// finite, at least one triangle. Errors: InvalidArgument naming the first bad
// element ("triangles[4] index 9 >= 8 vertices").
absl::Status ValidateMesh(const TriangleMesh& mesh);

// Returns `mesh` with every vertex mapped through `transform`. An affine map
// with negative determinant (a mirror) also reverses the triangle winding so
// that faces keep pointing outward.
TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Affine3f& transform);

// The closed axis-aligned box [min, max]: 8 shared corners (corner i takes x
// from bit 0, y from bit 1, z from bit 2 at the max side) and 12 triangles,
// counter-clockwise seen from outside, two per face in the order -x, +x,
// -y, +y, -z, +z.
TriangleMesh BoxMesh(const Vec3& min, const Vec3& max);

// The highest point of `mesh` on the vertical line through (x, z) at or below
// height `at_or_below` (what a body resting there sits on); NaN when the line
// meets none of its triangles there. `bounds` are the mesh's (a line outside
// them returns at once). O(triangles); no allocation.
float HighestSurfaceBelow(const TriangleMesh& mesh, const geometry::Aabb& bounds, float x, float z,
                          float at_or_below);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_MESH_H_
