// Hand-built scenes and independent geometric references for the nav tests:
// box meshes, exact 2D clearance between a path segment and an obstacle
// footprint, and a grid A* over the free space (cells whose centre keeps the
// agent radius from every footprint) to compare path lengths against.
#ifndef SAMP_TESTS_CORE_NAV_NAV_TEST_SUPPORT_H_
#define SAMP_TESTS_CORE_NAV_NAV_TEST_SUPPORT_H_

#include <optional>
#include <vector>

#include "core/nav/navmesh.h"

namespace samp::nav::testing {

// An axis-aligned rectangle in the horizontal (x, z) plane.
struct Rect {
  float min_x, min_z, max_x, max_z;
};

// A convex polygon in the horizontal plane: (x, z) corners in order.
struct Footprint {
  std::vector<geometry::Vec2> corners;
};
Footprint ToFootprint(const Rect& rect);

// Appends a closed box (12 outward-facing triangles) to `mesh`.
void AddBox(const Vec3& min, const Vec3& max, scene::TriangleMesh* mesh);

// A room: a floor slab whose top is at y = 0, plus obstacle boxes standing on
// it. Every obstacle's footprint is recorded for the clearance checks.
class RoomBuilder {
 public:
  // Floor slab over [min_x, max_x] x [min_z, max_z], 0.1 m thick.
  RoomBuilder(float min_x, float min_z, float max_x, float max_z);
  // A box standing on the floor, from y = bottom to y = top.
  RoomBuilder& Box(float min_x, float min_z, float max_x, float max_z, float top,
                   float bottom = 0.0f);
  // A box of half-sizes (half_x, half_z) centred on (x, z), turned by `yaw`
  // radians about +Y, standing on the floor up to `top`.
  RoomBuilder& RotatedBox(float x, float z, float half_x, float half_z, float yaw, float top);
  // Four walls (thickness 0.1 m, height 2.5 m) just inside the floor edge.
  RoomBuilder& Walls();

  NavInput Input() const;
  const std::vector<Footprint>& footprints() const { return footprints_; }
  const Rect& floor() const { return floor_; }

 private:
  Rect floor_;
  scene::TriangleMesh walkable_;
  scene::TriangleMesh obstacles_;
  std::vector<Footprint> footprints_;
};

// Exact 2D (x, z) distance from segment ab to `footprint`; 0 if they meet.
float SegmentFootprintDistance(const Vec3& a, const Vec3& b, const Footprint& footprint);
// Exact 2D distance from `p` to `footprint`; 0 inside.
float PointFootprintDistance(const Vec3& p, const Footprint& footprint);
inline float PointRectDistance(const Vec3& p, const Rect& rect) {
  return PointFootprintDistance(p, ToFootprint(rect));
}

// The smallest distance from any segment of `waypoints` to any footprint,
// and to the floor's outer edge (walking off the slab is not allowed either).
float PathClearance(const std::vector<Vec3>& waypoints, const std::vector<Footprint>& footprints,
                    const Rect& floor);

struct GridPath {
  float length = 0.0f;           // along the 8-connected cell path, plus the two end stubs
  float smoothed_length = 0.0f;  // after shortcutting with exact clearance checks
};

// 8-connected A* over `cell`-sized cells of the floor whose centres keep
// `radius` from every footprint and from the floor edge; from the free cell
// nearest `start` to the free cell nearest `goal`. nullopt if not connected.
std::optional<GridPath> GridAStar(const Vec3& start, const Vec3& goal,
                                  const std::vector<Footprint>& footprints, const Rect& floor,
                                  float radius, float cell = 0.02f);

}  // namespace samp::nav::testing

#endif  // SAMP_TESTS_CORE_NAV_NAV_TEST_SUPPORT_H_
