#include "core/motion/world.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>

#include "absl/status/status.h"
#include "absl/strings/str_format.h"

namespace samp::motion {
namespace {

// Upward faces only: a floor slab's underside and its side faces are not
// walkable surface. cos(60 deg): steeper than a ramp anyone walks up.
constexpr float kMinUpwardNormal = 0.5f;
// A surface more than this above the lowest floor point is a table top or a
// mezzanine the character does not stand on (world.h).
constexpr float kMaxFloorRise = 0.5f;

}  // namespace

absl::StatusOr<std::unique_ptr<const FloorMap>> FloorMap::Build(const scene::Scene& scene,
                                                                float cell_size) {
  if (!std::isfinite(cell_size) || cell_size < 0.01f || cell_size > 1.0f) {
    return absl::InvalidArgumentError(
        absl::StrFormat("cell_size: must be in [0.01, 1] m, got %g", cell_size));
  }
  auto map = std::unique_ptr<FloorMap>(new FloorMap());
  map->cell_size_ = cell_size;
  const geometry::Aabb& bounds = scene.bounds();
  if (bounds.Empty()) {
    map->heights_.assign(1, 0.0f);
    return std::unique_ptr<const FloorMap>(std::move(map));
  }
  map->min_x_ = bounds.min.x();
  map->min_z_ = bounds.min.z();
  const double columns = std::ceil((bounds.max.x() - bounds.min.x()) / cell_size) + 1.0;
  const double rows = std::ceil((bounds.max.z() - bounds.min.z()) / cell_size) + 1.0;
  if (columns * rows > static_cast<double>(kMaxCells)) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "floor map: %.0f x %.0f cells of %g m exceed %zu", columns, rows, cell_size, kMaxCells));
  }
  map->columns_ = static_cast<int>(columns);
  map->rows_ = static_cast<int>(rows);
  const size_t cells = static_cast<size_t>(map->columns_) * static_cast<size_t>(map->rows_);

  // The lowest point of any upward floor face sets the band a floor may lie in.
  float lowest = geometry::kInfinity;
  for (const scene::SceneObject& object : scene.objects()) {
    if (object.category != scene::ObjectCategory::kFloor) continue;
    const auto& v = object.world_mesh.vertices;
    for (const auto& t : object.world_mesh.triangles) {
      const Vec3 n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
      const float length = n.norm();
      if (length <= 0.0f || n.y() < kMinUpwardNormal * length) continue;
      lowest = std::min({lowest, v[t[0]].y(), v[t[1]].y(), v[t[2]].y()});
    }
  }
  if (!std::isfinite(lowest)) {
    map->columns_ = map->rows_ = 1;
    map->heights_.assign(1, bounds.min.y());
    return std::unique_ptr<const FloorMap>(std::move(map));
  }

  constexpr float kUnset = -std::numeric_limits<float>::infinity();
  std::vector<float> heights(cells, kUnset);
  const float ceiling = lowest + kMaxFloorRise;
  for (const scene::SceneObject& object : scene.objects()) {
    if (object.category != scene::ObjectCategory::kFloor) continue;
    const auto& v = object.world_mesh.vertices;
    for (const auto& t : object.world_mesh.triangles) {
      const Vec3& a = v[t[0]];
      const Vec3& b = v[t[1]];
      const Vec3& c = v[t[2]];
      const Vec3 n = (b - a).cross(c - a);
      const float length = n.norm();
      if (length <= 0.0f || n.y() < kMinUpwardNormal * length) continue;
      // Barycentric rasterisation of the x-z projection at cell centres.
      const float min_x = std::min({a.x(), b.x(), c.x()});
      const float max_x = std::max({a.x(), b.x(), c.x()});
      const float min_z = std::min({a.z(), b.z(), c.z()});
      const float max_z = std::max({a.z(), b.z(), c.z()});
      const int c0 = std::max(0, static_cast<int>(std::floor((min_x - map->min_x_) / cell_size)));
      const int c1 = std::min(map->columns_ - 1,
                              static_cast<int>(std::ceil((max_x - map->min_x_) / cell_size)));
      const int r0 = std::max(0, static_cast<int>(std::floor((min_z - map->min_z_) / cell_size)));
      const int r1 =
          std::min(map->rows_ - 1, static_cast<int>(std::ceil((max_z - map->min_z_) / cell_size)));
      const float det = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
      if (std::fabs(det) < 1e-12f) continue;
      const Vec3* corners[3] = {&a, &b, &c};
      for (int r = r0; r <= r1; ++r) {
        const float z = map->min_z_ + (static_cast<float>(r) + 0.5f) * cell_size;
        // Only the cells near the triangle's x-extent on this row (its
        // edges' crossings of the row, one cell of margin for the edge
        // tolerance): a long thin triangle costs its cells, not its box.
        const float zc = std::clamp(z, min_z, max_z);
        float x_lo = max_x, x_hi = min_x;
        for (int i = 0; i < 3; ++i) {
          const Vec3& p = *corners[i];
          const Vec3& q = *corners[(i + 1) % 3];
          if ((p.z() - zc) * (q.z() - zc) > 0.0f) continue;
          const float x = p.z() == q.z() ? std::min(p.x(), q.x())
                                         : p.x() + (q.x() - p.x()) * (zc - p.z()) / (q.z() - p.z());
          const float x_far = p.z() == q.z() ? std::max(p.x(), q.x()) : x;
          x_lo = std::min(x_lo, x);
          x_hi = std::max(x_hi, x_far);
        }
        const int from =
            std::max(c0, static_cast<int>(std::floor((x_lo - map->min_x_) / cell_size)) - 1);
        const int to =
            std::min(c1, static_cast<int>(std::ceil((x_hi - map->min_x_) / cell_size)) + 1);
        for (int col = from; col <= to; ++col) {
          const float x = map->min_x_ + (static_cast<float>(col) + 0.5f) * cell_size;
          const float u = ((x - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (z - a.z())) / det;
          const float w = ((b.x() - a.x()) * (z - a.z()) - (x - a.x()) * (b.z() - a.z())) / det;
          constexpr float kEdge = -1e-5f;  // cells on a shared edge belong to both faces
          if (u < kEdge || w < kEdge || u + w > 1.0f - kEdge) continue;
          const float y = a.y() + u * (b.y() - a.y()) + w * (c.y() - a.y());
          if (y > ceiling) continue;
          float& h = heights[static_cast<size_t>(r) * map->columns_ + col];
          h = std::max(h, y);
        }
      }
    }
  }

  // Uncovered cells take the nearest covered cell's height (breadth-first
  // over 4-neighbours, so "nearest" is in steps; enough for gaps between
  // floor tiles and the margin around the room).
  std::deque<size_t> frontier;
  for (size_t i = 0; i < cells; ++i) {
    if (heights[i] != kUnset) frontier.push_back(i);
  }
  map->covered_.assign(cells, false);
  for (size_t i : frontier) map->covered_[i] = true;
  if (frontier.empty()) {
    std::fill(heights.begin(), heights.end(), lowest);
  }
  while (!frontier.empty()) {
    const size_t i = frontier.front();
    frontier.pop_front();
    const int r = static_cast<int>(i / map->columns_);
    const int col = static_cast<int>(i % map->columns_);
    const int neighbours[4][2] = {{r - 1, col}, {r + 1, col}, {r, col - 1}, {r, col + 1}};
    for (const auto& n : neighbours) {
      if (n[0] < 0 || n[0] >= map->rows_ || n[1] < 0 || n[1] >= map->columns_) continue;
      const size_t j = static_cast<size_t>(n[0]) * map->columns_ + n[1];
      if (heights[j] != kUnset) continue;
      heights[j] = heights[i];
      frontier.push_back(j);
    }
  }
  map->heights_ = std::move(heights);
  return std::unique_ptr<const FloorMap>(std::move(map));
}

size_t FloorMap::MemoryBytes() const {
  return sizeof(*this) + heights_.capacity() * sizeof(float) + (covered_.capacity() + 7) / 8;
}

float FloorMap::HeightAt(float x, float z) const {
  if (!std::isfinite(x) || !std::isfinite(z)) return heights_.front();
  const int col =
      std::clamp(static_cast<int>(std::floor((x - min_x_) / cell_size_)), 0, columns_ - 1);
  const int row = std::clamp(static_cast<int>(std::floor((z - min_z_) / cell_size_)), 0, rows_ - 1);
  return heights_[static_cast<size_t>(row) * columns_ + col];
}

bool FloorMap::Covers(float x, float z) const {
  if (covered_.empty()) return true;
  if (!std::isfinite(x) || !std::isfinite(z)) return false;
  const int col = static_cast<int>(std::floor((x - min_x_) / cell_size_));
  const int row = static_cast<int>(std::floor((z - min_z_) / cell_size_));
  if (col < 0 || col >= columns_ || row < 0 || row >= rows_) return false;
  return covered_[static_cast<size_t>(row) * columns_ + col];
}

bool InsideAWall(const scene::Scene& scene, const Vec3& p) {
  for (const scene::SceneObject& o : scene.objects()) {
    if (o.category == scene::ObjectCategory::kWall &&
        o.local_bounds.Contains(o.pose.inverse() * p)) {
      return true;
    }
  }
  return false;
}

bool InEngagedRegion(const scene::Scene& scene, const FloorMap& floor, float agent_radius,
                     const scene::SceneObject& object, const Vec3& p) {
  const geometry::Aabb& b = object.world_bounds;
  const float pad = agent_radius + kEngagedPad;
  if (p.x() < b.min.x() - pad || p.x() > b.max.x() + pad || p.z() < b.min.z() - pad ||
      p.z() > b.max.z() + pad) {
    return false;
  }
  if (!floor.Covers(p.x(), p.z())) return false;
  for (const scene::SceneObject& o : scene.objects()) {
    if (o.category != scene::ObjectCategory::kWall) continue;
    const geometry::Aabb& w = o.world_bounds;
    if (p.x() >= w.min.x() && p.x() <= w.max.x() && p.z() >= w.min.z() && p.z() <= w.max.z()) {
      return false;
    }
  }
  return true;
}

absl::StatusOr<std::shared_ptr<const World>> BuildWorld(
    std::shared_ptr<const scene::Scene> scene, const nav::AgentParams& agent,
    std::shared_ptr<const model::MotionNet> motion_net,
    std::shared_ptr<const model::GoalNet> goal_net) {
  if (scene == nullptr) return absl::InvalidArgumentError("scene: null");
  if (motion_net == nullptr) return absl::InvalidArgumentError("motion_net: null");
  if (goal_net == nullptr) return absl::InvalidArgumentError("goal_net: null");
  absl::StatusOr<std::unique_ptr<const nav::NavMesh>> navmesh =
      nav::NavMesh::Build(nav::NavInputFromScene(*scene), agent);
  if (!navmesh.ok()) return navmesh.status();
  absl::StatusOr<std::unique_ptr<const FloorMap>> floor = FloorMap::Build(*scene);
  if (!floor.ok()) return floor.status();
  auto world = std::make_shared<World>();
  world->scene = std::move(scene);
  world->navmesh = *std::move(navmesh);
  world->floor = *std::move(floor);
  world->motion_net = std::move(motion_net);
  world->goal_net = std::move(goal_net);
  return std::shared_ptr<const World>(std::move(world));
}

}  // namespace samp::motion
