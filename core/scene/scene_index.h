// Internal to samp_scene: the CGAL-backed pieces, behind interfaces without
// CGAL types so that only scene_cgal.cc pays CGAL's compile cost.
#ifndef SAMP_CORE_SCENE_SCENE_INDEX_H_
#define SAMP_CORE_SCENE_SCENE_INDEX_H_

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "absl/types/span.h"
#include "core/scene/mesh.h"

namespace samp::scene {

// Exact point-to-surface distance over a fixed set of triangles: an AABB
// tree with CGAL's distance acceleration, built eagerly so that queries
// never build lazily. Immutable after construction; Distance is
// thread-safe.
class SurfaceIndex {
 public:
  // Indexes every triangle of `meshes` (world coordinates). The meshes may
  // be destroyed afterwards.
  explicit SurfaceIndex(absl::Span<const TriangleMesh* const> meshes);
  ~SurfaceIndex();
  SurfaceIndex(const SurfaceIndex&) = delete;
  SurfaceIndex& operator=(const SurfaceIndex&) = delete;

  bool empty() const;
  size_t triangle_count() const;
  // Distance (metres) from `p` to the nearest indexed triangle;
  // geometry::kInfinity when the index is empty.
  float Distance(const Vec3& p) const;
  size_t MemoryBytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

namespace internal {

// CGAL::Polygon_mesh_processing::orient_polygon_soup on a triangle soup.
// Triangles may be reversed; where no manifold orientation exists CGAL
// duplicates vertices: those are appended to `vertices` and
// `source_vertex[k]` is the original index of vertices[n + k], with n the
// vertex count on entry. Returns false if vertices had to be duplicated
// (non-manifold or non-orientable input), i.e. CGAL's own result. Never
// throws.
bool OrientTriangleSoup(std::vector<Vec3>* vertices,
                        std::vector<std::array<uint32_t, 3>>* triangles,
                        std::vector<uint32_t>* source_vertex);

}  // namespace internal
}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_SCENE_INDEX_H_
