#include "tests/core/nav/nav_test_support.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <utility>

namespace samp::nav::testing {
namespace {

constexpr float kFloorThickness = 0.1f;
constexpr float kWallThickness = 0.1f;
constexpr float kWallHeight = 2.5f;

using geometry::Vec2;

Vec2 Flat(const Vec3& p) { return Vec2(p.x(), p.z()); }

float Cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

float PointSegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const float len2 = ab.squaredNorm();
  const float t = len2 > 0.0f ? std::clamp((p - a).dot(ab) / len2, 0.0f, 1.0f) : 0.0f;
  return (a + t * ab - p).norm();
}

// Proper or touching intersection of segments pq and rs.
bool SegmentsIntersect(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s) {
  const float d1 = Cross(r, s, p);
  const float d2 = Cross(r, s, q);
  const float d3 = Cross(p, q, r);
  const float d4 = Cross(p, q, s);
  return ((d1 > 0) != (d2 > 0) || d1 == 0 || d2 == 0) &&
         ((d3 > 0) != (d4 > 0) || d3 == 0 || d4 == 0);
}

bool InsideConvex(const Vec2& p, const Footprint& f) {
  bool positive = false;
  bool negative = false;
  for (size_t i = 0; i < f.corners.size(); ++i) {
    const float c = Cross(f.corners[i], f.corners[(i + 1) % f.corners.size()], p);
    positive = positive || c > 0;
    negative = negative || c < 0;
  }
  return !(positive && negative);
}

float EdgeDistance(float x, float z, const Rect& floor) {
  return std::min({x - floor.min_x, floor.max_x - x, z - floor.min_z, floor.max_z - z});
}

}  // namespace

void AddBox(const Vec3& min, const Vec3& max, scene::TriangleMesh* mesh) {
  const auto base = static_cast<uint32_t>(mesh->vertices.size());
  for (int i = 0; i < 8; ++i) {
    mesh->vertices.emplace_back((i & 1) ? max.x() : min.x(), (i & 2) ? max.y() : min.y(),
                                (i & 4) ? max.z() : min.z());
  }
  // Counter-clockwise seen from outside; vertex i has bit 0 = x, 1 = y, 2 = z.
  static constexpr uint32_t kFaces[12][3] = {
      {0, 4, 6}, {0, 6, 2},  // -x
      {1, 3, 7}, {1, 7, 5},  // +x
      {0, 1, 5}, {0, 5, 4},  // -y
      {2, 6, 7}, {2, 7, 3},  // +y
      {0, 2, 3}, {0, 3, 1},  // -z
      {4, 5, 7}, {4, 7, 6},  // +z
  };
  for (const auto& f : kFaces) mesh->triangles.push_back({base + f[0], base + f[1], base + f[2]});
}

RoomBuilder::RoomBuilder(float min_x, float min_z, float max_x, float max_z)
    : floor_{min_x, min_z, max_x, max_z} {
  AddBox(Vec3(min_x, -kFloorThickness, min_z), Vec3(max_x, 0.0f, max_z), &walkable_);
}

RoomBuilder& RoomBuilder::Box(float min_x, float min_z, float max_x, float max_z, float top,
                              float bottom) {
  AddBox(Vec3(min_x, bottom, min_z), Vec3(max_x, top, max_z), &obstacles_);
  footprints_.push_back(ToFootprint({min_x, min_z, max_x, max_z}));
  return *this;
}

RoomBuilder& RoomBuilder::RotatedBox(float x, float z, float half_x, float half_z, float yaw,
                                     float top) {
  const auto base = static_cast<uint32_t>(obstacles_.vertices.size());
  AddBox(Vec3(-half_x, 0.0f, -half_z), Vec3(half_x, top, half_z), &obstacles_);
  const Eigen::AngleAxisf turn(yaw, Vec3::UnitY());
  for (size_t i = base; i < obstacles_.vertices.size(); ++i) {
    obstacles_.vertices[i] = turn * obstacles_.vertices[i] + Vec3(x, 0.0f, z);
  }
  Footprint footprint;
  for (const Vec3& corner : {Vec3(-half_x, 0, -half_z), Vec3(half_x, 0, -half_z),
                             Vec3(half_x, 0, half_z), Vec3(-half_x, 0, half_z)}) {
    footprint.corners.push_back(Flat(turn * corner + Vec3(x, 0.0f, z)));
  }
  footprints_.push_back(std::move(footprint));
  return *this;
}

RoomBuilder& RoomBuilder::Walls() {
  const Rect f = floor_;
  const float t = kWallThickness;
  Box(f.min_x, f.min_z, f.max_x, f.min_z + t, kWallHeight);
  Box(f.min_x, f.max_z - t, f.max_x, f.max_z, kWallHeight);
  Box(f.min_x, f.min_z, f.min_x + t, f.max_z, kWallHeight);
  Box(f.max_x - t, f.min_z, f.max_x, f.max_z, kWallHeight);
  return *this;
}

NavInput RoomBuilder::Input() const {
  NavInput input;
  input.walkable = walkable_;
  input.obstacles = obstacles_;
  for (const Vec3& v : walkable_.vertices) input.bounds.Extend(v);
  for (const Vec3& v : obstacles_.vertices) input.bounds.Extend(v);
  return input;
}

Footprint ToFootprint(const Rect& r) {
  return {{Vec2(r.min_x, r.min_z), Vec2(r.max_x, r.min_z), Vec2(r.max_x, r.max_z),
           Vec2(r.min_x, r.max_z)}};
}

float PointFootprintDistance(const Vec3& point, const Footprint& f) {
  const Vec2 p = Flat(point);
  if (InsideConvex(p, f)) return 0.0f;
  float best = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < f.corners.size(); ++i) {
    best = std::min(best,
                    PointSegmentDistance(p, f.corners[i], f.corners[(i + 1) % f.corners.size()]));
  }
  return best;
}

float SegmentFootprintDistance(const Vec3& a3, const Vec3& b3, const Footprint& f) {
  const Vec2 a = Flat(a3);
  const Vec2 b = Flat(b3);
  if (InsideConvex(a, f) || InsideConvex(b, f)) return 0.0f;
  const size_t n = f.corners.size();
  for (size_t i = 0; i < n; ++i) {
    if (SegmentsIntersect(a, b, f.corners[i], f.corners[(i + 1) % n])) return 0.0f;
  }
  // Disjoint: the nearest pair involves an endpoint of one of the segments.
  float best = std::numeric_limits<float>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& c = f.corners[i];
    const Vec2& d = f.corners[(i + 1) % n];
    best = std::min({best, PointSegmentDistance(a, c, d), PointSegmentDistance(b, c, d),
                     PointSegmentDistance(c, a, b)});
  }
  return best;
}

float PathClearance(const std::vector<Vec3>& waypoints, const std::vector<Footprint>& footprints,
                    const Rect& floor) {
  float best = std::numeric_limits<float>::infinity();
  for (const Vec3& p : waypoints) best = std::min(best, EdgeDistance(p.x(), p.z(), floor));
  for (size_t i = 0; i + 1 < waypoints.size(); ++i) {
    for (const Footprint& f : footprints) {
      best = std::min(best, SegmentFootprintDistance(waypoints[i], waypoints[i + 1], f));
    }
  }
  return best;
}

std::optional<GridPath> GridAStar(const Vec3& start, const Vec3& goal,
                                  const std::vector<Footprint>& footprints, const Rect& floor,
                                  float radius, float cell) {
  const int nx = static_cast<int>(std::floor((floor.max_x - floor.min_x) / cell));
  const int nz = static_cast<int>(std::floor((floor.max_z - floor.min_z) / cell));
  const auto centre = [&](int i) {
    return Vec3(floor.min_x + (i % nx + 0.5f) * cell, 0.0f, floor.min_z + (i / nx + 0.5f) * cell);
  };
  std::vector<char> free(static_cast<size_t>(nx) * nz, 0);
  for (int i = 0; i < nx * nz; ++i) {
    const Vec3 c = centre(i);
    bool ok = EdgeDistance(c.x(), c.z(), floor) >= radius;
    for (const Footprint& f : footprints) ok = ok && PointFootprintDistance(c, f) >= radius;
    free[i] = ok;
  }
  const auto nearest_free = [&](const Vec3& p) {
    int best = -1;
    float best_d = std::numeric_limits<float>::infinity();
    for (int i = 0; i < nx * nz; ++i) {
      if (!free[i]) continue;
      const Vec3 c = centre(i);
      const float d = std::hypot(c.x() - p.x(), c.z() - p.z());
      if (d < best_d) best_d = d, best = i;
    }
    return best;
  };
  const int s = nearest_free(start);
  const int g = nearest_free(goal);
  if (s < 0 || g < 0) return std::nullopt;

  const auto heuristic = [&](int i) {  // octile distance, admissible for 8 moves
    const float dx = std::abs(i % nx - g % nx) * cell;
    const float dz = std::abs(i / nx - g / nx) * cell;
    return std::max(dx, dz) + (std::sqrt(2.0f) - 1.0f) * std::min(dx, dz);
  };
  std::vector<float> cost(free.size(), std::numeric_limits<float>::infinity());
  std::vector<int> parent(free.size(), -1);
  std::vector<char> closed(free.size(), 0);
  using Entry = std::pair<float, int>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  cost[s] = 0.0f;
  open.push({heuristic(s), s});
  while (!open.empty()) {
    const int i = open.top().second;
    open.pop();
    if (closed[i]) continue;
    closed[i] = 1;
    if (i == g) break;
    const int x = i % nx;
    const int z = i / nx;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dz == 0) continue;
        const int x2 = x + dx;
        const int z2 = z + dz;
        if (x2 < 0 || z2 < 0 || x2 >= nx || z2 >= nz) continue;
        const int j = z2 * nx + x2;
        // A diagonal move must not cut the corner of a blocked cell.
        if (!free[j] || closed[j] || !free[z * nx + x2] || !free[z2 * nx + x]) continue;
        const float c = cost[i] + ((dx != 0 && dz != 0) ? std::sqrt(2.0f) : 1.0f) * cell;
        if (c < cost[j]) {
          cost[j] = c;
          parent[j] = i;
          open.push({c + heuristic(j), j});
        }
      }
    }
  }
  if (!closed[g]) return std::nullopt;

  std::vector<Vec3> points = {goal};
  for (int i = g; i >= 0; i = parent[i]) points.push_back(centre(i));
  points.push_back(start);
  std::reverse(points.begin(), points.end());
  for (Vec3& p : points) p.y() = 0.0f;

  GridPath result;
  for (size_t i = 1; i < points.size(); ++i) result.length += (points[i] - points[i - 1]).norm();

  // Shortcut: from each kept point jump to the farthest later point that is
  // visible with the agent radius (5 mm slack for points that sit exactly at
  // the radius); this approaches the true shortest path with clearance.
  const auto visible = [&](const Vec3& a, const Vec3& b) {
    for (const Footprint& f : footprints) {
      if (SegmentFootprintDistance(a, b, f) < radius - 0.005f) return false;
    }
    return true;
  };
  size_t i = 0;
  while (i + 1 < points.size()) {
    size_t j = points.size() - 1;
    while (j > i + 1 && !visible(points[i], points[j])) --j;
    result.smoothed_length += (points[j] - points[i]).norm();
    i = j;
  }
  return result;
}

}  // namespace samp::nav::testing
