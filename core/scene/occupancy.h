// Real-valued occupancy, as method.md defines it: 1 inside geometry, falling
// linearly to 0 at one cell size from the surface.
#ifndef SAMP_CORE_SCENE_OCCUPANCY_H_
#define SAMP_CORE_SCENE_OCCUPANCY_H_

#include <cstdint>
#include <vector>

#include "core/geometry/geometry.h"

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

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_OCCUPANCY_H_
