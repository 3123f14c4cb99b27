// The per-object interaction grid of method.md: 8 x 8 x 8 cells over the
// object's bounding box, 4 features per cell (cell centre relative to a given
// frame, occupancy) = 2048 floats. MotionNet reads it relative to the
// character root, GoalNet relative to the object centre.
#ifndef SAMP_CORE_SCENE_INTERACTION_GRID_H_
#define SAMP_CORE_SCENE_INTERACTION_GRID_H_

#include <array>

#include "absl/types/span.h"
#include "core/geometry/geometry.h"

namespace samp::scene {

using geometry::Vec3;

// Everything that does not depend on the query frame is computed once, when
// the scene is built; a query is then 512 affine transforms.
class InteractionGrid {
 public:
  static constexpr int kCellsPerAxis = 8;
  static constexpr int kCells = kCellsPerAxis * kCellsPerAxis * kCellsPerAxis;  // 512
  static constexpr int kFeaturesPerCell = 4;
  static constexpr int kSize = kCells * kFeaturesPerCell;  // 2048

  // `box_to_world` places the box's centre and axes (Scene::Build: the
  // object's frame from FindObjectFrame, front +Z);
  // `half_extents` are the box half sizes along its own axes (metres, >= 0).
  // `occupancy` is per cell in the order of Query (i slowest, k fastest),
  // each in [0, 1]. Scene::Build computes it as OccupancyValue(distance from
  // the cell centre to the nearest non-floor surface, occupancy-field inside
  // flag at the centre, largest component of cell_size()).
  InteractionGrid(const geometry::Rigid& box_to_world, const Vec3& half_extents,
                  const std::array<float, kCells>& occupancy);

  // Writes the 2048 features into `out`: for cell (i, j, k) at offset
  // 4 * ((i * 8 + j) * 8 + k): its centre expressed in `frame` (x, y, z, in
  // metres; `frame` maps frame-local to world coordinates), then its
  // occupancy in [0, 1]. Cell i runs along the box's x axis, j along y, k
  // along z. `out.size()` must be kSize (the process aborts otherwise).
  // Thread-safe (const); no allocation; ~1 us.
  void Query(const geometry::Rigid& frame, absl::Span<float> out) const;

  // The box centre and axes in world coordinates (GoalNet's frame).
  const geometry::Rigid& box_to_world() const { return box_to_world_; }
  const Vec3& half_extents() const { return half_extents_; }
  // Edge lengths of one cell along the box's axes.
  Vec3 cell_size() const { return half_extents_ * (2.0f / kCellsPerAxis); }
  const std::array<Vec3, kCells>& world_centres() const { return world_centres_; }
  const std::array<float, kCells>& occupancy() const { return occupancy_; }

 private:
  geometry::Rigid box_to_world_;
  Vec3 half_extents_;
  std::array<Vec3, kCells> world_centres_;
  std::array<float, kCells> occupancy_;
};

}  // namespace samp::scene

#endif  // SAMP_CORE_SCENE_INTERACTION_GRID_H_
