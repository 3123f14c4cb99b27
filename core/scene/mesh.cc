#include "core/scene/mesh.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_format.h"

namespace samp::scene {

geometry::Aabb TriangleMesh::Bounds() const {
  geometry::Aabb box;
  for (const Vec3& v : vertices) box.Extend(v);
  return box;
}

void TriangleMesh::Append(const TriangleMesh& other) {
  const uint32_t offset = static_cast<uint32_t>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) {
    triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  }
}

absl::Status ValidateMesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty()) return absl::InvalidArgumentError("the mesh has no triangles");
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!geometry::IsFinite(mesh.vertices[i])) {
      return absl::InvalidArgumentError(
          absl::StrFormat("vertices[%d] has a non-finite coordinate", i));
    }
  }
  const size_t n = mesh.vertices.size();
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (uint32_t index : mesh.triangles[i]) {
      if (index >= n) {
        return absl::InvalidArgumentError(
            absl::StrFormat("triangles[%d] index %d >= %d vertices", i, index, n));
      }
    }
  }
  return absl::OkStatus();
}

TriangleMesh Transformed(const TriangleMesh& mesh, const Eigen::Affine3f& transform) {
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) out.vertices.push_back(transform * v);
  out.triangles = mesh.triangles;
  if (transform.linear().determinant() < 0.0f) {
    for (auto& t : out.triangles) std::swap(t[1], t[2]);
  }
  return out;
}

TriangleMesh BoxMesh(const Vec3& min, const Vec3& max) {
  TriangleMesh box;
  box.vertices.reserve(8);
  for (int i = 0; i < 8; ++i) {
    box.vertices.emplace_back((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(),
                              (i & 4) ? max.z() : min.z());
  }
  box.triangles = {{0, 4, 6}, {0, 6, 2},   // -x
                   {1, 3, 7}, {1, 7, 5},   // +x
                   {0, 1, 5}, {0, 5, 4},   // -y
                   {2, 6, 7}, {2, 7, 3},   // +y
                   {0, 2, 3}, {0, 3, 1},   // -z
                   {4, 5, 7}, {4, 7, 6}};  // +z
  return box;
}

float HighestSurfaceBelow(const TriangleMesh& mesh, const geometry::Aabb& bounds, float x, float z,
                          float at_or_below) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  if (x < bounds.min.x() || x > bounds.max.x() || z < bounds.min.z() || z > bounds.max.z()) {
    return kNaN;
  }
  float best = -geometry::kInfinity;
  for (const auto& tri : mesh.triangles) {
    const Vec3& a = mesh.vertices[tri[0]];
    const Vec3& b = mesh.vertices[tri[1]];
    const Vec3& c = mesh.vertices[tri[2]];
    // Barycentric coordinates of (x, z) in the triangle's projection.
    const double dx = b.x() - a.x(), dz = b.z() - a.z();
    const double ex = c.x() - a.x(), ez = c.z() - a.z();
    const double qx = x - a.x(), qz = z - a.z();
    const double det = dx * ez - dz * ex;
    if (std::abs(det) < 1e-12) continue;  // a vertical face: no single height
    const double u = (qx * ez - qz * ex) / det;
    const double v = (dx * qz - dz * qx) / det;
    constexpr double kEdge = -1e-9;  // a line through an edge meets both faces
    if (u < kEdge || v < kEdge || u + v > 1.0 - kEdge) continue;
    const float y = static_cast<float>(a.y() + u * (b.y() - a.y()) + v * (c.y() - a.y()));
    if (y <= at_or_below) best = std::max(best, y);
  }
  return best > -geometry::kInfinity ? best : kNaN;
}

}  // namespace samp::scene
