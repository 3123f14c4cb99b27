// Real-valued occupancy, as method.md defines it: 1 inside geometry, falling
// linearly to 0 at one cell size from the surface.
#ifndef SAMP_CORE_SCENE_OCCUPANCY_H_
#define SAMP_CORE_SCENE_OCCUPANCY_H_

#include <cstddef>
#include <cstdint>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "core/geometry/geometry.h"
#include "core/scene/mesh.h"

namespace samp::scene {

using geometry::Vec3;

// Occupancy of a point at `distance` (>= 0, metres) from the nearest surface,
// for cells of edge `cell_size`: 1 if `inside`, else max(0, 1 - distance /
// cell_size). The one definition used by the field and by interaction grids.
inline float OccupancyValue(float distance, bool inside, float cell_size) {
  if (inside) return 1.0f;
  const float v = 1.0f - distance / cell_size;
  return v > 0.0f ? v : 0.0f;
}

// A dense occupancy grid of cubic cells over the scene. Values are sampled at
// cell centres. Cell (i, j, k) has centre origin + (i + 0.5, j + 0.5, k + 0.5)
// * cell_size; storage is k (z) fastest, then j, then i.
// Immutable after construction; thread-safe (const).
class OccupancyField {
 public:
  // An empty field (no cells): every query returns 0 / false.
  OccupancyField() : origin_(Vec3::Zero()), cell_size_(1.0f), dims_(Eigen::Vector3i::Zero()) {}
  // `values` and `inside` hold dims.prod() entries in storage order.
  OccupancyField(Vec3 origin, float cell_size, Eigen::Vector3i dims, std::vector<float> values,
                 std::vector<uint8_t> inside);

  const Vec3& origin() const { return origin_; }
  float cell_size() const { return cell_size_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  size_t cell_count() const { return values_.size(); }

  // Occupancy of cell (i, j, k); 0 outside the grid.
  float At(int i, int j, int k) const;
  // Whether the centre of cell (i, j, k) lies inside solid geometry.
  bool InsideAt(int i, int j, int k) const;
  // Trilinear interpolation of the cell-centre values at world point `p`;
  // 0 outside the grid.
  float Sample(const Vec3& p) const;
  // Whether `p` lies in a cell whose centre is inside solid geometry.
  bool Inside(const Vec3& p) const;

  size_t MemoryBytes() const;

 private:
  size_t Index(int i, int j, int k) const {
    return (static_cast<size_t>(i) * dims_.y() + j) * dims_.z() + k;
  }
  Vec3 origin_;
  float cell_size_;
  Eigen::Vector3i dims_;
  std::vector<float> values_;
  std::vector<uint8_t> inside_;
};

struct VoxelizeOptions {
  float cell_size = 0.05f;       // [Units: m] [Limit: > 0]
  size_t max_cells = 64u << 20;  // [Limit: > 0] else ResourceExhausted, before allocating
  // Point-triangle distance evaluations, the voxeliser's work; bounds the
  // time a scene of many huge slanted triangles can take (~10 ns each).
  size_t max_distance_evaluations = 1u << 28;  // [Limit: > 0] else ResourceExhausted
};

// VoxelizeScene, the stage after RepairMesh: the occupancy field of the union
// of `meshes` (world coordinates, each valid per ValidateMesh), over their
// joint bounds padded by two cells. Distances are exact point-triangle
// distances from cell centres; only cells within one cell of a triangle's
// bounding box are visited (and, per column, only those near its plane).
// Cells whose centre lies within 0.87 cells of a surface are surface cells.
// Inside/outside is decided per mesh: the exterior is flood-filled
// (6-connected) from the boundary of the mesh's own padded sub-grid through
// non-surface cells, and cells it does not reach are interior (value 1,
// inside flag set). The per-mesh fields are max-merged. So a mesh must be
// closed to have an interior (a mesh with holes counts only its surface
// shell), and one mesh enclosing a whole room (a closed shell of walls,
// floor and ceiling) would count the room's air as solid: pass the walls as
// separate or open meshes. Values of surface cells are OccupancyValue(d,
// false, cell) even when their centre is inside, since the sign of d is not
// known there.
// Errors: InvalidArgument (cell_size not finite and > 0), ResourceExhausted
// (grid over max_cells, or work over max_distance_evaluations).
absl::StatusOr<OccupancyField> VoxelizeMeshes(absl::Span<const TriangleMesh* const> meshes,
                                              const VoxelizeOptions& options);

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_OCCUPANCY_H_
