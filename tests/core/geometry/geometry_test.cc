#include "core/geometry/geometry.h"

#include <vector>

#include "gtest/gtest.h"

namespace samp::geometry {
namespace {

using P2 = Eigen::Vector2d;

TEST(ConvexHullTest, KeepsTheCornersCounterClockwiseAndDropsInnerAndCollinearPoints) {
  // A square with a point inside, one on an edge's middle and a repeat.
  const std::vector<P2> hull =
      ConvexHull({P2(0, 0), P2(2, 0), P2(2, 2), P2(0, 2), P2(1, 1), P2(1, 0), P2(2, 2)});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], P2(0, 0));
  EXPECT_EQ(hull[1], P2(2, 0));
  EXPECT_EQ(hull[2], P2(2, 2));
  EXPECT_EQ(hull[3], P2(0, 2));
  // Counter-clockwise: positive signed area.
  double twice_area = 0;
  for (size_t i = 0; i < hull.size(); ++i) {
    const P2& a = hull[i];
    const P2& b = hull[(i + 1) % hull.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  EXPECT_DOUBLE_EQ(twice_area, 8.0);
}

TEST(ConvexHullTest, DegenerateInputComesBackSortedWithoutRepeats) {
  EXPECT_TRUE(ConvexHull({}).empty());
  EXPECT_EQ(ConvexHull({P2(1, 1), P2(1, 1)}).size(), 1u);
  const std::vector<P2> line = ConvexHull({P2(2, 0), P2(0, 0), P2(1, 0)});
  ASSERT_EQ(line.size(), 2u);
  EXPECT_EQ(line[0], P2(0, 0));
  EXPECT_EQ(line[1], P2(2, 0));
}

}  // namespace
}  // namespace samp::geometry
