#include "core/scene/interaction_grid.h"

#include <cstdlib>

namespace samp::scene {

InteractionGrid::InteractionGrid(const geometry::Rigid& box_to_world, const Vec3& half_extents,
                                 const std::array<float, kCells>& occupancy)
    : box_to_world_(box_to_world), half_extents_(half_extents), occupancy_(occupancy) {
  const Vec3 cell = cell_size();
  for (int i = 0; i < kCellsPerAxis; ++i) {
    for (int j = 0; j < kCellsPerAxis; ++j) {
      for (int k = 0; k < kCellsPerAxis; ++k) {
        const Vec3 local = -half_extents_ + Vec3(i + 0.5f, j + 0.5f, k + 0.5f).cwiseProduct(cell);
        world_centres_[(i * kCellsPerAxis + j) * kCellsPerAxis + k] = box_to_world_ * local;
      }
    }
  }
}

void InteractionGrid::Query(const geometry::Rigid& frame, absl::Span<float> out) const {
  // A wrong size is a caller bug; writing past `out` would corrupt memory.
  if (out.size() != static_cast<size_t>(kSize)) std::abort();
  // frame^-1 of a rigid transform, without a general inverse.
  const Eigen::Matrix3f r = frame.linear().transpose();
  const Vec3 t = -(r * frame.translation());
  float* o = out.data();
  for (int c = 0; c < kCells; ++c, o += kFeaturesPerCell) {
    const Vec3 p = r * world_centres_[c] + t;
    o[0] = p.x();
    o[1] = p.y();
    o[2] = p.z();
    o[3] = occupancy_[c];
  }
}

}  // namespace samp::scene
