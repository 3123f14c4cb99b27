#include "core/nav/surface_layers.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace samp::nav {
namespace {

// Bins over the heightfield's columns. Each triangle spreads its projected
// area over the bins it covers, row by row of bins: in a row, over the
// triangle's x-extent halfway up the row, which is exact for its area in
// the row while no vertex lies inside it. A difference array per row makes
// a row one step, so a long thin triangle counts where it lies, not over
// its whole bounding box.
class BinGrid {
 public:
  BinGrid(const geometry::Aabb& bounds, float cell_size)
      : min_x_(bounds.min.x()), min_z_(bounds.min.z()), bin_size_(cell_size * kLayerBinCells) {
    columns_x_ =
        std::max(1.0, std::ceil((static_cast<double>(bounds.max.x()) - min_x_) / cell_size));
    columns_z_ =
        std::max(1.0, std::ceil((static_cast<double>(bounds.max.z()) - min_z_) / cell_size));
    bins_x_ = static_cast<int>(std::ceil(columns_x_ / kLayerBinCells));
    bins_z_ = static_cast<int>(std::ceil(columns_z_ / kLayerBinCells));
    cell_area_ = static_cast<double>(cell_size) * cell_size;
    diff_.assign(static_cast<size_t>(bins_x_ + 1) * bins_z_, 0.0);
  }

  void Add(const geometry::Vec3& a, const geometry::Vec3& b, const geometry::Vec3& c) {
    const geometry::Vec3* v[3] = {&a, &b, &c};
    const double z_min = std::min({a.z(), b.z(), c.z()});
    const double z_max = std::max({a.z(), b.z(), c.z()});
    if (z_max <= z_min) return;  // no area on the floor
    for (int bz = Bin(z_min, min_z_, bins_z_); bz <= Bin(z_max, min_z_, bins_z_); ++bz) {
      const double z_lo = std::max(z_min, min_z_ + bz * bin_size_);
      const double z_hi = std::min(z_max, min_z_ + (bz + 1) * bin_size_);
      if (z_hi <= z_lo) continue;
      const double z_mid = 0.5 * (z_lo + z_hi);
      double x_lo = 1e300, x_hi = -1e300;
      for (int i = 0; i < 3; ++i) {
        const geometry::Vec3& p = *v[i];
        const geometry::Vec3& q = *v[(i + 1) % 3];
        if ((p.z() - z_mid) * (q.z() - z_mid) <= 0 && p.z() != q.z()) {
          const double x = p.x() + (q.x() - p.x()) * (z_mid - p.z()) / (q.z() - p.z());
          x_lo = std::min(x_lo, x);
          x_hi = std::max(x_hi, x);
        }
      }
      if (!(x_hi > x_lo)) continue;
      // Columns' worth of area per metre of x in this row.
      const double per_metre = (z_hi - z_lo) / cell_area_;
      const int bx0 = Bin(x_lo, min_x_, bins_x_), bx1 = Bin(x_hi, min_x_, bins_x_);
      double* row = Row(bz);
      if (bx0 == bx1) {
        row[bx0] += per_metre * (x_hi - x_lo);
        row[bx0 + 1] -= per_metre * (x_hi - x_lo);
        continue;
      }
      // The end bins get their part; those between, a whole bin each.
      const double first = std::max(0.0, min_x_ + (bx0 + 1) * bin_size_ - x_lo);
      const double last = std::max(0.0, x_hi - (min_x_ + bx1 * bin_size_));
      row[bx0] += per_metre * first;
      row[bx0 + 1] += per_metre * (bin_size_ - first);
      row[bx1] += per_metre * (last - bin_size_);
      row[bx1 + 1] -= per_metre * last;
    }
  }

  SurfaceLayers Finish() {
    SurfaceLayers layers;
    for (int z = 0; z < bins_z_; ++z) {
      double area = 0;  // in columns
      for (int x = 0; x < bins_x_; ++x) {
        area += Row(z)[x];
        // Edge bins hold fewer columns.
        const double columns = std::min<double>(kLayerBinCells, columns_x_ - x * kLayerBinCells) *
                               std::min<double>(kLayerBinCells, columns_z_ - z * kLayerBinCells);
        const double depth = std::max(0.0, area) / columns;
        layers.layer_work += columns * depth * depth;
        // A sliver of a bin at the grid's edge would overstate the depth.
        if (columns >= kLayerBinCells * kLayerBinCells / 2) {
          layers.max_layers = std::max(layers.max_layers, depth);
        }
      }
    }
    return layers;
  }

 private:
  int Bin(double v, double origin, int bins) const {
    const double b = std::floor((v - origin) / bin_size_);
    return static_cast<int>(std::clamp(b, 0.0, bins - 1.0));
  }
  double* Row(int z) { return &diff_[static_cast<size_t>(z) * (bins_x_ + 1)]; }

  double min_x_, min_z_;
  double bin_size_;
  double cell_area_ = 1;
  double columns_x_ = 1, columns_z_ = 1;
  int bins_x_ = 1, bins_z_ = 1;
  std::vector<double> diff_;  // (bins_x_ + 1) per row
};

}  // namespace

SurfaceLayers EstimateSurfaceLayers(const NavInput& input, float cell_size) {
  BinGrid grid(input.bounds, cell_size);
  for (const scene::TriangleMesh* mesh : {&input.walkable, &input.obstacles}) {
    for (const auto& t : mesh->triangles) {
      grid.Add(mesh->vertices[t[0]], mesh->vertices[t[1]], mesh->vertices[t[2]]);
    }
  }
  return grid.Finish();
}

}  // namespace samp::nav
