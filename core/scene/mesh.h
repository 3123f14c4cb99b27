// Triangle meshes: the one in-memory mesh type of core.
#ifndef SAMP_CORE_SCENE_MESH_H_
#define SAMP_CORE_SCENE_MESH_H_

#include <array>
#include <cstdint>
#include <vector>

#include "core/geometry/geometry.h"

namespace samp::scene {

using geometry::Vec3;

// An indexed triangle mesh. Triangles are counter-clockwise seen from the
// outside. Invariant (checked by ValidateMesh): every index < vertices.size()
// and every coordinate finite.
struct TriangleMesh {
  std::vector<Vec3> vertices;                       // metres
  std::vector<std::array<uint32_t, 3>> triangles;  // indices into vertices

  geometry::Aabb Bounds() const;
  // Appends `other`, offsetting its indices.
  void Append(const TriangleMesh& other);
};

// Returns `mesh` with every vertex mapped through `transform`. An affine map
// with negative determinant (a mirror) also reverses the triangle winding so
// that faces keep pointing outward.
TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Affine3f& transform);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_MESH_H_
