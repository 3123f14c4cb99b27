#include "core/scene/occupancy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "absl/strings/str_format.h"

namespace samp::scene {

OccupancyField::OccupancyField(Vec3 origin, float cell_size, Eigen::Vector3i dims,
                               std::vector<float> values, std::vector<uint8_t> inside)
    : origin_(std::move(origin)),
      cell_size_(cell_size),
      dims_(std::move(dims)),
      values_(std::move(values)),
      inside_(std::move(inside)) {}

float OccupancyField::At(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_.x() || j >= dims_.y() || k >= dims_.z()) return 0.0f;
  return values_[Index(i, j, k)];
}

bool OccupancyField::InsideAt(int i, int j, int k) const {
  if (i < 0 || j < 0 || k < 0 || i >= dims_.x() || j >= dims_.y() || k >= dims_.z()) return false;
  return inside_[Index(i, j, k)] != 0;
}

float OccupancyField::Sample(const Vec3& p) const {
  const Vec3 g = (p - origin_) / cell_size_ - Vec3::Constant(0.5f);
  // Range check before converting to int (huge or NaN floats would be
  // undefined behaviour); beyond one cell outside, every corner reads 0.
  for (int a = 0; a < 3; ++a) {
    if (!(g[a] > -1.0f && g[a] < static_cast<float>(dims_[a]))) return 0.0f;
  }
  const Eigen::Vector3f f0 = g.array().floor();
  const Vec3 f = g - f0;
  const int i = static_cast<int>(f0.x()), j = static_cast<int>(f0.y()),
            k = static_cast<int>(f0.z());
  float v = 0.0f;
  for (int c = 0; c < 8; ++c) {
    const int di = c & 1, dj = (c >> 1) & 1, dk = (c >> 2) & 1;
    const float w =
        (di ? f.x() : 1.0f - f.x()) * (dj ? f.y() : 1.0f - f.y()) * (dk ? f.z() : 1.0f - f.z());
    v += w * At(i + di, j + dj, k + dk);
  }
  return v;
}

bool OccupancyField::Inside(const Vec3& p) const {
  const Vec3 g = (p - origin_) / cell_size_;
  for (int a = 0; a < 3; ++a) {
    if (!(g[a] >= 0.0f && g[a] < static_cast<float>(dims_[a]))) return false;
  }
  return InsideAt(static_cast<int>(g.x()), static_cast<int>(g.y()), static_cast<int>(g.z()));
}

size_t OccupancyField::MemoryBytes() const {
  return sizeof(*this) + values_.capacity() * sizeof(float) + inside_.capacity();
}

namespace {

// Surface cells: the centre is within half a cell diagonal (sqrt(3)/2,
// rounded up) of a triangle, so every cell a surface passes through is one,
// and the 6-connected flood fill cannot step across a closed surface.
constexpr float kSurfaceCellFactor = 0.87f;
// Sub-grids extend two cells beyond a mesh's bounds: their boundary cells
// are then > 1.5 cells from any triangle, never surface cells, and all seed
// the exterior flood fill.
constexpr int kPad = 2;

// Squared distance from `p` to triangle (a, b, c), by locating the closest
// point in the triangle's Voronoi regions (vertices, edges, face).
float PointTriangleDistanceSquared(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const float d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0f && d2 <= 0.0f) return ap.squaredNorm();
  const Vec3 bp = p - b;
  const float d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0f && d4 <= d3) return bp.squaredNorm();
  const float vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0f && d1 >= 0.0f && d3 <= 0.0f) {
    return (ap - ab * (d1 / (d1 - d3))).squaredNorm();
  }
  const Vec3 cp = p - c;
  const float d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0f && d5 <= d6) return cp.squaredNorm();
  const float vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0f && d2 >= 0.0f && d6 <= 0.0f) {
    return (ap - ac * (d2 / (d2 - d6))).squaredNorm();
  }
  const float va = d3 * d6 - d5 * d4;
  if (va <= 0.0f && d4 - d3 >= 0.0f && d5 - d6 >= 0.0f) {
    return (bp - (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)))).squaredNorm();
  }
  const float denom = 1.0f / (va + vb + vc);
  return (ap - ab * (vb * denom) - ac * (vc * denom)).squaredNorm();
}

// Index range [lo, hi] of cells whose centres lie in [min, max] along one
// axis, clamped to [0, n - 1]; empty when lo > hi.
void CentreRange(float min, float max, float origin, float cell, int n, int* lo, int* hi) {
  const double a = std::ceil((static_cast<double>(min) - origin) / cell - 0.5);
  const double b = std::floor((static_cast<double>(max) - origin) / cell - 0.5);
  if (std::isnan(a) || std::isnan(b)) {
    *lo = 0;
    *hi = -1;
    return;
  }
  *lo = static_cast<int>(std::clamp(a, 0.0, static_cast<double>(n)));
  *hi = static_cast<int>(std::clamp(b, -1.0, static_cast<double>(n - 1)));
}

class Voxelizer {
 public:
  Voxelizer(const Vec3& origin, float cell, const Eigen::Vector3i& dims, size_t max_work)
      : origin_(origin), cell_(cell), dims_(dims), max_work_(max_work) {
    const size_t n = static_cast<size_t>(dims.x()) * dims.y() * dims.z();
    values_.assign(n, 0.0f);
    inside_.assign(n, 0);
  }

  absl::Status AddMesh(const TriangleMesh& mesh);

  OccupancyField Finish() && {
    return OccupancyField(origin_, cell_, dims_, std::move(values_), std::move(inside_));
  }

 private:
  // Lowers the squared distances of the sub-grid cells near triangle t.
  absl::Status RasterizeTriangle(const Vec3& a, const Vec3& b, const Vec3& c);
  size_t SubIndex(int i, int j, int k) const {
    return (static_cast<size_t>(i - lo_.x()) * sub_.y() + (j - lo_.y())) * sub_.z() + (k - lo_.z());
  }

  Vec3 origin_;
  float cell_;
  Eigen::Vector3i dims_;
  size_t max_work_;
  size_t work_ = 0;
  std::vector<float> values_;
  std::vector<uint8_t> inside_;
  // The current mesh's sub-grid: cells [lo_, lo_ + sub_).
  Eigen::Vector3i lo_, sub_;
  std::vector<float> dist2_;
  std::vector<uint8_t> state_;
  std::vector<uint32_t> stack_;
};

absl::Status Voxelizer::RasterizeTriangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 tmin = a.cwiseMin(b).cwiseMin(c) - Vec3::Constant(cell_);
  const Vec3 tmax = a.cwiseMax(b).cwiseMax(c) + Vec3::Constant(cell_);
  int lo[3], hi[3];
  for (int axis = 0; axis < 3; ++axis) {
    CentreRange(tmin[axis], tmax[axis], origin_[axis], cell_, dims_[axis], &lo[axis], &hi[axis]);
    lo[axis] = std::max(lo[axis], lo_[axis]);
    hi[axis] = std::min(hi[axis], lo_[axis] + sub_[axis] - 1);
    if (lo[axis] > hi[axis]) return absl::OkStatus();
  }
  // Walk the columns along the normal's dominant axis; in each, only the
  // cells whose centre is within one cell of the plane can be within one
  // cell of the triangle. That keeps large slanted triangles at
  // O(area / cell^2) work instead of O(bounding box volume).
  const Vec3 normal = (b - a).cross(c - a);
  int w;
  normal.cwiseAbs().maxCoeff(&w);
  const int u = (w + 1) % 3, v = (w + 2) % 3;
  const float nw = normal[w];
  const bool slab = std::abs(nw) > 0.0f && normal.allFinite();
  const float half = slab ? cell_ * normal.norm() / std::abs(nw) * 1.001f + 1e-6f : 0.0f;
  const float limit2 = cell_ * cell_;
  const float normal2 = normal.squaredNorm();
  size_t columns = static_cast<size_t>(hi[u] - lo[u] + 1) * (hi[v] - lo[v] + 1);
  const size_t per_column =
      slab ? static_cast<size_t>(2.0f * half / cell_) + 2 : static_cast<size_t>(hi[w] - lo[w] + 1);
  work_ += columns * std::min(per_column, static_cast<size_t>(hi[w] - lo[w] + 1));
  if (work_ > max_work_) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "voxelising needs more than %d point-triangle distance evaluations", max_work_));
  }
  int idx[3];
  for (idx[u] = lo[u]; idx[u] <= hi[u]; ++idx[u]) {
    const float cu = origin_[u] + (idx[u] + 0.5f) * cell_;
    for (idx[v] = lo[v]; idx[v] <= hi[v]; ++idx[v]) {
      const float cv = origin_[v] + (idx[v] + 0.5f) * cell_;
      int wlo = lo[w], whi = hi[w];
      if (slab) {
        const float on_plane = a[w] - (normal[u] * (cu - a[u]) + normal[v] * (cv - a[v])) / nw;
        int slab_lo, slab_hi;
        CentreRange(on_plane - half, on_plane + half, origin_[w], cell_, dims_[w], &slab_lo,
                    &slab_hi);
        wlo = std::max(wlo, slab_lo);
        whi = std::min(whi, slab_hi);
      }
      for (idx[w] = wlo; idx[w] <= whi; ++idx[w]) {
        const Vec3 centre = origin_ +
                            Eigen::Vector3i(idx[0], idx[1], idx[2]).cast<float>() * cell_ +
                            Vec3::Constant(0.5f * cell_);
        float& best = dist2_[SubIndex(idx[0], idx[1], idx[2])];
        // The distance to the plane bounds the distance to the triangle
        // from below: a cell already closer to another triangle is skipped.
        if (slab) {
          const float plane = (centre - a).dot(normal);
          if (plane * plane >= std::min(best, limit2) * normal2) continue;
        }
        const float d2 = PointTriangleDistanceSquared(centre, a, b, c);
        if (d2 < limit2) best = std::min(best, d2);
      }
    }
  }
  return absl::OkStatus();
}

absl::Status Voxelizer::AddMesh(const TriangleMesh& mesh) {
  const geometry::Aabb bounds = mesh.Bounds();
  if (bounds.Empty()) return absl::OkStatus();
  Eigen::Vector3i hi;
  for (int a = 0; a < 3; ++a) {
    const int first = static_cast<int>(std::floor((bounds.min[a] - origin_[a]) / cell_)) - kPad;
    const int last = static_cast<int>(std::floor((bounds.max[a] - origin_[a]) / cell_)) + kPad;
    lo_[a] = std::clamp(first, 0, dims_[a] - 1);
    hi[a] = std::clamp(last, 0, dims_[a] - 1);
  }
  sub_ = hi - lo_ + Eigen::Vector3i::Ones();
  const size_t n = static_cast<size_t>(sub_.x()) * sub_.y() * sub_.z();
  dist2_.assign(n, std::numeric_limits<float>::infinity());
  for (const auto& t : mesh.triangles) {
    absl::Status s =
        RasterizeTriangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    if (!s.ok()) return s;
  }

  // Flood-fill the exterior from the sub-grid's boundary.
  enum : uint8_t { kUnknown = 0, kSurface = 1, kExterior = 2 };
  const float surface2 = (kSurfaceCellFactor * cell_) * (kSurfaceCellFactor * cell_);
  state_.resize(n);
  for (size_t i = 0; i < n; ++i) state_[i] = dist2_[i] <= surface2 ? kSurface : kUnknown;
  stack_.clear();
  auto seed = [&](size_t i) {
    if (state_[i] == kUnknown) {
      state_[i] = kExterior;
      stack_.push_back(static_cast<uint32_t>(i));
    }
  };
  const int sx = sub_.x(), sy = sub_.y(), sz = sub_.z();
  for (int i = 0; i < sx; ++i) {
    for (int j = 0; j < sy; ++j) {
      for (int k = 0; k < sz; ++k) {
        if (i == 0 || j == 0 || k == 0 || i == sx - 1 || j == sy - 1 || k == sz - 1) {
          seed((static_cast<size_t>(i) * sy + j) * sz + k);
        }
      }
    }
  }
  const size_t step_i = static_cast<size_t>(sy) * sz, step_j = sz;
  while (!stack_.empty()) {
    const size_t c = stack_.back();
    stack_.pop_back();
    const int i = static_cast<int>(c / step_i), j = static_cast<int>((c / step_j) % sy),
              k = static_cast<int>(c % sz);
    if (i > 0) seed(c - step_i);
    if (i < sx - 1) seed(c + step_i);
    if (j > 0) seed(c - step_j);
    if (j < sy - 1) seed(c + step_j);
    if (k > 0) seed(c - 1);
    if (k < sz - 1) seed(c + 1);
  }

  for (int i = 0; i < sx; ++i) {
    for (int j = 0; j < sy; ++j) {
      for (int k = 0; k < sz; ++k) {
        const size_t s = (static_cast<size_t>(i) * sy + j) * sz + k;
        const bool interior = state_[s] == kUnknown;
        const float value = OccupancyValue(std::sqrt(dist2_[s]), interior, cell_);
        if (value <= 0.0f) continue;
        const size_t g =
            (static_cast<size_t>(lo_.x() + i) * dims_.y() + lo_.y() + j) * dims_.z() + lo_.z() + k;
        values_[g] = std::max(values_[g], value);
        if (interior) inside_[g] = 1;
      }
    }
  }
  return absl::OkStatus();
}

}  // namespace

absl::StatusOr<OccupancyField> VoxelizeMeshes(absl::Span<const TriangleMesh* const> meshes,
                                              const VoxelizeOptions& options) {
  const float cell = options.cell_size;
  if (!(std::isfinite(cell) && cell > 0.0f)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("cell_size must be finite and > 0, got %g", cell));
  }
  geometry::Aabb bounds;
  for (const TriangleMesh* mesh : meshes) {
    for (const auto& t : mesh->triangles) {
      for (uint32_t index : t) bounds.Extend(mesh->vertices[index]);
    }
  }
  if (bounds.Empty()) return OccupancyField();
  const Vec3 origin = bounds.min - Vec3::Constant(kPad * cell);
  Eigen::Vector3i dims;
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double n =
        std::floor((static_cast<double>(bounds.max[a]) - bounds.min[a]) / cell) + 1 + 2 * kPad;
    cells *= n;
    if (!(cells <= static_cast<double>(options.max_cells))) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "the occupancy grid over %.2f x %.2f x %.2f m at %g m cells exceeds %d cells",
          bounds.Size().x(), bounds.Size().y(), bounds.Size().z(), cell, options.max_cells));
    }
    dims[a] = static_cast<int>(n);
  }
  if (cells > static_cast<double>(std::numeric_limits<uint32_t>::max())) {
    return absl::ResourceExhaustedError("the occupancy grid needs 2^32 or more cells");
  }
  Voxelizer voxelizer(origin, cell, dims, options.max_distance_evaluations);
  for (const TriangleMesh* mesh : meshes) {
    if (absl::Status s = voxelizer.AddMesh(*mesh); !s.ok()) return s;
  }
  return std::move(voxelizer).Finish();
}

}  // namespace samp::scene
