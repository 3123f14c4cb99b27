// NavMesh::Build: the Recast pipeline over one tile, in named stages:
// heightfield (walkable, then obstacle triangles) and its span filters ->
// compact heightfield eroded by the exact agent radius -> monotone regions ->
// contours -> polygon mesh -> detail mesh -> Detour tile, plus the corridor
// search's portal graph. The queries are in navmesh.cc.
#include <DetourNavMesh.h>
#include <DetourNavMeshBuilder.h>
#include <DetourStatus.h>
#include <Recast.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/nav/navmesh.h"
#include "core/nav/navmesh_internal.h"
#include "core/nav/surface_layers.h"

namespace samp::nav {

using internal::BuildPortalGraph;
using internal::CheckRange;
using internal::Format;
using internal::RcPtr;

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

absl::Status ValidateOptions(const NavBuildOptions& options) {
  if (options.cell_size != 0.0f) {
    SAMP_RETURN_IF_ERROR(CheckRange("options.cell_size", options.cell_size, 0.01f, 0.5f));
  }
  SAMP_RETURN_IF_ERROR(CheckRange("options.cell_height", options.cell_height, 0.01f, 0.1f));
  if (options.max_heightfield_cells == 0) {
    return absl::InvalidArgumentError("options.max_heightfield_cells: must be > 0");
  }
  if (!(options.max_spans > 0) || !(options.max_layer_work > 0) || !(options.max_seconds > 0)) {
    return absl::InvalidArgumentError(
        "options.max_spans, max_layer_work and max_seconds: must be > 0");
  }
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

absl::Status LayeredWorkError(double depth, double work, const NavBuildOptions& options) {
  return absl::ResourceExhaustedError(absl::StrFormat(
      "navmesh heightfield: surfaces stacked up to %.0f deep over one spot make %.0f M units of "
      "layered work (the columns' spans squared), over the limit of %.0f M "
      "(options.max_layer_work); reduce the surfaces stacked above one another (floors, slabs, "
      "shelves) or the area they cover",
      depth, work / 1e6, options.max_layer_work / 1e6));
}

// Spans the heightfield holds room for: its pools of RC_SPANS_PER_POOL
// (16 bytes a span). Linear in the pools, so cheap between chunks.
double AllocatedSpans(const rcHeightfield& solid) {
  double spans = 0;
  for (const rcSpanPool* pool = solid.pools; pool != nullptr; pool = pool->next) {
    spans += RC_SPANS_PER_POOL;
  }
  return spans;
}

// The sum over the columns of their spans squared: what Recast's span
// filters and the compact heightfield's neighbour links cost beyond the
// columns (each span walks its neighbour columns' lists).
double LayeredWork(const rcHeightfield& solid, double* max_depth) {
  double work = 0;
  *max_depth = 0;
  for (int i = 0; i < solid.width * solid.height; ++i) {
    double n = 0;
    for (const rcSpan* span = solid.spans[i]; span != nullptr; span = span->next) ++n;
    work += n * n;
    *max_depth = std::max(*max_depth, n);
  }
  return work;
}

// Rasterises `mesh` into `solid` in chunks (at most 4096 triangles, or
// about 1 M columns of bounding boxes, each), asking `interrupt` between
// chunks, and refusing once the spans pass options.max_spans. Inserting a
// span walks its column's sorted list, so triangles stacked over one spot
// cost the square of their count; the chunks keep a refusal within one
// chunk's work of the bound.
absl::Status RasterizeBounded(RecastContext& ctx, const FlatMesh& mesh, const unsigned char* areas,
                              int walkable_climb, const NavBuildOptions& options, float cs,
                              const char* what,
                              const std::function<absl::Status(const char*)>& interrupt,
                              rcHeightfield& solid) {
  constexpr int kMaxChunkTriangles = 4096;
  constexpr double kMaxChunkCells = 1 << 20;
  const int count = mesh.triangle_count();
  int begin = 0;
  while (begin < count) {
    int end = begin;
    double cells = 0;
    while (end < count && end - begin < kMaxChunkTriangles && cells < kMaxChunkCells) {
      float lo[2] = {1e30f, 1e30f}, hi[2] = {-1e30f, -1e30f};
      for (int k = 0; k < 3; ++k) {
        const float* v = &mesh.vertices[3 * static_cast<size_t>(mesh.triangles[3 * end + k])];
        lo[0] = std::min(lo[0], v[0]), hi[0] = std::max(hi[0], v[0]);
        lo[1] = std::min(lo[1], v[2]), hi[1] = std::max(hi[1], v[2]);
      }
      cells += ((hi[0] - lo[0]) / cs + 1.0) * ((hi[1] - lo[1]) / cs + 1.0);
      ++end;
    }
    if (!rcRasterizeTriangles(&ctx, mesh.vertices.data(), mesh.vertex_count(),
                              mesh.triangles.data() + 3 * static_cast<size_t>(begin), areas + begin,
                              end - begin, solid, walkable_climb)) {
      return StageFailed(what, ctx);
    }
    if (const double spans = AllocatedSpans(solid); spans > options.max_spans) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "navmesh heightfield: more than %.0f M spans (options.max_spans) after %d of %d "
          "triangles of %s; reduce the scene's triangles or the surfaces stacked above one "
          "another",
          options.max_spans / 1e6, end, count, what));
    }
    SAMP_RETURN_IF_ERROR(interrupt(what));
    begin = end;
  }
  return absl::OkStatus();
}

}  // namespace

HeightfieldSize HeightfieldSizeFor(const geometry::Aabb& bounds, const AgentParams& agent,
                                   const NavBuildOptions& options) {
  HeightfieldSize size;
  size.cell_size = options.cell_size > 0.0f ? options.cell_size
                                            : std::min(agent.radius / 3.0f, kMaxAutoCellSize);
  if (bounds.Empty()) return size;
  // Count in double: a huge scene with a fine cell must not overflow int.
  const double cs = size.cell_size;
  size.width =
      std::max(std::ceil((static_cast<double>(bounds.max.x()) - bounds.min.x()) / cs), 1.0);
  size.depth =
      std::max(std::ceil((static_cast<double>(bounds.max.z()) - bounds.min.z()) / cs), 1.0);
  return size;
}

absl::StatusOr<std::unique_ptr<const NavMesh>> NavMesh::Build(
    const NavInput& input, const AgentParams& agent, const NavBuildOptions& options,
    const std::function<bool()>& abandoned) {
  // Asked between the stages, each of which is linear or so in the cells
  // once the layered work is bounded, and between rasterisation's chunks.
  const auto started = std::chrono::steady_clock::now();
  const std::function<absl::Status(const char*)> stop_after = [&](const char* stage) {
    if (abandoned != nullptr && abandoned()) {
      return absl::CancelledError(absl::StrCat("navmesh build abandoned after ", stage));
    }
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (seconds > options.max_seconds) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "navmesh: still building after %.0f s (options.max_seconds), at %s; reduce the "
          "scene's triangles, its extent or the surfaces stacked above one another",
          seconds, stage));
    }
    return absl::OkStatus();
  };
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

  const HeightfieldSize size = HeightfieldSizeFor(input.bounds, agent, options);
  const float cs = size.cell_size;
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
  if (size.columns() > static_cast<double>(options.max_heightfield_cells)) {
    return absl::ResourceExhaustedError(absl::StrFormat(
        "navmesh heightfield: %.0f x %.0f cells of %g m exceed options.max_heightfield_cells (%d)",
        size.width, size.depth, cs, options.max_heightfield_cells));
  }
  // Large surfaces stacked above one another are refused before they are
  // rasterised (which alone costs the square of their count per column);
  // the exact count below catches what the estimate cannot see.
  if (const SurfaceLayers layers = EstimateSurfaceLayers(input, cs);
      layers.layer_work > options.max_layer_work) {
    return LayeredWorkError(layers.max_layers, layers.layer_work, options);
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
    SAMP_RETURN_IF_ERROR(RasterizeBounded(ctx, walkable, areas.data(), walkable_climb, options, cs,
                                          "input.walkable", stop_after, *solid));
  }
  if (!input.obstacles.triangles.empty()) {
    const FlatMesh obstacles = Flatten(input.obstacles);
    std::vector<unsigned char> areas(obstacles.triangle_count(), RC_NULL_AREA);
    SAMP_RETURN_IF_ERROR(RasterizeBounded(ctx, obstacles, areas.data(), walkable_climb, options, cs,
                                          "input.obstacles", stop_after, *solid));
  }
  // Stacked surfaces: the filters below walk each span's neighbour
  // columns, about the square of the spans per column.
  double max_depth = 0;
  if (const double work = LayeredWork(*solid, &max_depth); work > options.max_layer_work) {
    return LayeredWorkError(max_depth, work, options);
  }
  rcFilterLowHangingWalkableObstacles(&ctx, walkable_climb, *solid);
  rcFilterLedgeSpans(&ctx, walkable_height, walkable_climb, *solid);
  rcFilterWalkableLowHeightSpans(&ctx, walkable_height, *solid);

  SAMP_RETURN_IF_ERROR(stop_after("the heightfield"));

  // Stage 2: compact heightfield, eroded by the agent radius.
  RcPtr<rcCompactHeightfield> chf(rcAllocCompactHeightfield());
  if (chf == nullptr) return absl::ResourceExhaustedError("navmesh: out of memory");
  if (!rcBuildCompactHeightfield(&ctx, walkable_height, walkable_climb, *solid, *chf)) {
    return StageFailed("rcBuildCompactHeightfield", ctx);
  }
  solid.reset();
  ErodeToRadius(erosion_cells, *chf);
  SAMP_RETURN_IF_ERROR(stop_after("the erosion"));

  // Stage 3: regions, by monotone partitioning. Watershed regions wrap
  // around obstacles, so a floor dotted with posts became one region with
  // hundreds of holes, whose contour rcBuildPolyMesh triangulates and merges
  // in about cubic time: 500 posts on a 1 m lattice took 146 s, now 0.33 s
  // (bench/scene_bench.cc, BM_NavMesh_LatticeOfPosts; docs/performance.md).
  // Monotone regions have no holes; their polygons are longer and thinner,
  // which the corridor search and the funnel do not mind (paths are as
  // short: tests/core/nav).
  const int min_region = std::max(1, static_cast<int>(kMinRegionArea / (cs * cs)));
  const int merge_region = std::max(1, static_cast<int>(kMergeRegionArea / (cs * cs)));
  if (!rcBuildRegionsMonotone(&ctx, *chf, /*borderSize=*/0, min_region, merge_region)) {
    return StageFailed("rcBuildLayerRegions", ctx);
  }

  SAMP_RETURN_IF_ERROR(stop_after("the regions"));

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

  SAMP_RETURN_IF_ERROR(stop_after("the polygons"));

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
  impl->filter.setIncludeFlags(kWalkFlag);
  impl->filter.setExcludeFlags(0);
  return std::unique_ptr<const NavMesh>(new NavMesh(agent, std::move(impl)));
}

}  // namespace samp::nav
