#include "core/furniture/seats.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <utility>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "absl/strings/string_view.h"

namespace samp::furniture {
namespace {

using geometry::Vec2;
using geometry::Vec3;
using scene::ObjectCategory;

// ---------------------------------------------------------------------------
// Categorisation

constexpr std::string_view kCc0Prefix = "Blend Swap CC-0#";

struct KnownEntry {
  std::string_view short_id;
  ObjectCategory category;
};

// Every seat, bed and table of Debian's CC0 library (BlendSwap-CC-0.sh3f,
// 175 entries), from looking at each model's side and top views. Where the
// catalog's name would mislead, the line says why.
constexpr KnownEntry kCc0Entries[] = {
    // Chairs: one seat with a back, no armrests.
    {"oakChair", ObjectCategory::kChair},
    {"plasticChair", ObjectCategory::kChair},
    {"sillaBlanca", ObjectCategory::kChair},
    {"chair", ObjectCategory::kChair},
    {"antiqueChair", ObjectCategory::kChair},
    {"chairWithCushion", ObjectCategory::kChair},
    {"chair2", ObjectCategory::kChair},
    {"osakaChair", ObjectCategory::kChair},
    {"designChair", ObjectCategory::kChair},  // a shell chair on one foot
    {"thonet", ObjectCategory::kChair},
    {"deckChair", ObjectCategory::kChair},   // a folding sling deck chair
    {"relaxChair", ObjectCategory::kChair},  // a curved chaise longue (LC4 type)
    // Armchairs: one seat between armrests.
    {"armchair", ObjectCategory::kArmchair},  // an office chair with armrests
    {"armchair2", ObjectCategory::kArmchair},
    {"modernArmchair", ObjectCategory::kArmchair},
    // Stools.
    {"silla2", ObjectCategory::kStool},  // "Stool": a bar stool with a low back
    {"stool", ObjectCategory::kStool},   // a bar stool with a low back
    {"stool2", ObjectCategory::kStool},  // a backless bar stool
    // Named "Folding chair", but a backless folding camp stool 0.47 m high.
    {"foldingChair", ObjectCategory::kStool},
    // Benches.
    {"bench", ObjectCategory::kBench},       // backless, 1.7 m
    {"pianoBench", ObjectCategory::kBench},  // backless, 0.62 m
    // Sofas.
    {"couch", ObjectCategory::kSofa},
    {"sofa2", ObjectCategory::kSofa},
    // L-shaped sofas.
    {"L_shaped_sofa", ObjectCategory::kLShapedSofa},  // a sofa with a chaise
    {"sofa", ObjectCategory::kLShapedSofa},           // "Corner sofa", curved corner
    {"couch2", ObjectCategory::kLShapedSofa},         // "Couch" tagged Corner: with a chaise
    // Beds.
    {"bed1", ObjectCategory::kBed},
    {"bed2", ObjectCategory::kBed},
    {"bedWithTexture", ObjectCategory::kBed},
    {"bed3", ObjectCategory::kBed},
    // A crib, 0.6 x 0.8 m: no adult lies in it.
    {"babyRockingBed", ObjectCategory::kObstacle},
    // A 5.5 cm floor mat: lying on the floor is not a furniture interaction.
    {"tatami", ObjectCategory::kObstacle},
    // Tables and desks (things one sits at).
    {"oakTable", ObjectCategory::kTable},
    {"tableWithTablecloth", ObjectCategory::kTable},
    {"table", ObjectCategory::kTable},
    {"technicalTable1", ObjectCategory::kTable},
    {"technicalTable2", ObjectCategory::kTable},
    {"desk", ObjectCategory::kTable},
    {"lbDesk", ObjectCategory::kTable},
    {"bedsideTable2", ObjectCategory::kTable},
    // Game tables one stands at.
    {"poolTable", ObjectCategory::kObstacle},
    {"table_football", ObjectCategory::kObstacle},
};

// Entries of the CC0 library whose upstream licence is not CC0.
constexpr std::string_view kCcByIds[] = {"winchesterArmchair", "winchesterSofa"};

// Debian's Abseil has its own string_view.
absl::string_view Absl(std::string_view s) { return absl::string_view(s.data(), s.size()); }

bool IsCc0Entry(const CatalogEntry& entry) { return absl::StartsWith(entry.id, Absl(kCc0Prefix)); }

std::vector<std::string> Words(std::string_view text) {
  std::vector<std::string> words;
  for (absl::string_view word :
       absl::StrSplit(Absl(text), absl::ByAnyChar(" ,;-_/()"), absl::SkipEmpty())) {
    words.push_back(absl::AsciiStrToLower(word));
  }
  return words;
}

bool Contains(const std::vector<std::string>& words, std::string_view word) {
  return std::find(words.begin(), words.end(), word) != words.end();
}

// The name rules for entries outside the table: the head noun is the last
// word before "with", "and", "of" or "for" ("Chair with cushion" -> chair,
// "Bedside table" -> table, "Table fan" -> fan).
ObjectCategory CategoriseByName(const CatalogEntry& entry) {
  const std::vector<std::string> words = Words(entry.name);
  std::string head;
  for (const std::string& word : words) {
    if (word == "with" || word == "and" || word == "of" || word == "for") break;
    head = word;
  }
  const std::vector<std::string> tags = Words(entry.tags);
  if (head == "chair" || head == "chairs") return ObjectCategory::kChair;
  if (head == "armchair" || head == "armchairs") return ObjectCategory::kArmchair;
  if (head == "stool" || head == "stools") return ObjectCategory::kStool;
  if (head == "bench" || head == "benches") return ObjectCategory::kBench;
  if (head == "sofa" || head == "couch" || head == "settee") {
    return Contains(words, "corner") || Contains(tags, "corner") || Contains(words, "l")
               ? ObjectCategory::kLShapedSofa
               : ObjectCategory::kSofa;
  }
  if (head == "bed") {
    // Cribs and cots are too small for an adult.
    return Contains(words, "baby") || Contains(words, "crib") ? ObjectCategory::kObstacle
                                                              : ObjectCategory::kBed;
  }
  if (head == "table" || head == "desk") return ObjectCategory::kTable;
  return ObjectCategory::kObstacle;
}

// ---------------------------------------------------------------------------
// Tunables of the goal search. Heights are above the floor (y = 0), lengths
// in metres; docs/furniture.md explains each.

constexpr float kCell = 0.02f;              // column map resolution
constexpr float kMaxFootprint = 10.0f;      // bounds the column map to 500 x 500 cells
constexpr float kHorizontalNormalY = 0.9f;  // |n.y| of a near-horizontal face (26 deg)
constexpr float kClearance = 0.5f;          // free space a seat surface needs above it
constexpr float kSelfTolerance = 0.03f;     // geometry this close above a surface is its own
constexpr float kFlatStep = 0.008f;         // height step between cells of one surface (22 deg)
constexpr float kMinSitHeight = 0.20f;      // seat surfaces
constexpr float kMaxSitHeight = 0.90f;
constexpr float kMinLieHeight = 0.15f;  // mattress tops
constexpr float kMaxLieHeight = 0.90f;
constexpr float kMinSurfaceArea = 0.05f;   // [m^2] the main seat or mattress
constexpr float kMinPatchArea = 0.005f;    // [m^2] smaller bits of it are noise
constexpr float kSeatBand = 0.05f;         // cushions of one seat differ this much
constexpr float kWallRise = 0.07f;         // above the seat: an armrest or a back
constexpr float kBackRise = 0.15f;         // above the seat: a back (a bench's frame is less)
constexpr float kDropDepth = 0.08f;        // below the seat: past its edge
constexpr float kLayerTop = 0.60f;         // higher geometry (canopies) is no wall
constexpr float kMinOpenRun = 0.08f;       // a drop this long is an edge, not a seam
constexpr float kEdgeWidth = 0.08f;        // an edge drops kDropDepth within this,
constexpr float kEdgeLip = 0.03f;          // from within this of the seat height
constexpr float kMaxBackDistance = 0.60f;  // from a seat point to its back
constexpr float kBackProbe = 0.12f;        // the back must span this to each side
constexpr float kBackSlack = 0.10f;        // and lie this much beyond the nearest wall
constexpr float kMaxFrontSkew = 0.707f;    // cos 45 deg: the front edge faces about forward
constexpr float kFrontProbe = 0.10f;       // the front edge is probed this far to each side
constexpr float kMaxForwardReach = 1.60f;  // from a seat point to the front edge
constexpr float kMinSeatDepth = 0.20f;     // back (or rear edge) to front edge
constexpr float kThighLength = 0.45f;      // pelvis to the back of the knee
constexpr float kMinBackOffset = 0.12f;    // pelvis in front of the backrest
constexpr float kMaxBackOffset = 0.20f;
constexpr float kMaxLateralProbe = 0.35f;    // free seat beside a pelvis counts up to this
constexpr float kHipHalfWidth = 0.16f;       // pelvis to an armrest, at least
constexpr float kMinSeatHalfWidth = 0.12f;   // pelvis to the side edge, at least
constexpr float kSeatPitch = 0.50f;          // the least seat width per person (sofas, benches)
constexpr float kMinGoalSeparation = 0.38f;  // between two goals' pelvises (hip breadth)
constexpr float kMaxPieceTurn = 0.866f;      // cos 30 deg: one row of seats bends less
constexpr float kMaxRowGap = 0.30f;          // a straight row may have gaps this long
constexpr float kMaxGapTurn = 0.985f;        // cos 10 deg: across a gap the row is straight
constexpr float kMaxGapOffset = 0.10f;       // and steps forward or back at most this
constexpr int kMinPieceSupport = 4;          // seat cells behind a row of goals
constexpr float kSurfaceRadius = 0.08f;      // the surface height under a goal is a median
// Lying.
constexpr float kLieHalfWidth = 0.18f;     // half the band a lying body needs
constexpr float kLieCoverage = 0.85f;      // of the band that must be surface
constexpr float kBedBumps = 0.25f;         // pillows and duvets on a mattress
constexpr float kSofaBumps = 0.08f;        // on a sofa, higher is an armrest or back
constexpr float kLieLayerTop = 1.20f;      // headboards count up to this above it
constexpr float kPelvisToHeadEnd = 0.90f;  // head_room of a lie goal
constexpr float kMinFootRoom = 0.70f;
constexpr float kLaneWidth = 0.60f;       // a bed this wide per person: double beds have two lanes
constexpr float kHeadboardProbe = 0.30f;  // past a lane's end, looking for its wall
constexpr int kMaxGoalsPerRow = 8;
// Armrests, in the goal's frame (forward, left) from the pelvis.
constexpr float kArmMinOffset = 0.20f;      // an armrest's middle is this far to the side
constexpr float kArmMaxOffset = 0.45f;      // at least and at most
constexpr float kArmInnerProbe = 0.12f;     // a wide armrest's width is measured from here
constexpr float kArmOuterProbe = 0.65f;     // out to here
constexpr float kArmMinRise = 0.12f;        // armrest top above the seat (cushion seams are less)
constexpr float kArmMaxRise = 0.35f;        // (a backrest's top is more)
constexpr float kArmClearance = 0.15f;      // free above an armrest: room for the forearm
constexpr float kArmReach = 0.20f;          // the forearm lies this far ahead of the pelvis
constexpr float kArmCoverage = 0.6f;        // of the forearm's length over the armrest
constexpr float kFeatureTolerance = 0.02f;  // armrest and rung tops are this even
constexpr float kArmSideMismatch = 0.04f;   // the two armrests' heights differ at most this
constexpr int kArmCheckPoints = 5;          // CheckGoal's probes along each armrest
constexpr int kArmCheckSupport = 3;         // of which must meet its top
// Foot rungs, in the goal's frame.
constexpr float kMinRungSeat = 0.55f;        // lower seats: the feet reach the floor
constexpr float kMinRungHeight = 0.15f;      // lower bars are a base, not a footrest
constexpr float kRungBelowSeat = 0.30f;      // a rung at least this far below the seat
constexpr float kRungHang = 0.45f;           // hanging feet are this far below the seat
constexpr float kRungBehindFront = 0.25f;    // the rung lies this far behind the seat's front
constexpr float kRungPastFront = 0.05f;      // or this far ahead of it
constexpr float kRungNear = -0.15f;          // CheckGoal looks for it between these, ahead
constexpr float kRungFar = 0.60f;            // of the pelvis
constexpr float kRungHalfWidth = 0.20f;      // the feet's region to each side of the midline
constexpr float kFootSpread = 0.10f;         // a foot is this far to the side of the midline
constexpr float kFootClearance = 0.08f;      // free above a rung (and ahead of it): the foot
constexpr float kRungStep = 0.015f;          // height step between cells of one bar
constexpr float kMinRungSpan = 0.10f;        // a rung spans this across the feet
constexpr float kRungProbeStep = 0.01f;      // CheckGoal's rays: a 1 cm bar is never missed
constexpr float kRungCheckSpan = 0.06f;      // CheckGoal's span (a thin bar's rays are sparser)
constexpr float kRungDistanceSlack = 0.03f;  // CheckGoal: rung_distance this close
constexpr int kHeadings = 8;                 // of an any-direction goal

// Body volumes of CheckGoal, in the goal frame (forward, up, left), metres
// from the pelvis; each already leaves a small tolerance to the surface and
// the furniture around it.
struct BodyBox {
  std::string_view part;
  float f0, f1, u0, u1, l0, l1;
};
constexpr BodyBox kSitBody[] = {
    {"hips and torso", -0.05f, 0.12f, -0.03f, 0.55f, -0.15f, 0.15f},
    {"thighs", 0.12f, 0.36f, -0.03f, 0.10f, -0.15f, 0.15f},
};
constexpr BodyBox kSitBack = {"back", -0.60f, -0.06f, 0.0f, 0.45f, -0.15f, 0.15f};
constexpr BodyBox kLieBody[] = {
    {"legs to shoulders", -0.85f, 0.35f, -0.02f, 0.15f, -0.17f, 0.17f},
};
constexpr float kMinSurfaceGap = 0.05f;  // pelvis above the surface under it
constexpr float kMaxSurfaceGap = 0.20f;

bool NeedsBack(ObjectCategory category) {
  return category == ObjectCategory::kChair || category == ObjectCategory::kArmchair ||
         category == ObjectCategory::kSofa || category == ObjectCategory::kLShapedSofa;
}

// ---------------------------------------------------------------------------
// The column map: a kCell grid over the mesh's x-z footprint; each column
// lists the height intervals the mesh occupies over that cell.

struct Interval {
  float lo, hi;
  bool horizontal;  // from a near-horizontal face
};

using Polygon = std::array<Vec3, 10>;

// Keeps the part of `poly` with coordinate `axis` (0 = x, 2 = z) on the side
// `sign` of `bound`.
int ClipPolygon(const Polygon& in, int n, int axis, float bound, float sign, Polygon* out) {
  int m = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3& a = in[i];
    const Vec3& b = in[(i + 1) % n];
    const float da = sign * (a[axis] - bound), db = sign * (b[axis] - bound);
    if (da >= 0) (*out)[m++] = a;
    if ((da >= 0) != (db >= 0)) (*out)[m++] = a + (b - a) * (da / (da - db));
  }
  return m;
}

class ColumnMap {
 public:
  explicit ColumnMap(const scene::TriangleMesh& mesh) {
    const geometry::Aabb bounds = mesh.Bounds();
    origin_ = Vec2(bounds.min.x(), bounds.min.z());
    nx_ = std::max(1, static_cast<int>(std::ceil(bounds.Size().x() / kCell)));
    nz_ = std::max(1, static_cast<int>(std::ceil(bounds.Size().z() / kCell)));
    columns_.resize(static_cast<size_t>(nx_) * nz_);
    for (const auto& t : mesh.triangles) {
      Rasterize(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]]);
    }
  }

  int nx() const { return nx_; }
  int nz() const { return nz_; }
  int Index(int i, int k) const { return k * nx_ + i; }
  Vec2 Centre(int i, int k) const { return origin_ + Vec2((i + 0.5f) * kCell, (k + 0.5f) * kCell); }
  Vec2 Centre(int index) const { return Centre(index % nx_, index / nx_); }
  // The cell of `p` (x, z), or -1 outside the grid.
  int CellOf(const Vec2& p) const {
    const int i = static_cast<int>(std::floor((p.x() - origin_.x()) / kCell));
    const int k = static_cast<int>(std::floor((p.y() - origin_.y()) / kCell));
    if (i < 0 || k < 0 || i >= nx_ || k >= nz_) return -1;
    return Index(i, k);
  }

  // The highest geometry at or below `limit` over the cell; 0 (the floor)
  // where there is none.
  float TopBelow(int index, float limit) const {
    float top = 0.0f;
    for (const Interval& iv : columns_[index]) {
      if (iv.lo <= limit) top = std::max(top, std::min(iv.hi, limit));
    }
    return top;
  }

  // The tops of the geometry over the cell in [min_h, max_h] with nothing
  // from `tolerance` up to `clearance` above them (an armrest, a rung),
  // highest first; a top within `tolerance` under a kept one is its own
  // underside and left out.
  std::vector<float> FreeTops(int index, float min_h, float max_h, float tolerance,
                              float clearance) const {
    std::vector<float> tops;
    const std::vector<Interval>& column = columns_[index];
    for (const Interval& candidate : column) {
      const float y = candidate.hi;
      if (y < min_h || y > max_h) continue;
      bool blocked = false;
      for (const Interval& other : column) {
        if (other.hi > y + tolerance && other.lo < y + clearance) {
          blocked = true;
          break;
        }
      }
      if (!blocked) tops.push_back(y);
    }
    std::sort(tops.begin(), tops.end(), std::greater<float>());
    std::vector<float> kept;
    for (float y : tops) {
      if (kept.empty() || kept.back() - y > tolerance) kept.push_back(y);
    }
    return kept;
  }

  // Whether nothing of the mesh is over the cell in (lo, hi).
  bool Free(int index, float lo, float hi) const {
    for (const Interval& iv : columns_[index]) {
      if (iv.hi > lo && iv.lo < hi) return false;
    }
    return true;
  }

  // The highest near-horizontal surface in [min_h, max_h] over the cell
  // with nothing in the kClearance above it; NaN if none.
  float ExposedSurface(int index, float min_h, float max_h) const {
    float best = std::numeric_limits<float>::quiet_NaN();
    const std::vector<Interval>& column = columns_[index];
    for (const Interval& candidate : column) {
      const float y = candidate.hi;
      if (!candidate.horizontal || y < min_h || y > max_h || y <= best) continue;
      bool blocked = false;
      for (const Interval& other : column) {
        if (other.hi > y + kSelfTolerance && other.lo < y + kClearance) {
          blocked = true;
          break;
        }
      }
      if (!blocked) best = y;
    }
    return best;
  }

 private:
  void Rasterize(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 normal = (b - a).cross(c - a);
    const float length = normal.norm();
    const bool horizontal = length > 0 && std::abs(normal.y()) >= kHorizontalNormalY * length;
    const float min_x = std::min({a.x(), b.x(), c.x()}), max_x = std::max({a.x(), b.x(), c.x()});
    const float min_z = std::min({a.z(), b.z(), c.z()}), max_z = std::max({a.z(), b.z(), c.z()});
    const int i0 =
        std::clamp(static_cast<int>(std::floor((min_x - origin_.x()) / kCell)), 0, nx_ - 1);
    const int i1 =
        std::clamp(static_cast<int>(std::floor((max_x - origin_.x()) / kCell)), 0, nx_ - 1);
    const int k0 =
        std::clamp(static_cast<int>(std::floor((min_z - origin_.y()) / kCell)), 0, nz_ - 1);
    const int k1 =
        std::clamp(static_cast<int>(std::floor((max_z - origin_.y()) / kCell)), 0, nz_ - 1);
    if (i0 == i1 && k0 == k1) {
      columns_[Index(i0, k0)].push_back(
          {std::min({a.y(), b.y(), c.y()}), std::max({a.y(), b.y(), c.y()}), horizontal});
      return;
    }
    for (int k = k0; k <= k1; ++k) {
      for (int i = i0; i <= i1; ++i) {
        const float x0 = origin_.x() + i * kCell, z0 = origin_.y() + k * kCell;
        Polygon p = {a, b, c}, q;
        int n = 3;
        n = ClipPolygon(p, n, 0, x0, 1.0f, &q);
        n = ClipPolygon(q, n, 0, x0 + kCell, -1.0f, &p);
        n = ClipPolygon(p, n, 2, z0, 1.0f, &q);
        n = ClipPolygon(q, n, 2, z0 + kCell, -1.0f, &p);
        if (n == 0) continue;
        float lo = p[0].y(), hi = p[0].y();
        for (int v = 1; v < n; ++v) {
          lo = std::min(lo, p[v].y());
          hi = std::max(hi, p[v].y());
        }
        columns_[Index(i, k)].push_back({lo, hi, horizontal});
      }
    }
  }

  Vec2 origin_;
  int nx_ = 0, nz_ = 0;
  std::vector<std::vector<Interval>> columns_;
};

// ---------------------------------------------------------------------------
// The main surface: the largest flat exposed patch in a height range.

struct Surface {
  float height = 0;        // median over its main patch
  float area = 0;          // of the main patch [m^2]
  std::vector<int> cells;  // every cell within kSeatBand of it
};

// The candidate seat or mattress surfaces: flat exposed patches of at least
// kMinSurfaceArea in [min_h, max_h], lowest first. NotFound if none.
absl::StatusOr<std::vector<Surface>> FindSurfaces(const ColumnMap& map, float min_h, float max_h) {
  const int count = map.nx() * map.nz();
  std::vector<float> exposed(count);
  for (int c = 0; c < count; ++c) exposed[c] = map.ExposedSurface(c, min_h, max_h);
  // Patches: 4-connected cells whose heights step by at most kFlatStep.
  std::vector<int> patch(count, -1);
  std::vector<std::vector<int>> patches;
  for (int start = 0; start < count; ++start) {
    if (std::isnan(exposed[start]) || patch[start] >= 0) continue;
    const int id = static_cast<int>(patches.size());
    patches.emplace_back();
    std::vector<int> stack = {start};
    patch[start] = id;
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      patches[id].push_back(c);
      const int i = c % map.nx(), k = c / map.nx();
      const std::array<std::pair<int, int>, 4> next = {
          {{i - 1, k}, {i + 1, k}, {i, k - 1}, {i, k + 1}}};
      for (const auto& [ni, nk] : next) {
        if (ni < 0 || nk < 0 || ni >= map.nx() || nk >= map.nz()) continue;
        const int n = map.Index(ni, nk);
        if (patch[n] >= 0 || std::isnan(exposed[n])) continue;
        if (std::abs(exposed[n] - exposed[c]) > kFlatStep) continue;
        patch[n] = id;
        stack.push_back(n);
      }
    }
  }
  const float cell_area = kCell * kCell;
  std::vector<Surface> surfaces;
  for (const std::vector<int>& main : patches) {
    if (main.size() * cell_area < kMinSurfaceArea) continue;
    std::vector<float> heights;
    for (int c : main) heights.push_back(exposed[c]);
    std::nth_element(heights.begin(), heights.begin() + heights.size() / 2, heights.end());
    const float height = heights[heights.size() / 2];
    // Cushions of one seat form several patches at about one height.
    bool known = false;
    for (Surface& s : surfaces) {
      if (std::abs(s.height - height) > kSeatBand) continue;
      known = true;
      if (main.size() * cell_area > s.area) {
        s.height = height;
        s.area = main.size() * cell_area;
      }
    }
    if (!known) surfaces.push_back({height, main.size() * cell_area, {}});
  }
  if (surfaces.empty()) {
    return absl::NotFoundError(absl::StrFormat(
        "no near-horizontal surface of %.2f m^2 between %.2f and %.2f m with %.1f m free above",
        kMinSurfaceArea, min_h, max_h, kClearance));
  }
  for (Surface& surface : surfaces) {
    for (int c = 0; c < count; ++c) {
      if (patch[c] < 0 || patches[patch[c]].size() * cell_area < kMinPatchArea) continue;
      if (std::abs(exposed[c] - surface.height) <= kSeatBand) surface.cells.push_back(c);
    }
  }
  std::sort(surfaces.begin(), surfaces.end(),
            [](const Surface& a, const Surface& b) { return a.height < b.height; });
  return surfaces;
}

// ---------------------------------------------------------------------------
// Levels relative to a surface: the top of the geometry over each cell, up
// to a layer above the surface, classified as above, at or below it.

enum class Level { kDrop, kSurface, kWall };

class LevelMap {
 public:
  LevelMap(const ColumnMap& map, float height, float layer_top, float bumps)
      : map_(map), height_(height), bumps_(bumps), top_(map.nx() * map.nz()) {
    for (size_t c = 0; c < top_.size(); ++c) {
      top_[c] = map.TopBelow(static_cast<int>(c), height + layer_top);
    }
  }
  float height() const { return height_; }
  const ColumnMap& map() const { return map_; }
  // Outside the grid is floor.
  float Top(const Vec2& p) const {
    const int c = map_.CellOf(p);
    return c < 0 ? 0.0f : top_[c];
  }
  float Top(int cell) const { return top_[cell]; }
  Level At(int cell) const { return Classify(top_[cell]); }
  // Rises enough above the surface to lean against.
  bool Tall(int cell) const { return top_[cell] > height_ + kBackRise; }
  bool Tall(const Vec2& p) const {
    const int c = map_.CellOf(p);
    return c >= 0 && Tall(c);
  }
  Level At(const Vec2& p) const { return Classify(Top(p)); }

 private:
  Level Classify(float top) const {
    if (top > height_ + bumps_) return Level::kWall;
    if (top < height_ - kDropDepth) return Level::kDrop;
    return Level::kSurface;
  }

  const ColumnMap& map_;
  float height_, bumps_;
  std::vector<float> top_;
};

// Walks from `from` along `dir` and reports the first wall, or the first
// drop that lasts `min_drop` (shorter drops are seams between cushions).
struct Probe {
  enum Stop { kWall, kEdge, kNothing } stop = kNothing;
  float distance = 0;  // to the wall or the start of the edge's drop
};
Probe Walk(const LevelMap& levels, const Vec2& from, const Vec2& dir, float reach, float min_drop) {
  constexpr float kStep = kCell / 2;
  float drop_start = -1;
  for (float t = kStep; t <= reach + min_drop; t += kStep) {
    const Level level = levels.At(Vec2(from + t * dir));
    // A crevice before an armrest or a back is no edge.
    if (level == Level::kWall) return {Probe::kWall, t};
    if (level == Level::kDrop) {
      // Only a steep drop is an edge: a surface sloping away (a lounger's
      // back, a deck chair's sling) is not.
      if (drop_start < 0 && levels.Top(Vec2(from + std::max(0.0f, t - kEdgeWidth) * dir)) >=
                                levels.height() - kEdgeLip) {
        drop_start = t;
      }
      if (drop_start >= 0 && t - drop_start >= min_drop - 1e-4f) {
        return {Probe::kEdge, drop_start};
      }
    } else {
      drop_start = -1;
    }
  }
  return {Probe::kNothing, reach};
}

// Median surface top within kSurfaceRadius of `p` over surface-level cells.
float SurfaceHeightAt(const LevelMap& levels, const Vec2& p) {
  std::vector<float> tops;
  const int r = static_cast<int>(std::ceil(kSurfaceRadius / kCell));
  const int centre = levels.map().CellOf(p);
  if (centre < 0) return levels.height();
  const int ci = centre % levels.map().nx(), ck = centre / levels.map().nx();
  for (int k = ck - r; k <= ck + r; ++k) {
    for (int i = ci - r; i <= ci + r; ++i) {
      if (i < 0 || k < 0 || i >= levels.map().nx() || k >= levels.map().nz()) continue;
      const int c = levels.map().Index(i, k);
      if ((levels.map().Centre(c) - p).norm() > kSurfaceRadius) continue;
      if (levels.At(c) == Level::kSurface) tops.push_back(levels.Top(c));
    }
  }
  if (tops.empty()) return levels.height();
  std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
  return tops[tops.size() / 2];
}

Vec2 LeftOf(const Vec2& forward) { return Vec2(forward.y(), -forward.x()); }

// ---------------------------------------------------------------------------
// Sit goals against a back.

// A pelvis position a seat cell proposes, with the seat's lateral extent.
struct SeatPoint {
  Vec2 pelvis;
  Vec2 forward;
  float left = 0, right = 0;  // free seat to each side of the pelvis
  int support = 1;            // seat cells that proposed it
};

// The free seat to the side `dir` of `p`: to an armrest or the side edge.
// False if the pelvis does not fit there.
bool LateralRoom(const LevelMap& levels, const Vec2& p, const Vec2& dir, float* room) {
  const Probe probe = Walk(levels, p, dir, kMaxLateralProbe, kMinOpenRun / 2);
  *room = probe.distance;
  if (probe.stop == Probe::kWall) return probe.distance >= kHipHalfWidth;
  if (probe.stop == Probe::kEdge) return probe.distance >= kMinSeatHalfWidth;
  return true;
}

// The distance from `from` along `dir` to the first tall cell; -1 if none
// within `reach`.
float BackDistance(const LevelMap& levels, const Vec2& from, const Vec2& dir, float reach) {
  for (float t = kCell / 2; t <= reach; t += kCell / 2) {
    if (levels.Tall(Vec2(from + t * dir))) return t;
  }
  return -1;
}

// The unit normal, on the side of `hint`, of the line through the points
// `*_distance` behind (along -hint) `probe` to the left and right of a
// point; `left` is the left direction of `hint`.
Vec2 SquareTo(const Vec2& left, float left_distance, float right_distance, const Vec2& hint,
              float probe = kBackProbe) {
  const Vec2 line = (left * probe - hint * left_distance) - (-left * probe - hint * right_distance);
  Vec2 normal = LeftOf(line.normalized());
  if (normal.dot(hint) < 0) normal = -normal;
  return normal;
}

// Why seat cells proposed no seat point, for the failure message.
struct SeatCellTally {
  int cells = 0, no_back = 0, narrow_back = 0, no_front_edge = 0, skewed_front = 0, shallow = 0,
      off_surface = 0, no_hip_room = 0, proposed = 0;
  std::string Describe() const {
    return absl::StrFormat(
        "of %d seat cells: %d have no back within %.2f m, %d a back narrower than %.2f m, %d no "
        "steep front edge within %.2f m (or an armrest ahead), %d a front edge skewed over 45 "
        "deg, %d less than %.2f m of depth, %d a pelvis off the seat, %d no room for the hips "
        "(%.2f m to an armrest, %.2f m to a side edge); %d proposed a pelvis",
        cells, no_back, kMaxBackDistance, narrow_back, 2 * kBackProbe, no_front_edge,
        kMaxForwardReach, skewed_front, shallow, kMinSeatDepth, off_surface, no_hip_room,
        kHipHalfWidth, kMinSeatHalfWidth, proposed);
  }
};

// Seat points from every seat cell whose nearest wall can be its back.
std::vector<SeatPoint> BackedSeatPoints(const LevelMap& levels, const Surface& surface,
                                        SeatCellTally* tally) {
  const ColumnMap& map = levels.map();
  const int count = map.nx() * map.nz();
  std::vector<char> wall(count);
  for (int c = 0; c < count; ++c) wall[c] = levels.Tall(c);
  const int radius = static_cast<int>(std::ceil(kMaxBackDistance / kCell));
  std::vector<SeatPoint> points;
  for (int c : surface.cells) {
    ++tally->cells;
    const Vec2 centre = map.Centre(c);
    const int ci = c % map.nx(), ck = c / map.nx();
    float best = kMaxBackDistance;
    for (int k = std::max(0, ck - radius); k <= std::min(map.nz() - 1, ck + radius); ++k) {
      for (int i = std::max(0, ci - radius); i <= std::min(map.nx() - 1, ci + radius); ++i) {
        if (wall[map.Index(i, k)]) best = std::min(best, (map.Centre(i, k) - centre).norm());
      }
    }
    if (best >= kMaxBackDistance) {
      ++tally->no_back;
      continue;
    }
    // Facing away from the nearest wall, averaged over the walls at about
    // the same distance so that a curved or slatted back gives its normal.
    Vec2 away = Vec2::Zero();
    for (int k = std::max(0, ck - radius); k <= std::min(map.nz() - 1, ck + radius); ++k) {
      for (int i = std::max(0, ci - radius); i <= std::min(map.nx() - 1, ci + radius); ++i) {
        if (!wall[map.Index(i, k)]) continue;
        const Vec2 v = centre - map.Centre(i, k);
        const float d = v.norm();
        if (d <= best + kCell && d > 0) away += v / d;
      }
    }
    // The back must span kBackProbe to each side of the cell at about the
    // nearest wall's distance (an armrest's front corner does not), and its
    // line through those two points gives the facing.
    const Vec2 rough = away.norm() < 1e-3f ? Vec2(0, 1) : Vec2(away.normalized());
    const Vec2 side = LeftOf(rough);
    const float left_back =
        BackDistance(levels, centre + side * kBackProbe, -rough, best + kBackSlack);
    const float right_back =
        BackDistance(levels, centre - side * kBackProbe, -rough, best + kBackSlack);
    if (away.norm() < 1e-3f || left_back < 0 || right_back < 0) {
      ++tally->narrow_back;
      continue;
    }
    const Vec2 away_from_back = SquareTo(side, left_back, right_back, rough);
    const Probe front = Walk(levels, centre, away_from_back, kMaxForwardReach, kMinOpenRun);
    // The person faces the front edge, where the legs go: backs are often
    // uneven (cushions, throw pillows), front edges rarely. The edge must
    // face about away from the back (an exit through a side edge is no
    // front).
    const Vec2 across = LeftOf(away_from_back);
    const Probe left_front =
        Walk(levels, centre + across * kFrontProbe, away_from_back, kMaxForwardReach, kMinOpenRun);
    const Probe right_front =
        Walk(levels, centre - across * kFrontProbe, away_from_back, kMaxForwardReach, kMinOpenRun);
    if (front.stop != Probe::kEdge || left_front.stop != Probe::kEdge ||
        right_front.stop != Probe::kEdge) {
      ++tally->no_front_edge;
      continue;
    }
    const Vec2 forward =
        SquareTo(across, -left_front.distance, -right_front.distance, away_from_back, kFrontProbe);
    if (forward.dot(away_from_back) < kMaxFrontSkew) {
      ++tally->skewed_front;
      continue;
    }
    const Vec2 back = centre - rough * std::max(0.0f, 0.5f * (left_back + right_back) - kCell / 2);
    const float back_gap = std::max(0.0f, (centre - back).dot(forward));
    const float depth = back_gap + front.distance * forward.dot(away_from_back);
    if (depth < kMinSeatDepth) {
      ++tally->shallow;
      continue;
    }
    const float offset =
        std::min(std::clamp(depth - kThighLength, kMinBackOffset, kMaxBackOffset), depth / 2);
    SeatPoint point;
    point.pelvis = centre - forward * back_gap + forward * offset;
    point.forward = forward;
    if (levels.At(point.pelvis) != Level::kSurface) {
      ++tally->off_surface;
      continue;
    }
    const Vec2 left = LeftOf(forward);
    if (!LateralRoom(levels, point.pelvis, left, &point.left) ||
        !LateralRoom(levels, point.pelvis, -left, &point.right)) {
      ++tally->no_hip_room;
      continue;
    }
    ++tally->proposed;
    points.push_back(point);
  }
  return points;
}

// Merges points that fall in the same cell.
std::vector<SeatPoint> MergeSeatPoints(const std::vector<SeatPoint>& points) {
  std::map<std::pair<int, int>, SeatPoint> merged;
  for (const SeatPoint& p : points) {
    const std::pair<int, int> key(static_cast<int>(std::floor(p.pelvis.x() / kCell)),
                                  static_cast<int>(std::floor(p.pelvis.y() / kCell)));
    auto [it, inserted] = merged.emplace(key, p);
    if (inserted) continue;
    SeatPoint& m = it->second;
    const float w = static_cast<float>(m.support);
    m.pelvis = (m.pelvis * w + p.pelvis) / (w + 1);
    m.forward = (m.forward * w + p.forward);
    m.forward.normalize();
    m.left = (m.left * w + p.left) / (w + 1);
    m.right = (m.right * w + p.right) / (w + 1);
    ++m.support;
  }
  std::vector<SeatPoint> out;
  for (auto& [key, p] : merged) out.push_back(p);
  return out;
}

// How many people fit side by side on `width` of seat; the widths are
// measured on the kCell grid, hence its tolerance.
int SeatsIn(float width) {
  return std::clamp(static_cast<int>(std::floor((width + kCell) / kSeatPitch)), 1, kMaxGoalsPerRow);
}

// Whether two seat points are neighbours in a row: next to each other and
// facing about the same way, or across a short gap along a straight row
// (where an L-shaped sofa's chaise meets its seat, the front edge jumps and
// no cell proposes a point).
bool Linked(const SeatPoint& a, const SeatPoint& b) {
  const Vec2 step = b.pelvis - a.pelvis;
  const float distance = step.norm();
  const float turn = a.forward.dot(b.forward);
  if (distance <= 2.5f * kCell) return turn >= kMaxPieceTurn;
  return distance <= kMaxRowGap && turn >= kMaxGapTurn &&
         std::abs(step.dot(a.forward)) <= kMaxGapOffset;
}

// Goals along one row of seat points (a chair's few, a sofa's line, a
// corner sofa's bend): one per kSeatPitch of seat width, evenly spread.
std::vector<std::pair<Vec2, Vec2>> GoalsAlongRow(const std::vector<SeatPoint>& row) {
  const int n = static_cast<int>(row.size());
  auto dijkstra = [&](int source) {
    std::vector<float> dist(n, std::numeric_limits<float>::infinity());
    using Item = std::pair<float, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    dist[source] = 0;
    queue.push({0.0f, source});
    while (!queue.empty()) {
      const auto [d, a] = queue.top();
      queue.pop();
      if (d > dist[a]) continue;
      for (int b = 0; b < n; ++b) {
        if (b == a || !Linked(row[a], row[b])) continue;
        const float step = (row[a].pelvis - row[b].pelvis).norm();
        if (d + step < dist[b]) {
          dist[b] = d + step;
          queue.push({dist[b], b});
        }
      }
    }
    return dist;
  };
  auto farthest = [&](const std::vector<float>& dist) {
    int best = 0;
    for (int i = 1; i < n; ++i) {
      if (dist[i] > dist[best] ||
          (dist[i] == dist[best] && row[i].pelvis.x() < row[best].pelvis.x()))
        best = i;
    }
    return best;
  };
  const int a = farthest(dijkstra(0));
  const std::vector<float> s = dijkstra(a);
  const int b = farthest(s);
  const float length = s[b];
  // The seat beyond each end: the free room on the side facing away from
  // the row.
  auto near_arc = [&](float target) {
    int best = a;
    for (int i = 0; i < n; ++i) {
      if (std::abs(s[i] - target) < std::abs(s[best] - target)) best = i;
    }
    return best;
  };
  auto room_beyond = [&](int end, const Vec2& outward) {
    return LeftOf(row[end].forward).dot(outward) > 0 ? row[end].left : row[end].right;
  };
  const float probe = std::min(0.1f, length);
  Vec2 out_a = row[a].pelvis - row[near_arc(probe)].pelvis;
  Vec2 out_b = row[b].pelvis - row[near_arc(length - probe)].pelvis;
  if (out_a.norm() < 1e-4f) out_a = -LeftOf(row[a].forward);
  if (out_b.norm() < 1e-4f) out_b = LeftOf(row[b].forward);
  const float before = room_beyond(a, out_a), after = room_beyond(b, out_b);
  const float width = length + before + after;
  const int goals = SeatsIn(width);
  std::vector<std::pair<Vec2, Vec2>> result;
  for (int g = 0; g < goals; ++g) {
    const float target = std::clamp(-before + (g + 0.5f) * width / goals, 0.0f, length);
    Vec2 pelvis = Vec2::Zero(), forward = Vec2::Zero();
    int used = 0;
    for (int i = 0; i < n; ++i) {
      if (std::abs(s[i] - target) > 1.5f * kCell) continue;
      pelvis += row[i].pelvis;
      forward += row[i].forward;
      ++used;
    }
    if (used == 0) {
      const int i = near_arc(target);
      pelvis = row[i].pelvis;
      forward = row[i].forward;
      used = 1;
    }
    result.emplace_back(pelvis / used, forward.normalized());
  }
  return result;
}

// Splits seat points into rows of Linked points.
std::vector<std::vector<SeatPoint>> SplitRows(const std::vector<SeatPoint>& points) {
  const int n = static_cast<int>(points.size());
  std::vector<int> row_of(n, -1);
  std::vector<std::vector<SeatPoint>> rows;
  for (int start = 0; start < n; ++start) {
    if (row_of[start] >= 0) continue;
    const int id = static_cast<int>(rows.size());
    rows.emplace_back();
    std::vector<int> stack = {start};
    row_of[start] = id;
    while (!stack.empty()) {
      const int a = stack.back();
      stack.pop_back();
      rows[id].push_back(points[a]);
      for (int b = 0; b < n; ++b) {
        if (row_of[b] >= 0) continue;
        if (!Linked(points[a], points[b])) continue;
        row_of[b] = id;
        stack.push_back(b);
      }
    }
  }
  return rows;
}

InteractionGoal MakeSitGoal(const LevelMap& levels, const Vec2& pelvis, const Vec2& forward) {
  InteractionGoal goal;
  goal.action = GoalAction::kSit;
  goal.surface_height = SurfaceHeightAt(levels, pelvis);
  goal.position = Vec3(pelvis.x(), goal.surface_height + kPelvisAboveSurface, pelvis.y());
  goal.forward = Vec3(forward.x(), 0, forward.y()).normalized();
  return goal;
}

// Orders candidates by row size (the main row first) and keeps those far
// enough from the ones kept before.
void KeepSeparated(std::vector<InteractionGoal> candidates, std::vector<InteractionGoal>* goals) {
  for (InteractionGoal& goal : candidates) {
    bool clear = true;
    for (const InteractionGoal& kept : *goals) {
      if (kept.action != goal.action) continue;
      const Vec3 d = kept.position - goal.position;
      if (std::hypot(d.x(), d.z()) < kMinGoalSeparation) clear = false;
    }
    if (clear) goals->push_back(std::move(goal));
  }
}

// Sit goals against backs; NotFound when there is none.
absl::StatusOr<std::vector<InteractionGoal>> BackedSitGoals(const LevelMap& levels,
                                                            const Surface& surface,
                                                            bool* found_any_back) {
  SeatCellTally tally;
  const std::vector<SeatPoint> points = MergeSeatPoints(BackedSeatPoints(levels, surface, &tally));
  *found_any_back = tally.no_back < tally.cells;
  if (!*found_any_back) {
    return absl::NotFoundError(absl::StrFormat(
        "seat at %.2f m, but nothing rises %.2f m above it within %.2f m of any seat point "
        "(no back)",
        levels.height(), kBackRise, kMaxBackDistance));
  }
  std::vector<std::vector<SeatPoint>> rows = SplitRows(points);
  auto support = [](const std::vector<SeatPoint>& row) {
    int total = 0;
    for (const SeatPoint& p : row) total += p.support;
    return total;
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const auto& x, const auto& y) { return support(x) > support(y); });
  std::vector<InteractionGoal> goals;
  for (const std::vector<SeatPoint>& row : rows) {
    if (support(row) < kMinPieceSupport) continue;
    std::vector<InteractionGoal> candidates;
    for (const auto& [pelvis, forward] : GoalsAlongRow(row)) {
      InteractionGoal goal = MakeSitGoal(levels, pelvis, forward);
      goal.has_back = true;
      candidates.push_back(goal);
    }
    KeepSeparated(std::move(candidates), &goals);
  }
  if (goals.empty()) {
    return absl::NotFoundError(absl::StrFormat(
        "seat at %.2f m with a back, but no row of seats: %s", levels.height(), tally.Describe()));
  }
  return goals;
}

// ---------------------------------------------------------------------------
// Backless seats.

struct Extent {
  Vec2 centroid, axis, across;  // axis: the long direction, across: perpendicular
  float min_along, max_along, min_across, max_across;
};

Extent SeatExtent(const ColumnMap& map, const Surface& surface) {
  Extent e;
  e.centroid = Vec2::Zero();
  for (int c : surface.cells) e.centroid += map.Centre(c);
  e.centroid /= static_cast<float>(surface.cells.size());
  Eigen::Matrix2f cov = Eigen::Matrix2f::Zero();
  for (int c : surface.cells) {
    const Vec2 d = map.Centre(c) - e.centroid;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2f> solver(cov);
  e.axis = solver.eigenvectors().col(1).normalized();  // largest eigenvalue
  e.across = LeftOf(e.axis);
  // The across direction is the front: +z, or +x when the seat runs along z.
  const bool runs_along_x = std::abs(e.across.y()) >= std::abs(e.across.x());
  if ((runs_along_x ? e.across.y() : e.across.x()) < 0) e.across = -e.across;
  e.min_along = e.min_across = std::numeric_limits<float>::infinity();
  e.max_along = e.max_across = -std::numeric_limits<float>::infinity();
  for (int c : surface.cells) {
    const Vec2 d = map.Centre(c) - e.centroid;
    e.min_along = std::min(e.min_along, d.dot(e.axis) - kCell / 2);
    e.max_along = std::max(e.max_along, d.dot(e.axis) + kCell / 2);
    e.min_across = std::min(e.min_across, d.dot(e.across) - kCell / 2);
    e.max_across = std::max(e.max_across, d.dot(e.across) + kCell / 2);
  }
  return e;
}

absl::StatusOr<std::vector<InteractionGoal>> BacklessSitGoals(const LevelMap& levels,
                                                              const Surface& surface,
                                                              ObjectCategory category) {
  const Extent e = SeatExtent(levels.map(), surface);
  const float width = e.max_along - e.min_along, depth = e.max_across - e.min_across;
  if (depth < 2 * kMinSeatHalfWidth || width < 2 * kMinSeatHalfWidth) {
    return absl::NotFoundError(
        absl::StrFormat("backless seat at %.2f m is %.2f x %.2f m, narrower than %.2f m",
                        levels.height(), width, depth, 2 * kMinSeatHalfWidth));
  }
  const float across = 0.5f * (e.min_across + e.max_across);
  std::vector<InteractionGoal> goals;
  if (category == ObjectCategory::kStool) {
    InteractionGoal goal = MakeSitGoal(
        levels, e.centroid + e.axis * 0.5f * (e.min_along + e.max_along) + e.across * across,
        Vec2(0, 1));
    goal.any_direction = true;
    goals.push_back(goal);
    return goals;
  }
  const int count = SeatsIn(width);
  for (int g = 0; g < count; ++g) {
    const float along = e.min_along + (g + 0.5f) * width / count;
    goals.push_back(MakeSitGoal(levels, e.centroid + e.axis * along + e.across * across, e.across));
  }
  return goals;
}

// ---------------------------------------------------------------------------
// Lie goals: straight lanes of surface, kLieHalfWidth to each side, along x
// or z.

struct Lane {
  int axis = 2;              // 0: along x, 2: along z
  float across = 0;          // the lane's centre on the other axis
  float start = 0, end = 0;  // along the axis
  float length() const { return end - start; }
};

// The longest lane along `axis` at each lateral cell index.
std::vector<Lane> LanesAlong(const LevelMap& levels, int axis) {
  const ColumnMap& map = levels.map();
  const int n_along = axis == 0 ? map.nx() : map.nz();
  const int n_across = axis == 0 ? map.nz() : map.nx();
  auto cell = [&](int along, int across) {
    return axis == 0 ? map.Index(along, across) : map.Index(across, along);
  };
  const int half = static_cast<int>(std::round(kLieHalfWidth / kCell));
  std::vector<Lane> lanes;
  for (int j = half; j < n_across - half; ++j) {
    int best_start = 0, best_length = 0, run = 0;
    for (int i = 0; i < n_along; ++i) {
      int surface = 0;
      bool wall = false;
      for (int jj = j - half; jj <= j + half; ++jj) {
        const Level level = levels.At(cell(i, jj));
        wall = wall || level == Level::kWall;
        surface += level == Level::kSurface;
      }
      const bool ok = !wall && surface >= kLieCoverage * (2 * half + 1);
      run = ok ? run + 1 : 0;
      if (run > best_length) {
        best_length = run;
        best_start = i - run + 1;
      }
    }
    const Vec2 first = map.Centre(axis == 0 ? map.Index(best_start, j) : map.Index(j, best_start));
    Lane lane;
    lane.axis = axis;
    lane.across = axis == 0 ? first.y() : first.x();
    lane.start = (axis == 0 ? first.x() : first.y()) - kCell / 2;
    lane.end = lane.start + best_length * kCell;
    lanes.push_back(lane);
  }
  return lanes;
}

Vec2 LanePoint(const Lane& lane, float along, float across) {
  return lane.axis == 0 ? Vec2(along, across) : Vec2(across, along);
}

// The highest geometry just past one end of the lane, across its band.
float WallPast(const LevelMap& levels, const Lane& lane, float end, float outward) {
  float top = 0;
  for (float t = kCell / 2; t <= kHeadboardProbe; t += kCell / 2) {
    for (float u = -kLieHalfWidth; u <= kLieHalfWidth; u += kCell) {
      top = std::max(top, levels.Top(LanePoint(lane, end + outward * t, lane.across + u)));
    }
  }
  return top;
}

InteractionGoal MakeLieGoal(const LevelMap& levels, const Lane& lane) {
  // The head goes to the end with the higher wall (headboard, armrest);
  // with none higher, toward -axis (the catalog puts bed heads at -z).
  const float wall_start = WallPast(levels, lane, lane.start, -1);
  const float wall_end = WallPast(levels, lane, lane.end, 1);
  const bool head_at_end = wall_end > wall_start + 0.05f;
  const float head = head_at_end ? lane.end : lane.start;
  const float sign = head_at_end ? 1.0f : -1.0f;
  const Vec2 pelvis = LanePoint(lane, head - sign * kPelvisToHeadEnd, lane.across);
  InteractionGoal goal;
  goal.action = GoalAction::kLie;
  goal.surface_height = SurfaceHeightAt(levels, pelvis);
  goal.position = Vec3(pelvis.x(), goal.surface_height + kPelvisAboveSurface, pelvis.y());
  goal.forward = lane.axis == 0 ? Vec3(sign, 0, 0) : Vec3(0, 0, sign);
  goal.head_room = kPelvisToHeadEnd;
  goal.foot_room = lane.length() - kPelvisToHeadEnd;
  return goal;
}

// Lie goals on one axis: lanes long enough for a body; on a bed up to two
// side by side.
std::vector<InteractionGoal> LieGoalsAlong(const LevelMap& levels, int axis, bool bed) {
  const std::vector<Lane> lanes = LanesAlong(levels, axis);
  const float min_length = kPelvisToHeadEnd + kMinFootRoom;
  // The widest block of neighbouring lanes that are all long enough.
  int best_first = -1, best_count = 0;
  for (int i = 0; i < static_cast<int>(lanes.size());) {
    if (lanes[i].length() < min_length) {
      ++i;
      continue;
    }
    int j = i;
    while (j < static_cast<int>(lanes.size()) && lanes[j].length() >= min_length) ++j;
    if (j - i > best_count) {
      best_first = i;
      best_count = j - i;
    }
    i = j;
  }
  std::vector<InteractionGoal> goals;
  if (best_first < 0) return goals;
  const float lo = lanes[best_first].across, hi = lanes[best_first + best_count - 1].across;
  const float width = hi - lo + 2 * kLieHalfWidth;
  const int count = bed ? std::clamp(static_cast<int>(std::floor(width / kLaneWidth)), 1, 2) : 1;
  for (int g = 0; g < count; ++g) {
    const float target = std::clamp(lo - kLieHalfWidth + (g + 0.5f) * width / count, lo, hi);
    const int index = best_first + static_cast<int>(std::round((target - lo) / kCell));
    goals.push_back(
        MakeLieGoal(levels, lanes[std::clamp(index, best_first, best_first + best_count - 1)]));
  }
  return goals;
}

// ---------------------------------------------------------------------------
// Geometry queries of CheckGoal, straight on the mesh.

// Separating-axis test of a triangle (in box coordinates) against the box
// [-half, half].
bool TriangleOverlapsBox(const std::array<Vec3, 3>& v, const Vec3& half) {
  for (int axis = 0; axis < 3; ++axis) {
    const float lo = std::min({v[0][axis], v[1][axis], v[2][axis]});
    const float hi = std::max({v[0][axis], v[1][axis], v[2][axis]});
    if (lo > half[axis] || hi < -half[axis]) return false;
  }
  const std::array<Vec3, 3> edges = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  auto separated = [&](const Vec3& axis) {
    if (axis.squaredNorm() < 1e-12f) return false;
    const float p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
    const float r = half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) +
                    half.z() * std::abs(axis.z());
    return std::min({p0, p1, p2}) > r || std::max({p0, p1, p2}) < -r;
  };
  if (separated(edges[0].cross(edges[1]))) return false;
  for (const Vec3& edge : edges) {
    for (int axis = 0; axis < 3; ++axis) {
      if (separated(Vec3::Unit(axis).cross(edge))) return false;
    }
  }
  return true;
}

// Whether any triangle of `mesh` reaches into `box` placed at the pelvis
// facing `forward`.
bool MeshEntersBox(const scene::TriangleMesh& mesh, const Vec3& pelvis, const Vec3& forward,
                   const BodyBox& box) {
  const Vec3 up = Vec3::UnitY();
  const Vec3 left = up.cross(forward);
  const Vec3 centre = pelvis + forward * 0.5f * (box.f0 + box.f1) + up * 0.5f * (box.u0 + box.u1) +
                      left * 0.5f * (box.l0 + box.l1);
  const Vec3 half(0.5f * (box.f1 - box.f0), 0.5f * (box.u1 - box.u0), 0.5f * (box.l1 - box.l0));
  for (const auto& t : mesh.triangles) {
    std::array<Vec3, 3> local;
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = mesh.vertices[t[i]] - centre;
      local[i] = Vec3(d.dot(forward), d.dot(up), d.dot(left));
    }
    if (TriangleOverlapsBox(local, half)) return true;
  }
  return false;
}

// Where the vertical line through (x, z) meets the triangle abc: false if
// it misses it (or the triangle is vertical).
bool VerticalHit(const Vec3& a, const Vec3& b, const Vec3& c, float x, float z, float* y) {
  if (std::max({a.x(), b.x(), c.x()}) < x || std::min({a.x(), b.x(), c.x()}) > x) return false;
  if (std::max({a.z(), b.z(), c.z()}) < z || std::min({a.z(), b.z(), c.z()}) > z) return false;
  const float det = (b.x() - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (b.z() - a.z());
  if (std::abs(det) < 1e-12f) return false;
  const float u = ((x - a.x()) * (c.z() - a.z()) - (c.x() - a.x()) * (z - a.z())) / det;
  const float v = ((b.x() - a.x()) * (z - a.z()) - (x - a.x()) * (b.z() - a.z())) / det;
  if (u < 0 || v < 0 || u + v > 1) return false;
  *y = a.y() + u * (b.y() - a.y()) + v * (c.y() - a.y());
  return true;
}

// The highest point of the mesh straight below (x, y0, z) at or under y0;
// -infinity if none.
float SurfaceBelow(const scene::TriangleMesh& mesh, float x, float z, float y0) {
  float best = -std::numeric_limits<float>::infinity();
  for (const auto& t : mesh.triangles) {
    float y;
    if (VerticalHit(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], x, z, &y) &&
        y <= y0 && y > best) {
      best = y;
    }
  }
  return best;
}

// The armrests beside a sit goal: the mesh's top, looking down from
// kArmClearance above armrest_height, meets it on both sides.
absl::Status CheckArmrests(const scene::TriangleMesh& mesh, const InteractionGoal& goal,
                           std::string_view described) {
  const Vec3 left = Vec3::UnitY().cross(goal.forward);
  for (const float side : {1.0f, -1.0f}) {
    int met = 0;
    for (int p = 0; p < kArmCheckPoints; ++p) {
      const Vec3 q = goal.position + goal.forward * (kArmReach * (p + 0.5f) / kArmCheckPoints) +
                     left * (side * goal.armrest_half_width);
      const float top = SurfaceBelow(mesh, q.x(), q.z(), goal.armrest_height + kArmClearance);
      if (std::abs(top - goal.armrest_height) <= kFeatureTolerance) ++met;
    }
    if (met < kArmCheckSupport) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "%s: no armrest top at %.2f m with %.2f m free above, %.2f m to its %s (%d of %d "
          "probes)",
          Absl(described), goal.armrest_height, kArmClearance, goal.armrest_half_width,
          side > 0 ? "left" : "right", met, kArmCheckPoints));
    }
  }
  return absl::OkStatus();
}

// A rung under the feet of a person at the goal facing `heading`: on a
// kRungProbeStep grid over the feet's region (kRungNear..kRungFar ahead of the
// pelvis, kRungHalfWidth to each side), the points where the mesh's top,
// looking down from kFootClearance above rung_height, is within
// kFeatureTolerance of it; some 8-connected set of them must span
// kRungCheckSpan across the feet (a leg crossing that height does not) and,
// with `distance_too`, reach rung_distance within kRungDistanceSlack near
// the midline.
absl::Status CheckRung(const scene::TriangleMesh& mesh, const InteractionGoal& goal,
                       const Vec3& heading, bool distance_too, std::string_view described) {
  const float height = goal.rung_height;
  const Vec3 left = Vec3::UnitY().cross(heading);
  const int nf = static_cast<int>(std::round((kRungFar - kRungNear) / kRungProbeStep)) + 1;
  const int nl = static_cast<int>(std::round(2 * kRungHalfWidth / kRungProbeStep)) + 1;
  auto point = [&](int i, int j) {
    return goal.position + heading * (kRungNear + i * kRungProbeStep) +
           left * (-kRungHalfWidth + j * kRungProbeStep);
  };
  // Each triangle near the rung's height is tested against the rays under
  // its own footprint only.
  const float y0 = height + kFootClearance;
  std::vector<float> top(static_cast<size_t>(nf) * nl, -std::numeric_limits<float>::infinity());
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3& b = mesh.vertices[t[1]];
    const Vec3& c = mesh.vertices[t[2]];
    if (std::max({a.y(), b.y(), c.y()}) < height - kFeatureTolerance ||
        std::min({a.y(), b.y(), c.y()}) > y0) {
      continue;
    }
    float f_lo = std::numeric_limits<float>::infinity(), f_hi = -f_lo, l_lo = f_lo, l_hi = -f_lo;
    for (const Vec3* v : {&a, &b, &c}) {
      const Vec3 d = *v - goal.position;
      const float f = d.dot(heading), l = d.dot(left);
      f_lo = std::min(f_lo, f);
      f_hi = std::max(f_hi, f);
      l_lo = std::min(l_lo, l);
      l_hi = std::max(l_hi, l);
    }
    const int i0 = std::max(0, static_cast<int>(std::ceil((f_lo - kRungNear) / kRungProbeStep)));
    const int i1 =
        std::min(nf - 1, static_cast<int>(std::floor((f_hi - kRungNear) / kRungProbeStep)));
    const int j0 =
        std::max(0, static_cast<int>(std::ceil((l_lo + kRungHalfWidth) / kRungProbeStep)));
    const int j1 =
        std::min(nl - 1, static_cast<int>(std::floor((l_hi + kRungHalfWidth) / kRungProbeStep)));
    for (int i = i0; i <= i1; ++i) {
      for (int j = j0; j <= j1; ++j) {
        const Vec3 p = point(i, j);
        float y;
        if (VerticalHit(a, b, c, p.x(), p.z(), &y) && y <= y0) {
          top[i * nl + j] = std::max(top[i * nl + j], y);
        }
      }
    }
  }
  std::vector<char> on(top.size(), 0);
  for (size_t n = 0; n < top.size(); ++n) on[n] = std::abs(top[n] - height) <= kFeatureTolerance;
  std::vector<char> seen(on.size(), 0);
  float widest = 0;
  for (size_t start = 0; start < on.size(); ++start) {
    if (!on[start] || seen[start]) continue;
    int min_j = nl, max_j = -1;
    bool reaches = false;
    std::vector<int> stack = {static_cast<int>(start)};
    seen[start] = 1;
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      const int i = n / nl, j = n % nl;
      min_j = std::min(min_j, j);
      max_j = std::max(max_j, j);
      const float f = kRungNear + i * kRungProbeStep, l = -kRungHalfWidth + j * kRungProbeStep;
      if (std::abs(l) <= kFootSpread + 1e-4f &&
          std::abs(f - goal.rung_distance) <= kRungDistanceSlack + 1e-4f) {
        reaches = true;
      }
      for (int di = -1; di <= 1; ++di) {
        for (int dj = -1; dj <= 1; ++dj) {
          const int ni = i + di, nj = j + dj;
          if (ni < 0 || nj < 0 || ni >= nf || nj >= nl) continue;
          const int m = ni * nl + nj;
          if (!on[m] || seen[m]) continue;
          seen[m] = 1;
          stack.push_back(m);
        }
      }
    }
    const float span = (max_j - min_j) * kRungProbeStep;
    if (span >= kRungCheckSpan - 1e-4f && (reaches || !distance_too)) return absl::OkStatus();
    widest = std::max(widest, span);
  }
  return absl::FailedPreconditionError(absl::StrFormat(
      "%s: no rung top at %.2f m%s under the feet facing (%.2f, %.2f) (the widest spans %.2f "
      "m of %.2f)",
      Absl(described), height,
      distance_too ? absl::StrFormat(" reaching %.2f m ahead", goal.rung_distance) : "",
      heading.x(), heading.z(), widest, kRungCheckSpan));
}

// ---------------------------------------------------------------------------
// Armrests and rungs beside and under a sit goal, found on the column map
// in the goal's frame and confirmed by CheckArmrests and CheckRung.

struct ArmrestSide {
  bool found = false;
  float height = 0;  // its top
  float middle = 0;  // lateral distance from the pelvis
};

// The armrest on the side `side` (+1: left) of a pelvis: along the first
// kArmReach ahead of it, the top of geometry kArmMinRise..kArmMaxRise above
// the seat with kArmClearance free above, its crest kArmMinOffset to
// kArmMaxOffset to the side; its middle is that of the run of cells at
// the crest's height (measured from kArmInnerProbe to kArmOuterProbe, so a
// wide sofa arm's middle lies past its inner edge).
ArmrestSide FindArmrest(const ColumnMap& map, const Vec2& pelvis, const Vec2& forward,
                        float surface, float side) {
  const Vec2 out = LeftOf(forward) * side;
  const int rows = static_cast<int>(std::round(kArmReach / kCell)) + 1;
  const int columns = static_cast<int>(std::round((kArmOuterProbe - kArmInnerProbe) / kCell)) + 1;
  const float none = std::numeric_limits<float>::quiet_NaN();
  std::vector<float> top(static_cast<size_t>(rows) * columns, none);
  std::vector<int> crest(rows, -1);  // per row, the highest column in the window
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < columns; ++c) {
      const float l = kArmInnerProbe + c * kCell;
      const int cell = map.CellOf(pelvis + forward * (r * kCell) + out * l);
      if (cell < 0) continue;
      const std::vector<float> tops = map.FreeTops(
          cell, surface + kArmMinRise, surface + kArmMaxRise, kFeatureTolerance, kArmClearance);
      if (tops.empty()) continue;
      top[r * columns + c] = tops.front();
      if (l < kArmMinOffset - 1e-4f || l > kArmMaxOffset + 1e-4f) continue;
      if (crest[r] < 0 || tops.front() > top[r * columns + crest[r]]) crest[r] = c;
    }
  }
  std::vector<float> crests;
  for (int r = 0; r < rows; ++r) {
    if (crest[r] >= 0) crests.push_back(top[r * columns + crest[r]]);
  }
  ArmrestSide result;
  if (crests.size() < kArmCoverage * rows) return result;
  std::nth_element(crests.begin(), crests.begin() + crests.size() / 2, crests.end());
  result.height = crests[crests.size() / 2];
  std::vector<float> middles;
  auto at_crest = [&](int r, int c) {
    const float t = top[r * columns + c];
    return !std::isnan(t) && std::abs(t - result.height) <= kFeatureTolerance;
  };
  for (int r = 0; r < rows; ++r) {
    if (crest[r] < 0 || !at_crest(r, crest[r])) continue;
    int first = crest[r], last = crest[r];
    while (first > 0 && at_crest(r, first - 1)) --first;
    while (last + 1 < columns && at_crest(r, last + 1)) ++last;
    middles.push_back(kArmInnerProbe + 0.5f * (first + last) * kCell);
  }
  if (middles.size() < kArmCoverage * rows) return result;
  std::nth_element(middles.begin(), middles.begin() + middles.size() / 2, middles.end());
  result.middle = middles[middles.size() / 2];
  result.found = result.middle >= kArmMinOffset - 1e-4f && result.middle <= kArmMaxOffset + 1e-4f;
  return result;
}

struct Rung {
  float height = 0;
  float distance = 0;  // along forward to its front near the midline
};

// The rung under the feet of a person seated at `pelvis` facing `forward`
// on a seat at `surface`: on the cells from kRungBehindFront behind the
// seat's front edge to kRungPastFront past it (within CheckRung's region),
// kRungHalfWidth to each side, the free tops kMinRungHeight..surface -
// kRungBelowSeat with the foot's room above and ahead; 8-connected cells
// whose tops step by at most kRungStep are one bar, which must span
// kMinRungSpan across the feet and lie under them. Of several bars, the
// one nearest kRungHang under the seat. False if none.
bool FindRung(const LevelMap& levels, const Vec2& pelvis, const Vec2& forward, float surface,
              Rung* rung) {
  const ColumnMap& map = levels.map();
  const Probe front = Walk(levels, pelvis, forward, kMaxForwardReach, kMinOpenRun);
  if (front.stop != Probe::kEdge) return false;
  const float f0 = std::max(front.distance - kRungBehindFront, kRungNear);
  const float f1 = std::min(front.distance + kRungPastFront, kRungFar);
  if (f1 <= f0) return false;
  const Vec2 left = LeftOf(forward);
  struct Node {
    int cell;
    float top, f, l;
  };
  std::vector<Node> nodes;
  std::map<int, std::vector<int>> nodes_of;
  Vec2 lo(std::numeric_limits<float>::infinity(), std::numeric_limits<float>::infinity());
  Vec2 hi = -lo;
  for (const float f : {f0, f1}) {
    for (const float l : {-kRungHalfWidth, kRungHalfWidth}) {
      const Vec2 corner = pelvis + forward * f + left * l;
      lo = lo.cwiseMin(corner);
      hi = hi.cwiseMax(corner);
    }
  }
  for (float z = lo.y(); z <= hi.y() + kCell; z += kCell) {
    for (float x = lo.x(); x <= hi.x() + kCell; x += kCell) {
      const int cell = map.CellOf(Vec2(x, z));
      if (cell < 0 || nodes_of.count(cell) > 0) continue;
      const Vec2 d = map.Centre(cell) - pelvis;
      const float f = d.dot(forward), l = d.dot(left);
      if (f < f0 || f > f1 || std::abs(l) > kRungHalfWidth) continue;
      std::vector<int>& here = nodes_of[cell];
      const int ahead = map.CellOf(map.Centre(cell) + forward * kCell);
      for (float t : map.FreeTops(cell, kMinRungHeight, surface - kRungBelowSeat, kFeatureTolerance,
                                  kFootClearance)) {
        if (ahead >= 0 && !map.Free(ahead, t + kFeatureTolerance, t + kFootClearance)) continue;
        here.push_back(static_cast<int>(nodes.size()));
        nodes.push_back({cell, t, f, l});
      }
    }
  }
  std::vector<int> component(nodes.size(), -1);
  bool found = false;
  float best_miss = std::numeric_limits<float>::infinity();
  for (size_t start = 0; start < nodes.size(); ++start) {
    if (component[start] >= 0) continue;
    component[start] = static_cast<int>(start);
    std::vector<int> stack = {static_cast<int>(start)}, members;
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      members.push_back(n);
      const int i = nodes[n].cell % map.nx(), k = nodes[n].cell / map.nx();
      for (int dk = -1; dk <= 1; ++dk) {
        for (int di = -1; di <= 1; ++di) {
          const int ni = i + di, nk = k + dk;
          if (ni < 0 || nk < 0 || ni >= map.nx() || nk >= map.nz()) continue;
          const auto it = nodes_of.find(map.Index(ni, nk));
          if (it == nodes_of.end()) continue;
          for (int m : it->second) {
            if (component[m] >= 0 || std::abs(nodes[m].top - nodes[n].top) > kRungStep) continue;
            component[m] = static_cast<int>(start);
            stack.push_back(m);
          }
        }
      }
    }
    float min_l = std::numeric_limits<float>::infinity(), max_l = -min_l, front_f = -min_l;
    std::vector<float> tops;
    for (int n : members) {
      min_l = std::min(min_l, nodes[n].l);
      max_l = std::max(max_l, nodes[n].l);
      if (std::abs(nodes[n].l) <= kFootSpread) front_f = std::max(front_f, nodes[n].f);
      tops.push_back(nodes[n].top);
    }
    if (max_l - min_l + kCell < kMinRungSpan - 1e-4f || !std::isfinite(front_f)) continue;
    std::nth_element(tops.begin(), tops.begin() + tops.size() / 2, tops.end());
    const float height = tops[tops.size() / 2];
    const float miss = std::abs(height - (surface - kRungHang));
    if (miss < best_miss) {
      best_miss = miss;
      *rung = {height, front_f};
      found = true;
    }
  }
  return found;
}

// Sets a sit goal's armrests and rung where the geometry has them and the
// checks on the mesh agree; leaves them 0 otherwise.
void FindSeatFeatures(const scene::TriangleMesh& mesh, const LevelMap& levels,
                      InteractionGoal* goal) {
  if (goal->action != GoalAction::kSit) return;
  const Vec2 pelvis(goal->position.x(), goal->position.z());
  const Vec2 forward = Vec2(goal->forward.x(), goal->forward.z()).normalized();
  if (!goal->any_direction) {
    const ArmrestSide left = FindArmrest(levels.map(), pelvis, forward, goal->surface_height, 1);
    const ArmrestSide right = FindArmrest(levels.map(), pelvis, forward, goal->surface_height, -1);
    if (left.found && right.found && std::abs(left.height - right.height) <= kArmSideMismatch) {
      goal->armrest_height = 0.5f * (left.height + right.height);
      goal->armrest_half_width = 0.5f * (left.middle + right.middle);
      if (!CheckArmrests(mesh, *goal, "").ok()) {
        goal->armrest_height = 0;
        goal->armrest_half_width = 0;
      }
    }
  }
  if (goal->surface_height < kMinRungSeat) return;
  Rung rung;
  if (!FindRung(levels, pelvis, forward, goal->surface_height, &rung)) return;
  goal->rung_height = rung.height;
  goal->rung_distance = rung.distance;
  const int headings = goal->any_direction ? kHeadings : 1;
  for (int h = 0; h < headings; ++h) {
    const Vec3 heading =
        Eigen::AngleAxisf(static_cast<float>(2 * M_PI * h / kHeadings), Vec3::UnitY()) *
        goal->forward;
    Rung turned;
    const bool same = h == 0 || (FindRung(levels, pelvis, Vec2(heading.x(), heading.z()),
                                          goal->surface_height, &turned) &&
                                 std::abs(turned.height - rung.height) <= kFeatureTolerance);
    if (!same || !CheckRung(mesh, *goal, heading, h == 0, "").ok()) {
      goal->rung_height = 0;
      goal->rung_distance = 0;
      return;
    }
  }
}

std::string Describe(const InteractionGoal& goal) {
  return absl::StrFormat("%s goal at (%.2f, %.2f, %.2f) facing (%.2f, %.2f)",
                         goal.action == GoalAction::kSit ? "sit" : "lie", goal.position.x(),
                         goal.position.y(), goal.position.z(), goal.forward.x(), goal.forward.z());
}

// The goals on one candidate surface, each passing CheckGoal.
absl::StatusOr<std::vector<InteractionGoal>> GoalsOn(const scene::TriangleMesh& mesh,
                                                     const ColumnMap& map, const Surface& surface,
                                                     ObjectCategory category) {
  std::vector<InteractionGoal> goals;
  if (category == ObjectCategory::kBed) {
    const LevelMap levels(map, surface.height, kLieLayerTop, kBedBumps);
    // A bed's lanes run along its longer way.
    std::vector<InteractionGoal> along_x = LieGoalsAlong(levels, 0, true);
    std::vector<InteractionGoal> along_z = LieGoalsAlong(levels, 2, true);
    const float x_room = along_x.empty() ? 0 : along_x[0].foot_room;
    const float z_room = along_z.empty() ? 0 : along_z[0].foot_room;
    goals = z_room >= x_room ? along_z : along_x;
    if (goals.empty()) {
      return absl::NotFoundError(absl::StrFormat(
          "mattress at %.2f m, but no straight lane %.2f m wide and %.2f m long on it",
          surface.height, 2 * kLieHalfWidth, kPelvisToHeadEnd + kMinFootRoom));
    }
  } else {
    const LevelMap levels(map, surface.height, kLayerTop, kWallRise);
    bool found_any_back = false;
    absl::StatusOr<std::vector<InteractionGoal>> sit =
        BackedSitGoals(levels, surface, &found_any_back);
    const bool backless_allowed =
        category == ObjectCategory::kStool || category == ObjectCategory::kBench;
    if (!sit.ok() && backless_allowed && !found_any_back) {
      sit = BacklessSitGoals(levels, surface, category);
    }
    if (!sit.ok()) return sit.status();
    goals = *std::move(sit);
    for (InteractionGoal& goal : goals) FindSeatFeatures(mesh, levels, &goal);
    if (category == ObjectCategory::kSofa || category == ObjectCategory::kLShapedSofa) {
      const LevelMap lie_levels(map, surface.height, kLayerTop, kSofaBumps);
      std::vector<InteractionGoal> along_x = LieGoalsAlong(lie_levels, 0, false);
      std::vector<InteractionGoal> along_z = LieGoalsAlong(lie_levels, 2, false);
      std::vector<InteractionGoal> lie;
      if (category == ObjectCategory::kLShapedSofa) {
        lie = along_x;
        lie.insert(lie.end(), along_z.begin(), along_z.end());
      } else {
        const float x_room = along_x.empty() ? 0 : along_x[0].foot_room;
        const float z_room = along_z.empty() ? 0 : along_z[0].foot_room;
        lie = x_room >= z_room ? along_x : along_z;
      }
      KeepSeparated(std::move(lie), &goals);
    }
  }
  std::vector<InteractionGoal> checked;
  std::string first_failure;
  for (const InteractionGoal& goal : goals) {
    absl::Status status = CheckGoal(mesh, category, goal);
    if (status.ok()) {
      checked.push_back(goal);
    } else if (first_failure.empty()) {
      first_failure = std::string(status.message());
    }
  }
  // A sofa whose only passing goals are lie goals still cannot be sat on.
  const bool sits = std::any_of(checked.begin(), checked.end(), [](const InteractionGoal& g) {
    return g.action == GoalAction::kSit;
  });
  if (checked.empty() || (category != ObjectCategory::kBed && !sits)) {
    return absl::NotFoundError(
        absl::StrFormat("surface at %.2f m: no goal passes CheckGoal (%d found; first: %s)",
                        surface.height, static_cast<int>(goals.size()), first_failure));
  }
  return checked;
}

}  // namespace

// ---------------------------------------------------------------------------

float SeatFrontDistance(const scene::TriangleMesh& mesh, const InteractionGoal& goal,
                        const Vec3& forward) {
  if (goal.action != GoalAction::kSit) return 0.0f;
  constexpr float kStep = 0.02f, kSide = 0.12f, kDrop = 0.08f, kMaxFront = 2.0f;
  const Vec3 ahead = Vec3(forward.x(), 0.0f, forward.z()).normalized();
  const Vec3 left = Vec3::UnitY().cross(ahead);
  const Vec3 from(goal.position.x(), 0.0f, goal.position.z());
  // The triangles whose footprint meets the probes' corridor.
  scene::TriangleMesh corridor;
  corridor.vertices = mesh.vertices;
  for (const auto& t : mesh.triangles) {
    float lo_a = geometry::kInfinity, hi_a = -geometry::kInfinity, lo_s = geometry::kInfinity,
          hi_s = -geometry::kInfinity;
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = mesh.vertices[t[k]] - from;
      lo_a = std::min(lo_a, d.dot(ahead));
      hi_a = std::max(hi_a, d.dot(ahead));
      lo_s = std::min(lo_s, d.dot(left));
      hi_s = std::max(hi_s, d.dot(left));
    }
    if (hi_a >= 0.0f && lo_a <= kMaxFront && hi_s >= -kSide - 1e-3f && lo_s <= kSide + 1e-3f) {
      corridor.triangles.push_back(t);
    }
  }
  const float surface = goal.surface_height;
  for (float d = 0.0f; d <= kMaxFront; d += kStep) {
    bool on_seat = false;
    for (const float side : {-kSide, 0.0f, kSide}) {
      const Vec3 p = from + d * ahead + side * left;
      on_seat = on_seat || SurfaceBelow(corridor, p.x(), p.z(), surface + 0.02f) >= surface - kDrop;
    }
    if (!on_seat) return d;
  }
  return kMaxFront;
}

const FurnitureItem* FurnitureLibrary::Find(std::string_view short_id) const {
  for (const FurnitureItem& item : items) {
    if (item.short_id == short_id) return &item;
  }
  return nullptr;
}

ObjectCategory CategoriseEntry(const CatalogEntry& entry) {
  if (IsCc0Entry(entry)) {
    for (const KnownEntry& known : kCc0Entries) {
      if (known.short_id == entry.short_id) return known.category;
    }
  }
  return CategoriseByName(entry);
}

std::string_view ExclusionReason(const CatalogEntry& entry) {
  if (!IsCc0Entry(entry)) return "";
  for (std::string_view id : kCcByIds) {
    if (id == entry.short_id) return "CC-BY 3.0 upstream, not CC0 (docs data.md)";
  }
  return "";
}

absl::StatusOr<std::vector<InteractionGoal>> FindGoals(const scene::TriangleMesh& mesh,
                                                       ObjectCategory category) {
  if (!scene::IsInteractable(category)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "category: ", Absl(scene::CategoryName(category)), " has no interaction goals"));
  }
  if (absl::Status valid = scene::ValidateMesh(mesh); !valid.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("mesh: ", valid.message()));
  }
  const geometry::Vec3 size = mesh.Bounds().Size();
  if (size.x() > kMaxFootprint || size.z() > kMaxFootprint) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "mesh: footprint %.1f x %.1f m is larger than a piece of furniture (%.0f m at most)",
        size.x(), size.z(), kMaxFootprint));
  }
  const ColumnMap map(mesh);
  const bool bed = category == ObjectCategory::kBed;
  absl::StatusOr<std::vector<Surface>> surfaces =
      bed ? FindSurfaces(map, kMinLieHeight, kMaxLieHeight)
          : FindSurfaces(map, kMinSitHeight, kMaxSitHeight);
  if (!surfaces.ok()) return surfaces.status();
  // A seat is the lowest surface a person fits on (an armchair's broad arms
  // are higher than its seat); a bed's mattress is its largest surface.
  if (bed) {
    std::stable_sort(surfaces->begin(), surfaces->end(),
                     [](const Surface& a, const Surface& b) { return a.area > b.area; });
  }
  absl::Status largest_failure;
  float largest_area = -1;
  for (const Surface& surface : *surfaces) {
    absl::StatusOr<std::vector<InteractionGoal>> goals = GoalsOn(mesh, map, surface, category);
    if (goals.ok()) return goals;
    if (surface.area > largest_area) {
      largest_area = surface.area;
      largest_failure = goals.status();
    }
  }
  return largest_failure;
}

absl::Status CheckGoal(const scene::TriangleMesh& mesh, ObjectCategory category,
                       const InteractionGoal& goal) {
  if (!scene::IsInteractable(category)) {
    return absl::InvalidArgumentError(absl::StrCat(
        "category: ", Absl(scene::CategoryName(category)), " has no interaction goals"));
  }
  if (!goal.position.allFinite() || !goal.forward.allFinite() ||
      !std::isfinite(goal.surface_height)) {
    return absl::InvalidArgumentError("goal: position, forward and surface_height must be finite");
  }
  if (std::abs(goal.forward.y()) > 1e-3f || std::abs(goal.forward.norm() - 1) > 1e-3f) {
    return absl::InvalidArgumentError("goal.forward: must be horizontal and of unit length");
  }
  if (!std::isfinite(goal.armrest_height) || !std::isfinite(goal.armrest_half_width) ||
      !std::isfinite(goal.rung_height) || !std::isfinite(goal.rung_distance)) {
    return absl::InvalidArgumentError(
        "goal: armrest_height, armrest_half_width, rung_height and rung_distance must be finite");
  }
  const bool armrests = goal.armrest_height != 0 || goal.armrest_half_width != 0;
  if (armrests && (goal.armrest_height <= 0 || goal.armrest_half_width <= 0)) {
    return absl::InvalidArgumentError(
        "goal.armrest_height, goal.armrest_half_width: both positive (armrests) or both 0");
  }
  if (goal.rung_height < 0) {
    return absl::InvalidArgumentError("goal.rung_height: negative (0 is no rung)");
  }
  const bool rung = goal.rung_height > 0;
  if (!rung && goal.rung_distance != 0) {
    return absl::InvalidArgumentError("goal.rung_distance: set without a rung_height");
  }
  if (goal.action == GoalAction::kLie && (armrests || rung)) {
    return absl::InvalidArgumentError(
        "goal: armrests and rungs belong to sit goals, this is a lie goal");
  }
  if (goal.any_direction && armrests) {
    return absl::InvalidArgumentError(
        "goal.armrest_height: an any-direction goal has no sides for armrests");
  }
  const Vec3& pelvis = goal.position;
  // A surface under the pelvis: most of a small disc of vertical probes.
  constexpr int kProbes = 7;
  constexpr float kProbeRadius = 0.06f;
  int supported = 0;
  float nearest_gap = std::numeric_limits<float>::infinity();
  for (int p = 0; p < kProbes; ++p) {
    const float angle = static_cast<float>(2 * M_PI * p / (kProbes - 1));
    const float r = p == 0 ? 0.0f : kProbeRadius;
    const float gap = pelvis.y() - SurfaceBelow(mesh, pelvis.x() + r * std::cos(angle),
                                                pelvis.z() + r * std::sin(angle), pelvis.y());
    if (p == 0) nearest_gap = gap;
    if (gap >= kMinSurfaceGap && gap <= kMaxSurfaceGap) ++supported;
  }
  if (supported < kProbes - 2) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "%s: no surface %.2f-%.2f m under the pelvis (%d of %d probes; straight below: %.2f m)",
        Describe(goal), kMinSurfaceGap, kMaxSurfaceGap, supported, kProbes, nearest_gap));
  }
  if (goal.action == GoalAction::kSit) {
    std::vector<Vec3> headings = {goal.forward};
    if (goal.any_direction) {
      for (int h = 1; h < kHeadings; ++h) {
        headings.push_back(
            Eigen::AngleAxisf(static_cast<float>(2 * M_PI * h / kHeadings), Vec3::UnitY()) *
            goal.forward);
      }
    }
    for (const Vec3& heading : headings) {
      for (const BodyBox& box : kSitBody) {
        if (MeshEntersBox(mesh, pelvis, heading, box)) {
          return absl::FailedPreconditionError(absl::StrFormat(
              "%s: the furniture is inside the seated body's %s (facing %.2f, %.2f)",
              Describe(goal), box.part, heading.x(), heading.z()));
        }
      }
    }
    if ((NeedsBack(category) || goal.has_back) && !goal.any_direction &&
        !MeshEntersBox(mesh, pelvis, goal.forward, kSitBack)) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "%s: no back within %.2f m behind the torso", Describe(goal), -kSitBack.f0));
    }
    if (armrests) {
      if (absl::Status status = CheckArmrests(mesh, goal, Describe(goal)); !status.ok()) {
        return status;
      }
    }
    if (rung) {
      for (size_t h = 0; h < headings.size(); ++h) {
        if (absl::Status status = CheckRung(mesh, goal, headings[h], h == 0, Describe(goal));
            !status.ok()) {
          return status;
        }
      }
    }
    return absl::OkStatus();
  }
  for (const BodyBox& box : kLieBody) {
    if (MeshEntersBox(mesh, pelvis, goal.forward, box)) {
      return absl::FailedPreconditionError(absl::StrFormat(
          "%s: the furniture is inside the lying body's %s", Describe(goal), box.part));
    }
  }
  // The surface goes on under the whole body.
  int along = 0, covered = 0;
  for (float t = -goal.foot_room + 0.05f; t <= goal.head_room - 0.05f; t += 0.1f) {
    const Vec3 p = pelvis + goal.forward * t;
    const float top = SurfaceBelow(mesh, p.x(), p.z(), goal.surface_height + 0.3f);
    ++along;
    if (top >= goal.surface_height - kDropDepth) ++covered;
  }
  if (goal.foot_room <= 0 || goal.head_room <= 0 || covered < kLieCoverage * along) {
    return absl::FailedPreconditionError(absl::StrFormat(
        "%s: the surface covers %d of %d points from %.2f m behind to %.2f m ahead of the pelvis",
        Describe(goal), covered, along, goal.foot_room, goal.head_room));
  }
  return absl::OkStatus();
}

const std::vector<std::string_view>& HeldOutIds() {
  // 7 of the CC0 library's 30 seats and beds: about one in five, and one
  // of each small category (2 sofas, 3 armchairs, 3 L-shaped sofas),
  // chosen once (docs/furniture.md); never change it once data exists, or
  // training sets and test sets mix.
  static const auto* const kIds = new std::vector<std::string_view>{
      "thonet",          // chair
      "osakaChair",      // chair
      "modernArmchair",  // armchair
      "silla2",          // stool
      "sofa2",           // sofa
      "couch2",          // L-shaped sofa
      "bed1",            // bed
  };
  return *kIds;
}

absl::StatusOr<FurnitureLibrary> BuildFurnitureLibrary(const Catalog& catalog) {
  FurnitureLibrary library;
  const std::vector<std::string_view>& held_out = HeldOutIds();
  for (const CatalogEntry& entry : catalog.entries()) {
    if (std::string_view why = ExclusionReason(entry); !why.empty()) {
      library.excluded.push_back(absl::StrCat(entry.short_id, ": ", Absl(why)));
      continue;
    }
    absl::StatusOr<scene::TriangleMesh> mesh = catalog.LoadModel(entry);
    if (!mesh.ok()) {
      library.excluded.push_back(
          absl::StrCat(entry.short_id, ": unloadable model: ", mesh.status().message()));
      continue;
    }
    FurnitureItem item;
    item.short_id = entry.short_id;
    item.name = entry.name;
    item.catalog_category = CategoriseEntry(entry);
    item.category = item.catalog_category;
    item.mesh = *std::move(mesh);
    item.bounds = item.mesh.Bounds();
    item.held_out = std::find(held_out.begin(), held_out.end(), entry.short_id) != held_out.end();
    if (scene::IsInteractable(item.catalog_category)) {
      absl::StatusOr<std::vector<InteractionGoal>> goals =
          FindGoals(item.mesh, item.catalog_category);
      if (goals.ok()) {
        item.goals = *std::move(goals);
      } else {
        item.goal_failure = std::string(goals.status().message());
        item.category = ObjectCategory::kObstacle;
      }
    }
    library.items.push_back(std::move(item));
  }
  return library;
}

}  // namespace samp::furniture
