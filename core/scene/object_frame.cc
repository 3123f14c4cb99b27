#include "core/scene/object_frame.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "core/geometry/geometry.h"

namespace samp::scene {
namespace {

// Stage 1: a rectangle within this share of the smallest one's area is as
// good a fit (round and polygonal footprints give many).
constexpr double kAreaTie = 0.02;
// Near-smallest rectangles all within this angle of the smallest one are
// one answer (float noise on a box's edges). [Units: rad]
constexpr double kAngleTie = 2.0 * M_PI / 180.0;
// The vertical faces' normals agree when the length of their area-weighted
// mean direction (angles times 4, so that the four sides of a box add up)
// is at least this share of their total weight: 1 for a box, 0 for a
// cylinder.
constexpr double kMinNormalAgreement = 0.25;
// Axes that neither the footprint nor the faces decide (a round chair)
// follow the back when the height above the median top, times the offset
// from the footprint's centre, averages at least this much over the
// surface (the CC0 library's round thonet chair: 0.005; a round backless
// stool: 0). [Units: m^2]
constexpr double kMinBackMoment = 0.002;

// Stage 2: the raster's cell, and the bound on its work (cell visits while
// splatting triangles), beyond which the cell grows.
constexpr double kCell = 0.02;  // [Units: m]
constexpr double kMaxVisits = 16e6;
constexpr int kMaxCellsPerAxis = 1024;
// Geometry higher than this above the object's lowest point is no back
// (a canopy, a lamp on a headboard's shelf). [Units: m]
constexpr double kTopCap = 1.6;
// Behind a side: within kBehindReach outside it, geometry of other objects
// rising kTallAbove above the object's lowest point (a wall, a bookcase;
// not a table or a neighbour's seat) adds kBehindBonus times the share of
// the side it covers. Far less than any backrest rises, so it only decides
// backless pieces. [Units: m]
constexpr double kBehindReach = 0.3;
constexpr double kTallAbove = 1.0;
constexpr double kBehindBonus = 0.05;

// Stage 3: fronts within this of the best are tied. [Units: m]
constexpr double kFrontTie = 0.03;
// A footprint this much longer than wide has a long axis to prefer.
constexpr double kShapeAspect = 1.15;

using P2 = Eigen::Vector2d;  // a point on the floor: (x, z)

// Angle modulo 90 degrees, in [0, pi/2).
double QuarterAngle(double angle) {
  double a = std::fmod(angle, M_PI / 2);
  if (a < 0) a += M_PI / 2;
  return a >= M_PI / 2 ? 0.0 : a;
}

// Distance between two angles modulo 90 degrees, in [0, pi/4].
double QuarterDistance(double a, double b) {
  const double d = QuarterAngle(a - b);
  return std::min(d, M_PI / 2 - d);
}

// Twice the signed area of triangle (o, a, b): positive counter-clockwise.
double Cross(const P2& o, const P2& a, const P2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// The box's horizontal axes at `angle`: u = (cos, sin), v = (-sin, cos) in
// (x, z).
P2 AxisU(double angle) { return P2(std::cos(angle), std::sin(angle)); }
P2 AxisV(double angle) { return P2(-std::sin(angle), std::cos(angle)); }

double RectangleArea(const std::vector<P2>& hull, double angle) {
  const P2 u = AxisU(angle), v = AxisV(angle);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  double a0 = kInf, a1 = -kInf, b0 = kInf, b1 = -kInf;
  for (const P2& p : hull) {
    a0 = std::min(a0, p.dot(u));
    a1 = std::max(a1, p.dot(u));
    b0 = std::min(b0, p.dot(v));
    b1 = std::max(b1, p.dot(v));
  }
  return (a1 - a0) * (b1 - b0);
}

// The angle (modulo 90 degrees) of the pose's horizontal axes.
double PoseAngle(const geometry::Rigid& pose) {
  const Vec3 x = pose.linear().col(0), z = pose.linear().col(2);
  // A tilted pose may stand its x axis upright; its z axis then lies flat.
  if (std::hypot(x.x(), x.z()) >= std::hypot(z.x(), z.z())) {
    return QuarterAngle(std::atan2(x.z(), x.x()));
  }
  return QuarterAngle(std::atan2(z.z(), z.x()));
}

// A point in box coordinates: a along u, y up, b along v (metres).
struct BoxPoint {
  double a, y, b;
  double operator[](int axis) const { return axis == 0 ? a : axis == 1 ? y : b; }
};
using BoxTriangle = std::array<BoxPoint, 3>;

BoxTriangle ToBox(const TriangleMesh& mesh, const std::array<uint32_t, 3>& t, const P2& u,
                  const P2& v) {
  BoxTriangle out;
  for (int k = 0; k < 3; ++k) {
    const Vec3& p = mesh.vertices[t[k]];
    out[k] = {u.x() * p.x() + u.y() * p.z(), double{p.y()}, v.x() * p.x() + v.y() * p.z()};
  }
  return out;
}

// Sutherland-Hodgman against one axis-aligned plane: keeps the part with
// coordinate `axis` <= limit (below) or >= limit. At most n + 1 points out.
int Clip(const BoxPoint* in, int n, int axis, double limit, bool below, BoxPoint* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const BoxPoint& p = in[i];
    const BoxPoint& q = in[(i + 1) % n];
    const double dp = below ? limit - p[axis] : p[axis] - limit;
    const double dq = below ? limit - q[axis] : q[axis] - limit;
    if (dp >= 0) out[m++] = p;
    if ((dp >= 0) != (dq >= 0)) {
      const double t = dp / (dp - dq);
      out[m++] = {p.a + t * (q.a - p.a), p.y + t * (q.y - p.y), p.b + t * (q.b - p.b)};
    }
  }
  return m;
}

// The highest top of geometry over each cell of a rectangle of the box's
// (a, b) plane. Every triangle is clipped to each cell it may cover, so an
// upright face (a backrest's front) marks the cells of its top edge.
class TopRaster {
 public:
  static constexpr double kEmpty = -std::numeric_limits<double>::infinity();

  TopRaster(double a0, double b0, double a1, double b1, double cell)
      : a0_(a0), b0_(b0), cell_(cell) {
    na_ = std::clamp(static_cast<int>(std::ceil((a1 - a0) / cell - 1e-9)), 1, kMaxCellsPerAxis);
    nb_ = std::clamp(static_cast<int>(std::ceil((b1 - b0) / cell - 1e-9)), 1, kMaxCellsPerAxis);
    top_.assign(static_cast<size_t>(na_) * nb_, kEmpty);
  }

  // Geometry above `y_cap` is left out.
  void Splat(const BoxTriangle& t, double y_cap) {
    const auto [amin, amax] = std::minmax({t[0].a, t[1].a, t[2].a});
    const auto [bmin, bmax] = std::minmax({t[0].b, t[1].b, t[2].b});
    const int i0 = std::max(0, static_cast<int>(std::floor((amin - a0_) / cell_)));
    const int i1 = std::min(na_ - 1, static_cast<int>(std::floor((amax - a0_) / cell_)));
    const int j0 = std::max(0, static_cast<int>(std::floor((bmin - b0_) / cell_)));
    const int j1 = std::min(nb_ - 1, static_cast<int>(std::floor((bmax - b0_) / cell_)));
    if (i0 > i1 || j0 > j1) return;
    // 3 points, plus at most one per clipping plane.
    std::array<BoxPoint, 8> capped, p, q, r, s;
    const int n = Clip(t.data(), 3, 1, y_cap, true, capped.data());
    if (n == 0) return;
    for (int i = i0; i <= i1; ++i) {
      const double a = a0_ + i * cell_;
      const int n1 = Clip(capped.data(), n, 0, a, false, p.data());
      const int n2 = Clip(p.data(), n1, 0, a + cell_, true, q.data());
      if (n2 == 0) continue;
      for (int j = j0; j <= j1; ++j) {
        const double b = b0_ + j * cell_;
        const int n3 = Clip(q.data(), n2, 2, b, false, r.data());
        const int n4 = Clip(r.data(), n3, 2, b + cell_, true, s.data());
        double& top = top_[Index(i, j)];
        for (int k = 0; k < n4; ++k) top = std::max(top, s[k].y);
      }
    }
  }

  int na() const { return na_; }
  int nb() const { return nb_; }
  double a_centre(int i) const { return a0_ + (i + 0.5) * cell_; }
  double b_centre(int j) const { return b0_ + (j + 0.5) * cell_; }
  double top(int i, int j) const { return top_[Index(i, j)]; }
  const std::vector<double>& tops() const { return top_; }

 private:
  size_t Index(int i, int j) const { return static_cast<size_t>(i) * nb_ + j; }
  double a0_, b0_, cell_;
  int na_ = 1, nb_ = 1;
  std::vector<double> top_;
};

// A cell size from kCell up at which splatting `triangles` over a region of
// `extent_a` x `extent_b` metres visits at most about kMaxVisits cells.
double ChooseCell(const std::vector<BoxTriangle>& triangles, double extent_a, double extent_b) {
  const double longest = std::max({extent_a, extent_b, kCell});
  double cell = std::max(kCell, longest / kMaxCellsPerAxis);
  for (int round = 0; round < 40 && cell < longest; ++round) {
    double visits = 0;
    for (const BoxTriangle& t : triangles) {
      const auto [amin, amax] = std::minmax({t[0].a, t[1].a, t[2].a});
      const auto [bmin, bmax] = std::minmax({t[0].b, t[1].b, t[2].b});
      visits += (std::min(amax - amin, extent_a) / cell + 2) *
                (std::min(bmax - bmin, extent_b) / cell + 2);
    }
    if (visits <= kMaxVisits) break;
    cell *= std::max(1.1, std::sqrt(visits / kMaxVisits));
  }
  return cell;
}

// The mesh's extent in box coordinates.
struct BoxExtent {
  double a0, a1, b0, b1, y0, y1;
};

BoxExtent ExtentOf(const TriangleMesh& mesh, const P2& u, const P2& v) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  BoxExtent e{kInf, -kInf, kInf, -kInf, kInf, -kInf};
  for (const Vec3& p : mesh.vertices) {
    const double a = u.x() * p.x() + u.y() * p.z(), b = v.x() * p.x() + v.y() * p.z();
    e.a0 = std::min(e.a0, a);
    e.a1 = std::max(e.a1, a);
    e.b0 = std::min(e.b0, b);
    e.b1 = std::max(e.b1, b);
    e.y0 = std::min(e.y0, double{p.y()});
    e.y1 = std::max(e.y1, double{p.y()});
  }
  return e;
}

// The mesh's top raster over its extent in the (u, v) axes, up to kTopCap
// above its lowest point, and the median top of the filled cells: the seat
// or the mattress, since most of a seat's footprint is seat.
struct OwnTops {
  TopRaster raster;
  double reference;
};

OwnTops TopsOf(const TriangleMesh& mesh, const P2& u, const P2& v, const BoxExtent& e) {
  std::vector<BoxTriangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) triangles.push_back(ToBox(mesh, t, u, v));
  TopRaster raster(e.a0, e.b0, e.a1, e.b1, ChooseCell(triangles, e.a1 - e.a0, e.b1 - e.b0));
  for (const BoxTriangle& t : triangles) raster.Splat(t, e.y0 + kTopCap);
  std::vector<double> filled;
  for (double top : raster.tops()) {
    if (top != TopRaster::kEmpty) filled.push_back(top);
  }
  double reference = e.y0;
  if (!filled.empty()) {
    std::nth_element(filled.begin(), filled.begin() + filled.size() / 2, filled.end());
    reference = filled[filled.size() / 2];
  }
  return {std::move(raster), reference};
}

// Where a piece rises above its seat, seen from its footprint's centre
// (the hull's centroid): the angle (modulo 90 degrees) of the mean over its
// surface of (height above the median top) x (offset from the centre),
// summed per triangle at its centroid; nullopt when that mean is shorter
// than kMinBackMoment (no back, or one all round). Exact sums rather than a
// raster's cells, which alias a back's direction by a few degrees.
std::optional<double> BackAngle(const TriangleMesh& mesh, const std::vector<P2>& hull) {
  const P2 u(1, 0), v(0, 1);
  const double reference = TopsOf(mesh, u, v, ExtentOf(mesh, u, v)).reference;
  P2 centre = P2::Zero();
  double hull_area = 0;
  for (size_t i = 1; i + 1 < hull.size(); ++i) {
    const double area = 0.5 * Cross(hull[0], hull[i], hull[i + 1]);
    centre += area * (hull[0] + hull[i] + hull[i + 1]) / 3.0;
    hull_area += area;
  }
  if (!(hull_area > 0)) return std::nullopt;
  centre /= hull_area;
  P2 moment = P2::Zero();
  double surface = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3& p0 = mesh.vertices[t[0]];
    const Vec3& p1 = mesh.vertices[t[1]];
    const Vec3& p2 = mesh.vertices[t[2]];
    const double area = 0.5 * (p1 - p0).cross(p2 - p0).norm();
    const Vec3 c = (p0 + p1 + p2) / 3.0f;
    moment += area * std::max(0.0, c.y() - reference) * (P2(c.x(), c.z()) - centre);
    surface += area;
  }
  if (!(surface > 0)) return std::nullopt;
  moment /= surface;
  if (moment.norm() < kMinBackMoment) return std::nullopt;
  return QuarterAngle(std::atan2(moment.y(), moment.x()));
}

// Stage 1: the angle of the box's u axis in the floor plane.
double ChooseAxisAngle(const TriangleMesh& mesh, const geometry::Rigid& pose, AxesFrom* from) {
  std::vector<P2> points;
  points.reserve(mesh.vertices.size());
  for (const Vec3& v : mesh.vertices) points.emplace_back(v.x(), v.z());
  const std::vector<P2> hull = geometry::ConvexHull(std::move(points));
  if (hull.size() == 2) {  // a flat upright panel: along it
    *from = AxesFrom::kFootprint;
    const P2 d = hull[1] - hull[0];
    return QuarterAngle(std::atan2(d.y(), d.x()));
  }
  if (hull.size() < 2) {
    *from = AxesFrom::kPose;
    return PoseAngle(pose);
  }
  // The smallest enclosing rectangle has a side on a hull edge (rotating
  // calipers); every edge's rectangle is measured.
  std::vector<std::pair<double, double>> candidates;  // (angle, area)
  candidates.reserve(hull.size());
  double best_angle = 0, best_area = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < hull.size(); ++i) {
    const P2 d = hull[(i + 1) % hull.size()] - hull[i];
    const double angle = QuarterAngle(std::atan2(d.y(), d.x()));
    const double area = RectangleArea(hull, angle);
    candidates.emplace_back(angle, area);
    if (area < best_area) {
      best_area = area;
      best_angle = angle;
    }
  }
  const double tie_area = best_area * (1.0 + kAreaTie);
  std::vector<double> near;
  bool unique = true;
  for (const auto& [angle, area] : candidates) {
    if (area > tie_area) continue;
    near.push_back(angle);
    if (QuarterDistance(angle, best_angle) > kAngleTie) unique = false;
  }
  // Of the near-smallest rectangles, the one at `target` if it is one, else
  // the nearest to it.
  auto nearest = [&](double target) {
    target = QuarterAngle(target);
    if (RectangleArea(hull, target) <= tie_area) return target;
    double chosen = near.front();
    for (double angle : near) {
      if (QuarterDistance(angle, target) < QuarterDistance(chosen, target)) chosen = angle;
    }
    return chosen;
  };
  // The faces' normals are exact where the outline is not (a bed's rounded
  // corners or a chair's splayed legs tilt the smallest rectangle by a
  // degree or two), so they choose among near-smallest rectangles whenever
  // they agree.
  P2 sum = P2::Zero();
  double weight = 0;
  for (const auto& t : mesh.triangles) {
    const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                       .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
    const double w = std::hypot(double{n.x()}, double{n.z()});  // twice the upright area
    if (w <= 0) continue;
    const double phi = 4.0 * std::atan2(double{n.z()}, double{n.x()});
    sum += w * P2(std::cos(phi), std::sin(phi));
    weight += w;
  }
  if (weight > 0 && sum.norm() >= kMinNormalAgreement * weight) {
    const double normals = QuarterAngle(std::atan2(sum.y(), sum.x()) / 4.0);
    if (!unique || RectangleArea(hull, normals) <= tie_area) {
      *from = AxesFrom::kFaceNormals;
      return nearest(normals);
    }
  }
  if (unique) {
    *from = AxesFrom::kFootprint;
    return best_angle;
  }
  if (const std::optional<double> back = BackAngle(mesh, hull); back.has_value()) {
    *from = AxesFrom::kBack;
    return *back;
  }
  *from = AxesFrom::kPose;
  return nearest(PoseAngle(pose));
}

// The four sides of the box: +a, -a, +b, -b (side ^ 1 is the opposite one).
constexpr int kSides = 4;
bool FacesAlongA(int side) { return side < 2; }
bool Positive(int side) { return side % 2 == 0; }

// Per side: the mean over the side's length of how far the highest top in
// the half of the box nearest the side rises above the median top.
std::array<double, kSides> SideHeights(const OwnTops& tops, const BoxExtent& e) {
  const TopRaster& raster = tops.raster;
  std::array<double, kSides> height{};
  for (int side = 0; side < kSides; ++side) {
    const bool along_a = FacesAlongA(side);  // then its columns run along b
    const double middle = along_a ? 0.5 * (e.a0 + e.a1) : 0.5 * (e.b0 + e.b1);
    const int columns = along_a ? raster.nb() : raster.na();
    const int rows = along_a ? raster.na() : raster.nb();
    double sum = 0;
    for (int c = 0; c < columns; ++c) {
      double highest = TopRaster::kEmpty;
      for (int r = 0; r < rows; ++r) {
        const double across = along_a ? raster.a_centre(r) : raster.b_centre(r);
        if (Positive(side) ? across < middle : across > middle) continue;
        highest = std::max(highest, along_a ? raster.top(r, c) : raster.top(c, r));
      }
      if (highest != TopRaster::kEmpty) sum += std::max(0.0, highest - tops.reference);
    }
    height[side] = sum / columns;
  }
  return height;
}

// Per side: kBehindBonus times the share of the side's length that has
// geometry of `nearby` rising kTallAbove within kBehindReach behind it.
std::array<double, kSides> WallsBehind(absl::Span<const NearbyMesh> nearby,
                                       const geometry::Aabb& bounds, const P2& u, const P2& v,
                                       const BoxExtent& e) {
  const double reach = kBehindReach;
  const geometry::Aabb region = bounds.Padded(static_cast<float>(reach));
  std::vector<BoxTriangle> around;
  for (const NearbyMesh& other : nearby) {
    if (other.mesh == nullptr || other.bounds.Empty() ||
        (other.bounds.max.array() < region.min.array()).any() ||
        (other.bounds.min.array() > region.max.array()).any()) {
      continue;
    }
    for (const auto& t : other.mesh->triangles) {
      const BoxTriangle bt = ToBox(*other.mesh, t, u, v);
      const auto [amin, amax] = std::minmax({bt[0].a, bt[1].a, bt[2].a});
      const auto [bmin, bmax] = std::minmax({bt[0].b, bt[1].b, bt[2].b});
      if (amax < e.a0 - reach || amin > e.a1 + reach || bmax < e.b0 - reach ||
          bmin > e.b1 + reach || std::max({bt[0].y, bt[1].y, bt[2].y}) < e.y0 + kTallAbove) {
        continue;
      }
      around.push_back(bt);
    }
  }
  std::array<double, kSides> bonus{};
  if (around.empty()) return bonus;
  const double extent_a = e.a1 - e.a0 + 2 * reach, extent_b = e.b1 - e.b0 + 2 * reach;
  TopRaster ring(e.a0 - reach, e.b0 - reach, e.a1 + reach, e.b1 + reach,
                 ChooseCell(around, extent_a, extent_b));
  for (const BoxTriangle& t : around) ring.Splat(t, std::numeric_limits<double>::infinity());
  for (int side = 0; side < kSides; ++side) {
    const bool along_a = FacesAlongA(side);
    const double edge = Positive(side) ? (along_a ? e.a1 : e.b1) : (along_a ? e.a0 : e.b0);
    const int columns = along_a ? ring.nb() : ring.na();
    const int rows = along_a ? ring.na() : ring.nb();
    int length = 0, walled = 0;
    for (int c = 0; c < columns; ++c) {
      const double along = along_a ? ring.b_centre(c) : ring.a_centre(c);
      if (along < (along_a ? e.b0 : e.a0) || along > (along_a ? e.b1 : e.a1)) continue;
      ++length;
      for (int r = 0; r < rows; ++r) {
        const double across = along_a ? ring.a_centre(r) : ring.b_centre(r);
        if (Positive(side) ? across <= edge : across >= edge) continue;
        if ((along_a ? ring.top(r, c) : ring.top(c, r)) >= e.y0 + kTallAbove) {
          ++walled;
          break;
        }
      }
    }
    if (length > 0) bonus[side] = kBehindBonus * walled / length;
  }
  return bonus;
}

}  // namespace

ObjectFrame FindObjectFrame(const ObjectFrameInput& input) {
  const TriangleMesh& mesh = *input.world_mesh;
  ObjectFrame frame;
  const double angle = ChooseAxisAngle(mesh, input.pose, &frame.axes_from);
  const P2 u = AxisU(angle), v = AxisV(angle);
  const BoxExtent e = ExtentOf(mesh, u, v);

  // Stage 2: how high each side rises, and what stands behind it.
  const std::array<double, kSides> height = SideHeights(TopsOf(mesh, u, v, e), e);
  const std::array<double, kSides> behind = WallsBehind(input.nearby, mesh.Bounds(), u, v, e);

  // Stage 3: the front is the side whose opposite rises most above it.
  std::array<double, kSides> frontness;
  for (int side = 0; side < kSides; ++side) {
    const int back = side ^ 1;
    frontness[side] = (height[back] + behind[back]) - (height[side] + behind[side]);
  }
  const double best = *std::max_element(frontness.begin(), frontness.end());
  std::vector<int> tied;
  for (int side = 0; side < kSides; ++side) {
    if (frontness[side] >= best - kFrontTie) tied.push_back(side);
  }
  frame.front_from = FrontFrom::kGeometry;
  const double length_a = e.a1 - e.a0, length_b = e.b1 - e.b0;  // the +-b sides' length is a's
  if (tied.size() > 1 &&
      std::max(length_a, length_b) >= kShapeAspect * std::min(length_a, length_b)) {
    // A seat faces across its length (a bench); a bed lies along it.
    const bool long_along_a = length_a > length_b;
    const bool front_on_b_sides = (input.category == ObjectCategory::kBed) != long_along_a;
    std::vector<int> shaped;
    for (int side : tied) {
      if (FacesAlongA(side) != front_on_b_sides) shaped.push_back(side);
    }
    if (!shaped.empty() && shaped.size() < tied.size()) {
      tied = shaped;
      frame.front_from = FrontFrom::kShape;
    }
  }
  auto direction = [&](int side) -> P2 {
    const P2 axis = FacesAlongA(side) ? u : v;
    return Positive(side) ? axis : P2(-axis);
  };
  int front = tied.front();
  if (tied.size() > 1) {
    frame.front_from = FrontFrom::kPose;
    const Vec3 z = input.pose.linear().col(2);
    double nearest = -std::numeric_limits<double>::infinity();
    for (int side : tied) {
      const double d = direction(side).dot(P2(z.x(), z.z()));
      if (d > nearest) {
        nearest = d;
        front = side;
      }
    }
  }

  const P2 f = direction(front);
  Eigen::Matrix3f axes;
  axes.col(0) = Vec3(static_cast<float>(f.y()), 0, static_cast<float>(-f.x()));  // Y x Z
  axes.col(1) = Vec3::UnitY();
  axes.col(2) = Vec3(static_cast<float>(f.x()), 0, static_cast<float>(f.y()));
  const P2 centre = 0.5 * (e.a0 + e.a1) * u + 0.5 * (e.b0 + e.b1) * v;
  frame.box_to_world = geometry::Rigid::Identity();
  frame.box_to_world.linear() = axes;
  frame.box_to_world.translation() =
      Vec3(static_cast<float>(centre.x()), static_cast<float>(0.5 * (e.y0 + e.y1)),
           static_cast<float>(centre.y()));
  const bool front_along_a = FacesAlongA(front);
  frame.half_extents = Vec3(static_cast<float>(0.5 * (front_along_a ? length_b : length_a)),
                            static_cast<float>(0.5 * (e.y1 - e.y0)),
                            static_cast<float>(0.5 * (front_along_a ? length_a : length_b)));
  return frame;
}

}  // namespace samp::scene
