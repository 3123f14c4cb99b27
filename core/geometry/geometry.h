// Math types and the coordinate convention shared by all of core.
//
// Convention: right-handed, +Y up, metres; a character faces +Z in its own
// frame (glTF's convention). Floats throughout: scene geometry and poses need
// no more than ~1e-6 relative precision.
#ifndef SAMP_CORE_GEOMETRY_GEOMETRY_H_
#define SAMP_CORE_GEOMETRY_GEOMETRY_H_

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <vector>

namespace samp::geometry {

using Vec2 = Eigen::Vector2f;
using Vec3 = Eigen::Vector3f;
using Quat = Eigen::Quaternionf;
// A rigid transform (rotation + translation), e.g. a character root or an
// object's pose. Maps local coordinates to world coordinates.
using Rigid = Eigen::Isometry3f;

inline constexpr float kInfinity = std::numeric_limits<float>::infinity();

// The world's up axis.
inline Vec3 Up() { return Vec3::UnitY(); }

// Distance between `a` and `b` on the floor plane (x-z), ignoring height.
inline float HorizontalDistance(const Vec3& a, const Vec3& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// Axis-aligned box. Default-constructed boxes are empty (min > max).
struct Aabb {
  Vec3 min = Vec3::Constant(kInfinity);
  Vec3 max = Vec3::Constant(-kInfinity);

  bool Empty() const { return (min.array() > max.array()).any(); }
  void Extend(const Vec3& p) {
    min = min.cwiseMin(p);
    max = max.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    min = min.cwiseMin(b.min);
    max = max.cwiseMax(b.max);
  }
  Vec3 Size() const { return max - min; }
  Vec3 Centre() const { return 0.5f * (min + max); }
  bool Contains(const Vec3& p) const {
    return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
  }
  Aabb Padded(float margin) const {
    return {min - Vec3::Constant(margin), max + Vec3::Constant(margin)};
  }
};

// The up axis a mesh was authored with.
enum class UpAxis { kY, kZ };

// Rotation taking a mesh authored with `up` into this project's Y-up frame.
// For kZ: (x, y, z) -> (x, z, -y), so +Z becomes +Y and the frame stays
// right-handed.
Eigen::Matrix3f ToYUp(UpAxis up);

// True if every component is finite.
inline bool IsFinite(const Vec3& v) { return v.allFinite(); }

// A rigid transform rotating by `yaw` radians about +Y, then translating.
Rigid YawTranslation(float yaw, const Vec3& translation);

// The convex hull of points in a plane (Andrew's monotone chain):
// counter-clockwise, without repeated or collinear points. Fewer than 3
// distinct points, or all on one line, come back sorted and without
// duplicates (1 or 2 points for a line: its ends). O(n log n).
std::vector<Eigen::Vector2d> ConvexHull(std::vector<Eigen::Vector2d> points);

}  // namespace samp::geometry

#endif  // SAMP_CORE_GEOMETRY_GEOMETRY_H_
