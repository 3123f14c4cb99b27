#include "core/geometry/geometry.h"

#include <algorithm>

namespace samp::geometry {

Eigen::Matrix3f ToYUp(UpAxis up) {
  switch (up) {
    case UpAxis::kY:
      return Eigen::Matrix3f::Identity();
    case UpAxis::kZ:
      // A -90 degree rotation about +X maps +Z to +Y and +Y to -Z.
      return Eigen::AngleAxisf(-static_cast<float>(M_PI) / 2, Vec3::UnitX()).toRotationMatrix();
  }
  return Eigen::Matrix3f::Identity();
}

Rigid YawTranslation(float yaw, const Vec3& translation) {
  Rigid t = Rigid::Identity();
  t.translate(translation);
  t.rotate(Eigen::AngleAxisf(yaw, Vec3::UnitY()));
  return t;
}

std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points) {
  using P2 = Eigen::Vector2d;
  std::sort(points.begin(), points.end(), [](const P2& a, const P2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  const auto cross = [](const P2& o, const P2& a, const P2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<P2> hull(2 * points.size());
  size_t k = 0;
  for (const P2& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace samp::geometry
