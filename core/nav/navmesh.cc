// Recast build pipeline (one tile) and Detour path queries.
#include "core/nav/navmesh.h"

#include <DetourCommon.h>
#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourNavMeshQuery.h>
#include <DetourStatus.h>
#include <Recast.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <utility>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"

namespace samp::nav {
namespace {

// ---------------------------------------------------------------------------
// Build parameters that are not part of the public options.

// Clearance. A path that stays on the mesh must keep the agent radius from
// every obstacle. Three things could bring it closer, and each is handled:
// (1) Voxelisation: Recast marks every cell column an obstacle triangle
//     overlaps, so the solid cells cover each obstacle's footprint.
// (2) Erosion: rcErodeWalkableArea measures a chamfer (2-3) distance between
//     cell centres, which overestimates diagonal distances, so near a convex
//     corner it keeps cells whose edges lie ~0.94 radius from the solid cell;
//     and the mesh outline runs along cell edges, not centres. ErodeToRadius
//     instead removes every walkable cell whose square lies closer than the
//     radius to the square of any non-walkable cell (exact Euclidean distance
//     between squares). The outline of what remains is then at least the
//     radius from every solid cell.
// (3) Contour simplification may move edges up to its max error inwards; we
//     use 0 (no simplification: the outline follows the cell edges exactly).
// Together these give the guarantee without an extra margin. A margin would
// cost a whole cell (radius / 3) on walls aligned with the grid, enough to
// close a 0.8 m door to the default 0.25 m agent; the tests measure the
// clearance instead.
// Contour simplification tolerance, in cells (Recast compares it with
// distances in cell units, although its header says world units).
constexpr float kContourMaxErrorCells = 0.0f;
// The mesh outline is made of whole cells, so it can bulge up to a cell
// diagonal beyond the ideal radius offset around obstacle corners, and every
// detour grows with the cell size. Capping the automatic cell size (at the
// default agent's radius / 3) keeps paths of wide agents within a few percent
// of the shortest; cells stay larger than a narrow agent's.
constexpr float kMaxAutoCellSize = 0.25f / 3.0f;  // metres
// Regions smaller than this are dropped: only voxel noise is that small; a
// genuine pocket (a fenced-in area) must survive so that a goal inside it is
// reported as unreachable instead of being snapped outside.
constexpr float kMinRegionArea = 0.02f;  // m^2
// Regions smaller than this are merged into a neighbour (fewer polygons).
constexpr float kMergeRegionArea = 0.5f;  // m^2
// Detail mesh: sample the heightfield every few cells; stay within one voxel.
constexpr float kDetailSampleDistCells = 6.0f;
constexpr float kDetailSampleMaxErrorCells = 1.0f;  // in cell heights

constexpr unsigned short kWalkFlag = 1;  // every polygon carries it

// Corridor search: points along each portal at most this far apart.
constexpr float kPortalSampleSpacing = 0.5f;  // metres

// How far outside the input bounds a query point may lie.
constexpr float kBoundsPadHorizontal = 0.5f;  // metres
constexpr float kBoundsPadBelow = 0.5f;       // metres
// Snapping searches boxes growing to this horizontal half-size.
constexpr float kMaxSnapDistance = 2.0f;  // metres
// A goal this close to the navmesh stands on the floor (rather than on or in
// furniture). Waypoint heights sit up to ~2 cm above the floor top.
constexpr float kOnFloorTolerance = 0.05f;  // metres

// Detour's node pool hashes with a mask of nextpow2(nodes / 4) - 1: below 4
// nodes the mask is empty and the pool misbehaves.
constexpr int kMinSearchNodes = 4;
constexpr int kMaxSearchNodes = 65535;  // Detour's limit (16-bit node indices)
constexpr int kMaxBufferLimit = 65535;

// ---------------------------------------------------------------------------
// Owning handles for Recast/Detour objects.

struct RecastDeleter {
  void operator()(rcHeightfield* p) const { rcFreeHeightField(p); }
  void operator()(rcCompactHeightfield* p) const { rcFreeCompactHeightfield(p); }
  void operator()(rcContourSet* p) const { rcFreeContourSet(p); }
  void operator()(rcPolyMesh* p) const { rcFreePolyMesh(p); }
  void operator()(rcPolyMeshDetail* p) const { rcFreePolyMeshDetail(p); }
  void operator()(dtNavMesh* p) const { dtFreeNavMesh(p); }
  void operator()(dtNavMeshQuery* p) const { dtFreeNavMeshQuery(p); }
};
template <typename T>
using RcPtr = std::unique_ptr<T, RecastDeleter>;

// Removes (sets RC_NULL_AREA on) every walkable span whose cell square lies
// closer than `radius_cells` to the square of a cell that has no connected
// walkable span: a walkable span missing a neighbour, or whose neighbour is
// not walkable, borders such a cell. Distances come from a vector distance
// transform (two raster passes propagating the nearest such cell through
// span connections, so stacked floors stay separate); the distance between
// squares whose cells are (dx, dz) apart is |(max(|dx| - 1, 0), max(|dz| - 1, 0))|.
void ErodeToRadius(float radius_cells, rcCompactHeightfield& chf) {
  const int w = chf.width;
  const int h = chf.height;
  constexpr int kNone = std::numeric_limits<int>::min();
  std::vector<int> source_x(chf.spanCount, kNone);
  std::vector<int> source_z(chf.spanCount, kNone);
  std::vector<float> distance2(chf.spanCount, geometry::kInfinity);
  const auto square_distance2 = [](int dx, int dz) {
    const float ex = static_cast<float>(std::max(std::abs(dx) - 1, 0));
    const float ez = static_cast<float>(std::max(std::abs(dz) - 1, 0));
    return ex * ex + ez * ez;
  };
  const auto neighbour = [&](int x, int z, int span, int dir) {
    const rcCompactSpan& s = chf.spans[span];
    if (rcGetCon(s, dir) == RC_NOT_CONNECTED) return -1;
    const int nx = x + rcGetDirOffsetX(dir);
    const int nz = z + rcGetDirOffsetY(dir);
    return static_cast<int>(chf.cells[nx + nz * w].index) + rcGetCon(s, dir);
  };
  for (int z = 0; z < h; ++z) {
    for (int x = 0; x < w; ++x) {
      const rcCompactCell& c = chf.cells[x + z * w];
      for (int i = static_cast<int>(c.index), end = static_cast<int>(c.index + c.count); i < end;
           ++i) {
        if (chf.areas[i] == RC_NULL_AREA) continue;
        for (int dir = 0; dir < 4; ++dir) {
          const int n = neighbour(x, z, i, dir);
          if (n < 0 || chf.areas[n] == RC_NULL_AREA) {
            source_x[i] = x + rcGetDirOffsetX(dir);
            source_z[i] = z + rcGetDirOffsetY(dir);
            distance2[i] = 0.0f;
            break;
          }
        }
      }
    }
  }
  // Offers span n's nearest source to span i at cell (x, z).
  const auto offer = [&](int i, int x, int z, int n) {
    if (n < 0 || source_x[n] == kNone) return;
    const float d2 = square_distance2(source_x[n] - x, source_z[n] - z);
    if (d2 < distance2[i]) {
      distance2[i] = d2;
      source_x[i] = source_x[n];
      source_z[i] = source_z[n];
    }
  };
  // Direction pairs for the diagonal neighbours: (first step, second step).
  // Directions: 0 = -x, 1 = +z, 2 = +x, 3 = -z.
  const auto sweep_row = [&](int z, bool forward, bool upper_half) {
    for (int k = 0; k < w; ++k) {
      const int x = forward ? k : w - 1 - k;
      const rcCompactCell& c = chf.cells[x + z * w];
      for (int i = static_cast<int>(c.index), end = static_cast<int>(c.index + c.count); i < end;
           ++i) {
        if (chf.areas[i] == RC_NULL_AREA) continue;
        const int along = forward ? 0 : 2;      // the cell just visited in this row
        const int across = upper_half ? 3 : 1;  // the row visited before
        offer(i, x, z, neighbour(x, z, i, along));
        const int prev_row = neighbour(x, z, i, across);
        offer(i, x, z, prev_row);
        if (prev_row >= 0) {
          const int pz = z + rcGetDirOffsetY(across);
          offer(i, x, z, neighbour(x, pz, prev_row, 0));
          offer(i, x, z, neighbour(x, pz, prev_row, 2));
        }
      }
    }
  };
  for (int z = 0; z < h; ++z) {  // pass 1: rows upwards, each swept both ways
    sweep_row(z, /*forward=*/true, /*upper_half=*/true);
    sweep_row(z, /*forward=*/false, /*upper_half=*/true);
  }
  for (int z = h - 1; z >= 0; --z) {  // pass 2: rows downwards
    sweep_row(z, /*forward=*/false, /*upper_half=*/false);
    sweep_row(z, /*forward=*/true, /*upper_half=*/false);
  }
  const float threshold2 = radius_cells * radius_cells;
  for (int i = 0; i < chf.spanCount; ++i) {
    if (distance2[i] < threshold2) chf.areas[i] = RC_NULL_AREA;
  }
}

// Recast reports failures through its context's log: keep the errors so
// that the Status can carry them.
class RecastContext : public rcContext {
 public:
  RecastContext() : rcContext(/*state=*/true) { enableTimer(false); }
  const std::string& errors() const { return errors_; }

 protected:
  void doLog(const rcLogCategory category, const char* msg, const int len) override {
    if (category != RC_LOG_ERROR) return;
    if (!errors_.empty()) errors_ += "; ";
    errors_.append(msg, static_cast<size_t>(std::max(len, 0)));
  }

 private:
  std::string errors_;
};

absl::Status StageFailed(const char* stage, const RecastContext& ctx) {
  return absl::InternalError(absl::StrCat("navmesh build: ", stage, " failed",
                                          ctx.errors().empty() ? "" : ": ", ctx.errors()));
}

std::string Format(const Vec3& v) { return absl::StrFormat("(%g, %g, %g)", v.x(), v.y(), v.z()); }

absl::Status CheckRange(const char* field, float value, float lo, float hi) {
  if (!(value >= lo && value <= hi)) {  // also rejects NaN
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: must be in [%g, %g], got %g", field, lo, hi, value));
  }
  return absl::OkStatus();
}

absl::Status CheckRange(const char* field, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    return absl::InvalidArgumentError(
        absl::StrFormat("%s: must be in [%d, %d], got %d", field, lo, hi, value));
  }
  return absl::OkStatus();
}

absl::Status ValidateOptions(const NavBuildOptions& options) {
  if (options.cell_size != 0.0f) {
    SAMP_RETURN_IF_ERROR(CheckRange("options.cell_size", options.cell_size, 0.01f, 0.5f));
  }
  SAMP_RETURN_IF_ERROR(CheckRange("options.cell_height", options.cell_height, 0.01f, 0.1f));
  if (options.max_heightfield_cells == 0) {
    return absl::InvalidArgumentError("options.max_heightfield_cells: must be > 0");
  }
  return absl::OkStatus();
}

absl::Status ValidateLimits(const PathLimits& limits) {
  SAMP_RETURN_IF_ERROR(CheckRange("limits.max_search_nodes", limits.max_search_nodes,
                                  kMinSearchNodes, kMaxSearchNodes));
  SAMP_RETURN_IF_ERROR(
      CheckRange("limits.max_corridor_polys", limits.max_corridor_polys, 1, kMaxBufferLimit));
  SAMP_RETURN_IF_ERROR(
      CheckRange("limits.max_waypoints", limits.max_waypoints, 2, kMaxBufferLimit));
  return absl::OkStatus();
}

absl::Status ValidateMesh(const char* field, const scene::TriangleMesh& mesh) {
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (!geometry::IsFinite(mesh.vertices[i])) {
      return absl::InvalidArgumentError(
          absl::StrCat(field, ".vertices[", i, "]: not finite ", Format(mesh.vertices[i])));
    }
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    for (uint32_t index : mesh.triangles[i]) {
      if (index >= mesh.vertices.size()) {
        return absl::InvalidArgumentError(absl::StrCat(field, ".triangles[", i, "]: index ", index,
                                                       " >= ", mesh.vertices.size(), " vertices"));
      }
    }
  }
  return absl::OkStatus();
}

// Recast wants flat float/int arrays.
struct FlatMesh {
  std::vector<float> vertices;  // x, y, z per vertex
  std::vector<int> triangles;   // 3 indices per triangle
  int vertex_count() const { return static_cast<int>(vertices.size() / 3); }
  int triangle_count() const { return static_cast<int>(triangles.size() / 3); }
};

FlatMesh Flatten(const scene::TriangleMesh& mesh) {
  FlatMesh flat;
  flat.vertices.reserve(mesh.vertices.size() * 3);
  for (const Vec3& v : mesh.vertices) {
    flat.vertices.insert(flat.vertices.end(), {v.x(), v.y(), v.z()});
  }
  flat.triangles.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    for (uint32_t index : t) flat.triangles.push_back(static_cast<int>(index));
  }
  return flat;
}

Vec3 ToVec(const float* p) { return Vec3(p[0], p[1], p[2]); }

float HorizontalDistance(const Vec3& a, const Vec3& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// ---------------------------------------------------------------------------
// Corridor search.
//
// Detour's findPath scores polygons by the distance between the midpoints of
// the edges it crosses. On the large polygons Recast makes of open floor the
// midpoints can lie a metre off the real route, and the search then picks
// the wrong side of an obstacle: paths up to 11% longer than the shortest in
// our furnished-room tests, with or without DT_FINDPATH_ANY_ANGLE. This
// search runs A* over points sampled along every portal instead: both
// endpoints (a shortest path bends only at mesh vertices) and points at most
// kPortalSampleSpacing apart. The graph then holds a near-shortest route; the
// funnel (findStraightPath) over the chosen corridor straightens it.

// The polygon adjacency of the single tile, with the portal samples.
struct PortalGraph {
  dtPolyRef base = 0;             // polygon i has ref base | i
  std::vector<int> first_portal;  // per polygon, into polygon_portals; size polygons + 1
  std::vector<int> polygon_portals;
  std::vector<std::array<int, 2>> portal_polygons;  // the two sides of each portal
  std::vector<int> first_sample;                    // per portal, into samples; size portals + 1
  std::vector<Vec3> samples;
  std::vector<int> sample_portal;
  // Connected component of each polygon: two polygons with the same island
  // are mutually reachable.
  std::vector<int> island;

  // A search state is a sample point entered towards one side of its
  // portal: state = 2 * sample + side; the goal is one extra state.
  int state_count() const { return 2 * static_cast<int>(samples.size()) + 1; }
  int goal_state() const { return state_count() - 1; }
  int EnteredPolygon(int state) const {
    return portal_polygons[sample_portal[state / 2]][state % 2];
  }

  size_t Bytes() const {
    return sizeof(*this) +
           (first_portal.capacity() + polygon_portals.capacity() + first_sample.capacity() +
            sample_portal.capacity() + island.capacity()) *
               sizeof(int) +
           portal_polygons.capacity() * sizeof(std::array<int, 2>) +
           samples.capacity() * sizeof(Vec3);
  }
};

PortalGraph BuildPortalGraph(const dtNavMesh& nav) {
  PortalGraph graph;
  const dtMeshTile* tile = nav.getTile(0);
  const int polygons = tile->header->polyCount;
  graph.base = nav.getPolyRefBase(tile);
  std::vector<std::vector<int>> portals_of(polygons);
  graph.first_sample.push_back(0);
  for (int i = 0; i < polygons; ++i) {
    const dtPoly& poly = tile->polys[i];
    for (unsigned int k = poly.firstLink; k != DT_NULL_LINK; k = tile->links[k].next) {
      const dtLink& link = tile->links[k];
      const int j = static_cast<int>(nav.decodePolyIdPoly(link.ref));
      if (j <= i) continue;  // each shared edge once, from its lower polygon
      const int portal = static_cast<int>(graph.portal_polygons.size());
      graph.portal_polygons.push_back({j, i});  // side 0 enters j, side 1 enters i
      portals_of[i].push_back(portal);
      portals_of[j].push_back(portal);
      const Vec3 a = ToVec(&tile->verts[3 * poly.verts[link.edge]]);
      const Vec3 b = ToVec(&tile->verts[3 * poly.verts[(link.edge + 1) % poly.vertCount]]);
      const int pieces =
          std::max(2, static_cast<int>(std::ceil((b - a).norm() / kPortalSampleSpacing)));
      for (int t = 0; t <= pieces; ++t) {
        graph.samples.push_back(a + (b - a) * (static_cast<float>(t) / pieces));
        graph.sample_portal.push_back(portal);
      }
      graph.first_sample.push_back(static_cast<int>(graph.samples.size()));
    }
  }
  graph.first_portal.push_back(0);
  for (const auto& portals : portals_of) {
    graph.polygon_portals.insert(graph.polygon_portals.end(), portals.begin(), portals.end());
    graph.first_portal.push_back(static_cast<int>(graph.polygon_portals.size()));
  }
  // Islands by flood fill over the portals.
  graph.island.assign(polygons, -1);
  std::vector<int> stack;
  for (int seed = 0, next_island = 0; seed < polygons; ++seed) {
    if (graph.island[seed] >= 0) continue;
    graph.island[seed] = next_island;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int polygon = stack.back();
      stack.pop_back();
      for (const int portal : portals_of[polygon]) {
        for (const int side : graph.portal_polygons[portal]) {
          if (graph.island[side] < 0) {
            graph.island[side] = next_island;
            stack.push_back(side);
          }
        }
      }
    }
    ++next_island;
  }
  return graph;
}

// ---------------------------------------------------------------------------
// Query pool. dtNavMeshQuery keeps its search state inside the object, so
// each FindPath needs one for itself. Creating one allocates the node pool
// (~40 bytes per node) and costs several microseconds, so idle ones are kept.

struct QueryScratch {
  int max_nodes = 0;  // what `query` was initialised with
  RcPtr<dtNavMeshQuery> query;
  std::vector<dtPolyRef> corridor;
  std::vector<float> straight;  // x, y, z per waypoint
  std::vector<unsigned char> straight_flags;
  std::vector<dtPolyRef> straight_refs;
  std::vector<dtPolyRef> reachable;  // Dijkstra results (partial paths)
  std::vector<dtPolyRef> reachable_parents;
  // Corridor search state, indexed by PortalGraph state. `seen` holds the
  // generation that last touched a state, so nothing is cleared per query.
  uint32_t generation = 0;
  std::vector<uint32_t> seen;
  std::vector<uint32_t> closed;
  std::vector<float> cost;
  std::vector<int> parent;
  std::vector<std::pair<float, int>> open;  // min-heap on estimated total
  size_t Bytes() const {
    // Detour's node pool: a dtNode (~28 bytes) per node, a hash bucket per
    // 4 nodes, and the open list (a pointer per node).
    return sizeof(*this) + static_cast<size_t>(max_nodes) * (28 + 8 + 1) +
           (corridor.capacity() + straight_refs.capacity() + reachable.capacity() +
            reachable_parents.capacity()) *
               sizeof(dtPolyRef) +
           straight.capacity() * sizeof(float) + straight_flags.capacity() +
           (seen.capacity() + closed.capacity()) * sizeof(uint32_t) +
           cost.capacity() * sizeof(float) + parent.capacity() * sizeof(int) +
           open.capacity() * sizeof(std::pair<float, int>);
  }
};

class QueryPool {
 public:
  explicit QueryPool(const dtNavMesh* nav)
      : nav_(nav), capacity_(2 * std::max(1u, std::thread::hardware_concurrency())) {}

  absl::StatusOr<std::unique_ptr<QueryScratch>> Borrow(int max_nodes) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      // A query initialised with more nodes would not honour a smaller limit
      // (Detour only ever grows its node pool), so the size must match.
      for (auto it = idle_.rbegin(); it != idle_.rend(); ++it) {
        if ((*it)->max_nodes == max_nodes) {
          std::unique_ptr<QueryScratch> scratch = std::move(*it);
          idle_.erase(std::next(it).base());
          return scratch;
        }
      }
    }
    auto scratch = std::make_unique<QueryScratch>();
    scratch->max_nodes = max_nodes;
    scratch->query.reset(dtAllocNavMeshQuery());
    if (scratch->query == nullptr)
      return absl::ResourceExhaustedError("navmesh query: out of memory");
    if (dtStatusFailed(scratch->query->init(nav_, max_nodes))) {
      return absl::ResourceExhaustedError(
          absl::StrCat("navmesh query: cannot allocate ", max_nodes, " search nodes"));
    }
    return scratch;
  }

  void Return(std::unique_ptr<QueryScratch> scratch) {
    std::lock_guard<std::mutex> lock(mu_);
    // Bounded: beyond the cap the oldest idle query goes (most likely one of
    // a limit nobody uses any more).
    if (idle_.size() >= capacity_) idle_.erase(idle_.begin());
    idle_.push_back(std::move(scratch));
  }

  size_t Bytes() const {
    std::lock_guard<std::mutex> lock(mu_);
    size_t bytes = 0;
    for (const auto& scratch : idle_) bytes += scratch->Bytes();
    return bytes;
  }

 private:
  const dtNavMesh* const nav_;
  const size_t capacity_;
  mutable std::mutex mu_;
  std::vector<std::unique_ptr<QueryScratch>> idle_;  // guarded by mu_
};

// Returns the borrowed scratch to its pool on every exit path.
class QueryLease {
 public:
  QueryLease(QueryPool* pool, std::unique_ptr<QueryScratch> scratch)
      : pool_(pool), scratch_(std::move(scratch)) {}
  ~QueryLease() { pool_->Return(std::move(scratch_)); }
  QueryLease(const QueryLease&) = delete;
  QueryLease& operator=(const QueryLease&) = delete;
  QueryScratch* operator->() const { return scratch_.get(); }
  QueryScratch* get() const { return scratch_.get(); }

 private:
  QueryPool* pool_;
  std::unique_ptr<QueryScratch> scratch_;
};

// A* from `start` on polygon `start_polygon` to `goal` on `goal_polygon`.
// On success fills scratch->corridor with the polygon refs (start first) and
// returns their number; returns 0 when the goal is unreachable or the search
// touched `max_nodes` states first.
int SearchCorridor(const PortalGraph& graph, int start_polygon, const Vec3& start, int goal_polygon,
                   const Vec3& goal, int max_nodes, QueryScratch* s) {
  const int states = graph.state_count();
  if (static_cast<int>(s->seen.size()) != states) {
    s->seen.assign(states, 0);
    s->closed.assign(states, 0);
    s->cost.assign(states, 0.0f);
    s->parent.assign(states, -1);
    s->generation = 0;
  }
  const uint32_t gen = ++s->generation;
  if (gen == 0) {  // wrapped: stale stamps could alias
    std::fill(s->seen.begin(), s->seen.end(), 0);
    std::fill(s->closed.begin(), s->closed.end(), 0);
    s->generation = 1;
  }
  const uint32_t now = s->generation;
  s->open.clear();
  const auto later = [](const std::pair<float, int>& a, const std::pair<float, int>& b) {
    return a.first > b.first;
  };
  int touched = 0;
  const int goal_state = graph.goal_state();
  const auto position = [&](int state) {
    return state == goal_state ? goal : graph.samples[state / 2];
  };
  const auto relax = [&](int state, float cost, int from) {
    if (s->seen[state] != now) {
      if (touched >= max_nodes) return;
      ++touched;
      s->seen[state] = now;
      s->cost[state] = geometry::kInfinity;
    }
    if (s->closed[state] == now || cost >= s->cost[state]) return;
    s->cost[state] = cost;
    s->parent[state] = from;
    s->open.emplace_back(cost + (position(state) - goal).norm(), state);
    std::push_heap(s->open.begin(), s->open.end(), later);
  };
  // Moves from `pos` inside `polygon` (a convex polygon, so every straight
  // move inside it is free) across each of its portals but `entry_portal`.
  const auto expand = [&](int polygon, const Vec3& pos, float cost, int entry_portal, int from) {
    if (polygon == goal_polygon) relax(goal_state, cost + (goal - pos).norm(), from);
    for (int k = graph.first_portal[polygon]; k < graph.first_portal[polygon + 1]; ++k) {
      const int portal = graph.polygon_portals[k];
      if (portal == entry_portal) continue;
      const int side = graph.portal_polygons[portal][0] == polygon ? 1 : 0;
      for (int t = graph.first_sample[portal]; t < graph.first_sample[portal + 1]; ++t) {
        relax(2 * t + side, cost + (graph.samples[t] - pos).norm(), from);
      }
    }
  };

  if (start_polygon == goal_polygon) {
    s->corridor[0] = graph.base | static_cast<dtPolyRef>(start_polygon);
    return 1;
  }
  expand(start_polygon, start, 0.0f, -1, -1);
  while (!s->open.empty()) {
    std::pop_heap(s->open.begin(), s->open.end(), later);
    const int state = s->open.back().second;
    s->open.pop_back();
    if (s->closed[state] == now) continue;  // a stale heap entry
    s->closed[state] = now;
    if (state == goal_state) break;
    expand(graph.EnteredPolygon(state), graph.samples[state / 2], s->cost[state],
           graph.sample_portal[state / 2], state);
  }
  if (s->closed[goal_state] != now) return 0;

  int count = 1;  // the start polygon
  for (int state = s->parent[goal_state]; state != -1; state = s->parent[state]) ++count;
  if (count > static_cast<int>(s->corridor.size())) return 0;  // caller's corridor limit
  int i = count - 1;
  for (int state = s->parent[goal_state]; state != -1; state = s->parent[state]) {
    s->corridor[i--] = graph.base | static_cast<dtPolyRef>(graph.EnteredPolygon(state));
  }
  s->corridor[0] = graph.base | static_cast<dtPolyRef>(start_polygon);
  return count;
}

}  // namespace

// ---------------------------------------------------------------------------

struct NavMesh::Impl {
  RcPtr<dtNavMesh> nav;
  size_t data_bytes = 0;
  int polygon_count = 0;
  geometry::Aabb bounds;  // of the input
  PortalGraph graph;
  std::unique_ptr<QueryPool> pool;
  dtQueryFilter filter;
};

absl::Status ValidateAgent(const AgentParams& agent) {
  SAMP_RETURN_IF_ERROR(CheckRange("agent.radius", agent.radius, 0.05f, 1.0f));
  SAMP_RETURN_IF_ERROR(CheckRange("agent.height", agent.height, 0.5f, 2.5f));
  SAMP_RETURN_IF_ERROR(CheckRange("agent.max_climb", agent.max_climb, 0.0f, 0.5f));
  SAMP_RETURN_IF_ERROR(CheckRange("agent.max_slope_deg", agent.max_slope_deg, 0.0f, 85.0f));
  if (agent.max_climb >= agent.height) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "agent.max_climb: must be < agent.height (%g), got %g", agent.height, agent.max_climb));
  }
  return absl::OkStatus();
}

NavMesh::NavMesh(AgentParams agent, std::unique_ptr<Impl> impl)
    : agent_(agent), impl_(std::move(impl)) {}

NavMesh::~NavMesh() = default;

int NavMesh::polygon_count() const { return impl_->polygon_count; }

size_t NavMesh::MemoryBytes() const {
  return sizeof(*this) + sizeof(Impl) + sizeof(dtNavMesh) + impl_->data_bytes +
         impl_->graph.Bytes() + impl_->pool->Bytes();
}

absl::StatusOr<std::unique_ptr<const NavMesh>> NavMesh::Build(const NavInput& input,
                                                              const AgentParams& agent,
                                                              const NavBuildOptions& options) {
  SAMP_RETURN_IF_ERROR(ValidateAgent(agent));
  SAMP_RETURN_IF_ERROR(ValidateOptions(options));
  SAMP_RETURN_IF_ERROR(ValidateMesh("input.walkable", input.walkable));
  SAMP_RETURN_IF_ERROR(ValidateMesh("input.obstacles", input.obstacles));
  if (input.walkable.triangles.empty()) {
    return absl::InvalidArgumentError("input.walkable: no triangles");
  }
  if (input.bounds.Empty() || !geometry::IsFinite(input.bounds.min) ||
      !geometry::IsFinite(input.bounds.max)) {
    return absl::InvalidArgumentError("input.bounds: empty or not finite");
  }

  const float cs = options.cell_size > 0.0f ? options.cell_size
                                            : std::min(agent.radius / 3.0f, kMaxAutoCellSize);
  const float ch = options.cell_height;
  // Recast stores span heights in the compact heightfield in 8 bits.
  const int walkable_height = static_cast<int>(std::ceil(agent.height / ch));
  if (walkable_height > 255) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "options.cell_height: %g m is too fine for agent.height %g m (at most 255 cells)", ch,
        agent.height));
  }
  const int walkable_climb = static_cast<int>(std::floor(agent.max_climb / ch));
  // Erosion radius in cells; the tolerance keeps radius / (radius / 3) from
  // rounding above 3 (a cell exactly one radius away is kept).
  const float erosion_cells = agent.radius / cs - 1e-3f;
  float bmin[3] = {input.bounds.min.x(), input.bounds.min.y(), input.bounds.min.z()};
  float bmax[3] = {input.bounds.max.x(), input.bounds.max.y(), input.bounds.max.z()};
  // Room above the highest surface, so its spans are not clipped.
  bmax[1] += agent.height;
  // Count in double: a huge scene with a fine cell must not overflow int.
  const double width_d = std::ceil((static_cast<double>(bmax[0]) - bmin[0]) / cs);
  const double depth_d = std::ceil((static_cast<double>(bmax[2]) - bmin[2]) / cs);
  const double columns = std::max(width_d, 1.0) * std::max(depth_d, 1.0);
  if (columns > static_cast<double>(options.max_heightfield_cells)) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "navmesh heightfield: %.0f x %.0f cells of %g m exceed options.max_heightfield_cells (%d)",
        width_d, depth_d, cs, options.max_heightfield_cells));
  }
  int width = 0;
  int depth = 0;
  rcCalcGridSize(bmin, bmax, cs, &width, &depth);
  width = std::max(width, 1);
  depth = std::max(depth, 1);

  RecastContext ctx;

  // Stage 1: heightfield. Walkable triangles first: when spans of a column
  // merge within walkable_climb of each other, Recast keeps the larger area
  // id, so a floor triangle rasterised after a seat would make the seat top
  // walkable. Obstacles rasterised afterwards only ever override.
  RcPtr<rcHeightfield> solid(rcAllocHeightfield());
  if (solid == nullptr) return absl::ResourceExhaustedError("navmesh heightfield: out of memory");
  if (!rcCreateHeightfield(&ctx, *solid, width, depth, bmin, bmax, cs, ch)) {
    return StageFailed("rcCreateHeightfield", ctx);
  }
  {
    const FlatMesh walkable = Flatten(input.walkable);
    std::vector<unsigned char> areas(walkable.triangle_count(), RC_NULL_AREA);
    rcMarkWalkableTriangles(&ctx, agent.max_slope_deg, walkable.vertices.data(),
                            walkable.vertex_count(), walkable.triangles.data(),
                            walkable.triangle_count(), areas.data());
    if (!rcRasterizeTriangles(&ctx, walkable.vertices.data(), walkable.vertex_count(),
                              walkable.triangles.data(), areas.data(), walkable.triangle_count(),
                              *solid, walkable_climb)) {
      return StageFailed("rasterising input.walkable", ctx);
    }
  }
  if (!input.obstacles.triangles.empty()) {
    const FlatMesh obstacles = Flatten(input.obstacles);
    std::vector<unsigned char> areas(obstacles.triangle_count(), RC_NULL_AREA);
    if (!rcRasterizeTriangles(&ctx, obstacles.vertices.data(), obstacles.vertex_count(),
                              obstacles.triangles.data(), areas.data(), obstacles.triangle_count(),
                              *solid, walkable_climb)) {
      return StageFailed("rasterising input.obstacles", ctx);
    }
  }
  rcFilterLowHangingWalkableObstacles(&ctx, walkable_climb, *solid);
  rcFilterLedgeSpans(&ctx, walkable_height, walkable_climb, *solid);
  rcFilterWalkableLowHeightSpans(&ctx, walkable_height, *solid);

  // Stage 2: compact heightfield, eroded by the agent radius.
  RcPtr<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (chf == nullptr) return absl::ResourceExhaustedError("navmesh: out of memory");
  if (!rcBuildCompactHeightfield(&ctx, walkable_height, walkable_climb, *solid, *chf)) {
    return StageFailed("rcBuildCompactHeightfield", ctx);
  }
  solid.reset();
  ErodeToRadius(erosion_cells, *chf);

  // Stage 3: regions (watershed over the distance field).
  if (!rcBuildDistanceField(&ctx, *chf)) return StageFailed("rcBuildDistanceField", ctx);
  const int min_region = std::max(1, static_cast<int>(kMinRegionArea / (cs * cs)));
  const int merge_region = std::max(1, static_cast<int>(kMergeRegionArea / (cs * cs)));
  if (!rcBuildRegions(&ctx, *chf, /*borderSize=*/0, min_region, merge_region)) {
    return StageFailed("rcBuildRegions", ctx);
  }

  // Stage 4: contours and polygons.
  RcPtr<rcContourSet> contours(rcAllocContourSet());
  if (contours == nullptr) return absl::ResourceExhaustedError("navmesh: out of memory");
  // No edge tessellation: the corridor search samples long portals itself.
  if (!rcBuildContours(&ctx, *chf, kContourMaxErrorCells, /*maxEdgeLen=*/0, *contours,
                       /*buildFlags=*/0)) {
    return StageFailed("rcBuildContours", ctx);
  }
  RcPtr<rcPolyMesh> polys(rcAllocPolyMesh());
  if (polys == nullptr) return absl::ResourceExhaustedError("navmesh: out of memory");
  if (!rcBuildPolyMesh(&ctx, *contours, DT_VERTS_PER_POLYGON, *polys)) {
    // The one data-dependent failure: a tile holds at most 65535 vertices.
    return absl::ResourceExhaustedError(absl::StrCat(
        "navmesh build: rcBuildPolyMesh failed (scene too large or too detailed for one tile)",
        ctx.errors().empty() ? "" : ": ", ctx.errors()));
  }
  if (polys->npolys == 0) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "input.walkable: no navigable floor for agent.radius %g m, agent.height %g m "
        "(floor too small, too steep, too low or covered by obstacles)",
        agent.radius, agent.height));
  }
  RcPtr<rcPolyMeshDetail> detail(rcAllocPolyMeshDetail());
  if (detail == nullptr) return absl::ResourceExhaustedError("navmesh: out of memory");
  if (!rcBuildPolyMeshDetail(&ctx, *polys, *chf, kDetailSampleDistCells * cs,
                             kDetailSampleMaxErrorCells * ch, *detail)) {
    return StageFailed("rcBuildPolyMeshDetail", ctx);
  }
  chf.reset();
  contours.reset();

  // Stage 5: Detour tile.
  for (int i = 0; i < polys->npolys; ++i) polys->flags[i] = kWalkFlag;
  dtNavMeshCreateParams params;
  std::memset(&params, 0, sizeof(params));
  params.verts = polys->verts;
  params.vertCount = polys->nverts;
  params.polys = polys->polys;
  params.polyAreas = polys->areas;
  params.polyFlags = polys->flags;
  params.polyCount = polys->npolys;
  params.nvp = polys->nvp;
  params.detailMeshes = detail->meshes;
  params.detailVerts = detail->verts;
  params.detailVertsCount = detail->nverts;
  params.detailTris = detail->tris;
  params.detailTriCount = detail->ntris;
  params.walkableHeight = agent.height;
  params.walkableRadius = agent.radius;
  params.walkableClimb = agent.max_climb;
  rcVcopy(params.bmin, polys->bmin);
  rcVcopy(params.bmax, polys->bmax);
  params.cs = cs;
  params.ch = ch;
  params.buildBvTree = true;
  unsigned char* data = nullptr;
  int data_size = 0;
  if (!dtCreateNavMeshData(&params, &data, &data_size)) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "navmesh build: dtCreateNavMeshData failed (%d vertices, %d polygons: over one tile's "
        "limits)",
        polys->nverts, polys->npolys));
  }
  auto impl = std::make_unique<Impl>();
  impl->nav.reset(dtAllocNavMesh());
  if (impl->nav == nullptr) {
    dtFree(data);
    return absl::ResourceExhaustedError("navmesh: out of memory");
  }
  // With DT_TILE_FREE_DATA the navmesh owns `data` once init succeeds.
  if (dtStatusFailed(impl->nav->init(data, data_size, DT_TILE_FREE_DATA))) {
    dtFree(data);
    return absl::InternalError(
        absl::StrFormat("navmesh build: dtNavMesh::init failed for %d polygons", polys->npolys));
  }
  impl->data_bytes = static_cast<size_t>(data_size);
  impl->polygon_count = polys->npolys;
  impl->bounds = input.bounds;
  impl->graph = BuildPortalGraph(*impl->nav);
  impl->pool = std::make_unique<QueryPool>(impl->nav.get());
  impl->filter.setIncludeFlags(kWalkFlag);
  impl->filter.setExcludeFlags(0);
  return std::unique_ptr<const NavMesh>(new NavMesh(agent, std::move(impl)));
}

namespace {

absl::Status CheckQueryPoint(const char* field, const Vec3& p, const geometry::Aabb& bounds,
                             float agent_height) {
  if (!geometry::IsFinite(p)) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": not finite ", Format(p)));
  }
  const Vec3 lo(bounds.min.x() - kBoundsPadHorizontal, bounds.min.y() - kBoundsPadBelow,
                bounds.min.z() - kBoundsPadHorizontal);
  const Vec3 hi(bounds.max.x() + kBoundsPadHorizontal, bounds.max.y() + agent_height,
                bounds.max.z() + kBoundsPadHorizontal);
  if (!geometry::Aabb{lo, hi}.Contains(p)) {
    return absl::InvalidArgumentError(absl::StrCat(field, ": ", Format(p),
                                                   " lies outside the navigable volume ",
                                                   Format(lo), " .. ", Format(hi)));
  }
  return absl::OkStatus();
}

// The navigable point nearest to `p` within `max_distance` horizontally (and
// an agent height vertically), or ref 0. Boxes grow from the agent radius so
// that the common case (a point on the floor) costs one small BV-tree query.
dtPolyRef SnapToMesh(const dtNavMeshQuery& query, const dtQueryFilter& filter, const Vec3& p,
                     float radius, float vertical, float max_distance, Vec3* snapped) {
  const float centre[3] = {p.x(), p.y(), p.z()};
  for (float h = radius;; h = std::min(2.0f * h, max_distance)) {
    const float extents[3] = {h, vertical, h};
    dtPolyRef ref = 0;
    float nearest[3];
    if (dtStatusSucceed(query.findNearestPoly(centre, extents, &filter, &ref, nearest)) &&
        ref != 0) {
      // The box may have caught a far corner before a nearer point just
      // outside it: look again within the distance found.
      const float d = HorizontalDistance(p, ToVec(nearest));
      if (d > h) {
        const float wider[3] = {d, vertical, d};
        dtPolyRef better = 0;
        float better_point[3];
        if (dtStatusSucceed(query.findNearestPoly(centre, wider, &filter, &better, better_point)) &&
            better != 0) {
          ref = better;
          dtVcopy(nearest, better_point);
        }
      }
      *snapped = ToVec(nearest);
      return ref;
    }
    if (h >= max_distance) return 0;
  }
}

// The navigable point nearest to `p` horizontally, within `max_distance`, on
// a polygon of `island` (see PortalGraph::island), or ref 0.
dtPolyRef SnapWithinIsland(const dtNavMeshQuery& query, const dtQueryFilter& filter,
                           const dtNavMesh& nav, const PortalGraph& graph, int island,
                           const Vec3& p, float radius, float vertical, float max_distance,
                           Vec3* snapped) {
  constexpr int kMaxCandidates = 512;
  dtPolyRef candidates[kMaxCandidates];
  const float centre[3] = {p.x(), p.y(), p.z()};
  for (float h = radius;; h = std::min(2.0f * h, max_distance)) {
    const float extents[3] = {h, vertical, h};
    int count = 0;
    query.queryPolygons(centre, extents, &filter, candidates, &count, kMaxCandidates);
    dtPolyRef best = 0;
    float best_distance = geometry::kInfinity;
    for (int i = 0; i < count; ++i) {
      if (graph.island[nav.decodePolyIdPoly(candidates[i])] != island) continue;
      float closest[3];
      if (dtStatusFailed(query.closestPointOnPoly(candidates[i], centre, closest, nullptr))) {
        continue;
      }
      const float d = HorizontalDistance(p, ToVec(closest));
      if (d < best_distance) {
        best_distance = d;
        best = candidates[i];
        *snapped = ToVec(closest);
      }
    }
    // A polygon found in this box is the nearest only if it lies within the
    // box's half-size; otherwise a nearer one may wait just outside.
    if (best != 0 && (best_distance <= h || h >= max_distance)) return best;
    if (h >= max_distance) return 0;
  }
}

// The floor height under `p` on polygon `ref`, from the detail mesh.
Vec3 OnFloor(const dtNavMeshQuery& query, dtPolyRef ref, const Vec3& p) {
  const float pos[3] = {p.x(), p.y(), p.z()};
  float height = 0.0f;
  if (dtStatusSucceed(query.getPolyHeight(ref, pos, &height))) return Vec3(p.x(), height, p.z());
  // Points exactly on a polygon edge can fall outside it numerically.
  float closest[3];
  if (dtStatusSucceed(query.closestPointOnPoly(ref, pos, closest, nullptr))) {
    return Vec3(p.x(), closest[1], p.z());
  }
  return p;
}

}  // namespace

absl::StatusOr<Path> NavMesh::FindPath(const Vec3& start, const Vec3& goal,
                                       const PathLimits& limits) const {
  SAMP_RETURN_IF_ERROR(ValidateLimits(limits));
  SAMP_RETURN_IF_ERROR(CheckQueryPoint("start", start, impl_->bounds, agent_.height));
  SAMP_RETURN_IF_ERROR(CheckQueryPoint("goal", goal, impl_->bounds, agent_.height));

  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<QueryScratch> borrowed,
                        impl_->pool->Borrow(limits.max_search_nodes));
  QueryLease scratch(impl_->pool.get(), std::move(borrowed));
  const dtNavMeshQuery& query = *scratch->query;
  const dtQueryFilter& filter = impl_->filter;

  Vec3 start_point;
  const dtPolyRef start_ref = SnapToMesh(query, filter, start, agent_.radius, agent_.height,
                                         kMaxSnapDistance, &start_point);
  if (start_ref == 0) {
    return absl::InvalidArgumentError(absl::StrFormat("start: no navigable floor within %g m of %s",
                                                      kMaxSnapDistance, Format(start)));
  }
  bool partial = false;
  Vec3 goal_point;
  dtPolyRef goal_ref =
      SnapToMesh(query, filter, goal, agent_.radius, agent_.height, kMaxSnapDistance, &goal_point);
  const PortalGraph& graph = impl_->graph;
  const int start_island = graph.island[impl_->nav->decodePolyIdPoly(start_ref)];
  const bool goal_on_floor =
      goal_ref != 0 && HorizontalDistance(goal, goal_point) <= kOnFloorTolerance &&
      std::abs(goal.y() - goal_point.y()) <= agent_.max_climb + kOnFloorTolerance;
  if (goal_ref != 0 && !goal_on_floor &&
      graph.island[impl_->nav->decodePolyIdPoly(goal_ref)] != start_island) {
    // The goal is on or in furniture and the floor nearest to it is a pocket
    // the start cannot reach (a strip between a bed and the wall, say): the
    // walk should end beside the furniture on the start's side instead. A
    // goal standing on a pocket's floor keeps its pocket (a partial path).
    Vec3 reachable_point;
    const dtPolyRef reachable_ref =
        SnapWithinIsland(query, filter, *impl_->nav, graph, start_island, goal, agent_.radius,
                         agent_.height, kMaxSnapDistance, &reachable_point);
    if (reachable_ref != 0) {
      goal_ref = reachable_ref;
      goal_point = reachable_point;
    }
  }
  if (goal_ref == 0) {
    // Nothing navigable near the goal: aim at the navigable point nearest to
    // it anywhere (the query box covers the whole input) and say so.
    const Vec3 size = impl_->bounds.Size();
    const float anywhere = std::max(size.x(), size.z()) + 2.0f * kBoundsPadHorizontal;
    goal_ref = SnapToMesh(query, filter, goal, anywhere, size.y() + 2.0f * agent_.height, anywhere,
                          &goal_point);
    if (goal_ref == 0) return absl::InternalError("navmesh: no polygon found in the whole mesh");
    partial = true;
  }

  const float start_pos[3] = {start_point.x(), start_point.y(), start_point.z()};
  float end_pos[3] = {goal_point.x(), goal_point.y(), goal_point.z()};
  scratch->corridor.resize(limits.max_corridor_polys);
  int corridor_size =
      SearchCorridor(impl_->graph, static_cast<int>(impl_->nav->decodePolyIdPoly(start_ref)),
                     start_point, static_cast<int>(impl_->nav->decodePolyIdPoly(goal_ref)),
                     goal_point, limits.max_search_nodes, scratch.get());
  if (corridor_size == 0) {
    // Unreachable, or the search was cut by the node or corridor limit: end
    // at the nearest point to the goal among the polygons that a search with
    // the same node budget reaches (Detour's Dijkstra enumerates them), and
    // take the shortest corridor there.
    partial = true;
    const int max_results = std::min(limits.max_search_nodes, kMaxBufferLimit);
    scratch->reachable.resize(max_results);
    scratch->reachable_parents.resize(max_results);
    int reached = 0;
    const Vec3 size = impl_->bounds.Size();
    const float everywhere = 2.0f * (size.x() + size.z()) + 4.0f * kBoundsPadHorizontal;
    const float goal_pos[3] = {goal_point.x(), goal_point.y(), goal_point.z()};
    dtPolyRef best_ref = 0;
    if (dtStatusSucceed(query.findPolysAroundCircle(
            start_ref, start_pos, everywhere, &filter, scratch->reachable.data(),
            scratch->reachable_parents.data(), /*resultCost=*/nullptr, &reached, max_results))) {
      float best_distance = geometry::kInfinity;
      for (int i = 0; i < reached; ++i) {
        float closest[3];
        if (dtStatusFailed(
                query.closestPointOnPoly(scratch->reachable[i], goal_pos, closest, nullptr))) {
          continue;
        }
        const float d = dtVdist(closest, goal_pos);
        if (d < best_distance) {
          best_distance = d;
          best_ref = scratch->reachable[i];
          dtVcopy(end_pos, closest);
        }
      }
    }
    if (best_ref != 0) {
      corridor_size =
          SearchCorridor(impl_->graph, static_cast<int>(impl_->nav->decodePolyIdPoly(start_ref)),
                         start_point, static_cast<int>(impl_->nav->decodePolyIdPoly(best_ref)),
                         ToVec(end_pos), limits.max_search_nodes, scratch.get());
      if (corridor_size == 0) {
        // Over the corridor or node limit even so: Dijkstra's own tree gives
        // a corridor (its first max_corridor_polys polygons).
        int size_to_best = 0;
        if (dtStatusSucceed(query.getPathFromDijkstraSearch(
                best_ref, scratch->corridor.data(), &size_to_best, limits.max_corridor_polys))) {
          corridor_size = size_to_best;
        }
      }
    }
    if (corridor_size == 0) {  // not even the start polygon's neighbours fit the budget
      scratch->corridor[0] = start_ref;
      corridor_size = 1;
      dtVcopy(end_pos, start_pos);
    }
  }

  const int max_points = limits.max_waypoints;
  scratch->straight.resize(3 * max_points);
  scratch->straight_flags.resize(max_points);
  scratch->straight_refs.resize(max_points);
  int point_count = 0;
  const dtStatus straight_status = query.findStraightPath(
      start_pos, end_pos, scratch->corridor.data(), corridor_size, scratch->straight.data(),
      scratch->straight_flags.data(), scratch->straight_refs.data(), &point_count, max_points);
  if (dtStatusFailed(straight_status) || point_count == 0) {
    return absl::InternalError(
        absl::StrFormat("navmesh: findStraightPath failed (status 0x%x)", straight_status));
  }
  if (dtStatusDetail(straight_status, DT_BUFFER_TOO_SMALL)) partial = true;

  Path path;
  path.waypoints.reserve(std::max(point_count, 2));
  const dtPolyRef last_ref = scratch->corridor[corridor_size - 1];
  for (int i = 0; i < point_count; ++i) {
    // The end point carries no polygon ref; it lies on the corridor's last.
    const dtPolyRef ref = scratch->straight_refs[i] != 0 ? scratch->straight_refs[i] : last_ref;
    path.waypoints.push_back(OnFloor(query, ref, ToVec(&scratch->straight[3 * i])));
  }
  if (path.waypoints.size() == 1) path.waypoints.push_back(path.waypoints.front());
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    path.length += (path.waypoints[i] - path.waypoints[i - 1]).norm();
  }
  path.partial = partial;
  path.goal_distance = HorizontalDistance(goal, path.waypoints.back());
  return path;
}

// ---------------------------------------------------------------------------

NavMeshSet::NavMeshSet(NavInput input, NavBuildOptions options, size_t max_variants)
    : input_(std::move(input)), options_(options), max_variants_(max_variants) {}

absl::StatusOr<std::shared_ptr<const NavMesh>> NavMeshSet::Get(const AgentParams& agent) {
  SAMP_RETURN_IF_ERROR(ValidateAgent(agent));
  const auto cm = [](float metres) { return static_cast<int>(std::lround(metres * 100.0f)); };
  const Key key{cm(agent.radius), cm(agent.height), cm(agent.max_climb),
                static_cast<int>(std::lround(agent.max_slope_deg))};
  std::promise<Result> promise;
  {
    std::unique_lock<std::mutex> lock(mu_);
    auto it = meshes_.find(key);
    if (it != meshes_.end()) {
      std::shared_future<Result> future = it->second;
      lock.unlock();
      return future.get();  // waits while another caller builds it
    }
    if (meshes_.size() >= max_variants_) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "agent: a navmesh for a new agent size (radius %g m, height %g m) would exceed the "
          "limit of %d variants per scene",
          agent.radius, agent.height, max_variants_));
    }
    meshes_.emplace(key, promise.get_future().share());
  }
  // Build without the lock: other sizes stay available meanwhile.
  AgentParams rounded = agent;
  rounded.radius = std::get<0>(key) / 100.0f;
  rounded.height = std::get<1>(key) / 100.0f;
  rounded.max_climb = std::get<2>(key) / 100.0f;
  rounded.max_slope_deg = static_cast<float>(std::get<3>(key));
  Result result = NavMesh::Build(input_, rounded, options_);
  promise.set_value(result);
  if (!result.ok()) {
    // A failed build must not use up a variant slot; callers already
    // waiting on it get the same error.
    std::lock_guard<std::mutex> lock(mu_);
    meshes_.erase(key);
  }
  return result;
}

size_t NavMeshSet::MemoryBytes() const {
  size_t bytes =
      sizeof(*this) +
      (input_.walkable.vertices.capacity() + input_.obstacles.vertices.capacity()) * sizeof(Vec3) +
      (input_.walkable.triangles.capacity() + input_.obstacles.triangles.capacity()) *
          sizeof(std::array<uint32_t, 3>);
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [key, future] : meshes_) {
    // Variants still being built are not counted yet.
    if (future.wait_for(std::chrono::seconds(0)) != std::future_status::ready) continue;
    const Result& result = future.get();
    if (result.ok()) bytes += (*result)->MemoryBytes();
  }
  return bytes;
}

}  // namespace samp::nav
