// The query side of NavMesh: agent validation, the pool of Detour query
// objects, snapping points onto the mesh, FindPath, and NavMeshSet. The
// Recast build is in navmesh_build.cc, the corridor A* in corridor_search.cc.
#include "core/nav/navmesh.h"

#include <DetourCommon.h>
#include <DetourNavMesh.h>
#include <DetourNavMeshQuery.h>
#include <DetourStatus.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <future>
#include <iterator>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "core/base/status_macros.h"
#include "core/nav/navmesh_internal.h"

namespace samp::nav {
namespace internal {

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

// ---------------------------------------------------------------------------
// Query pool. dtNavMeshQuery keeps its search state inside the object, so
// each FindPath needs one for itself. Creating one allocates the node pool
// (~40 bytes per node) and costs several microseconds, so idle ones are kept.

struct QueryScratch {
  int max_nodes = 0;  // what `query` was initialised with
  RcPtr<dtNavMeshQuery> query;
  std::vector<dtPolyRef> corridor;  // sized to limits.max_corridor_polys per FindPath
  std::vector<float> straight;      // x, y, z per waypoint
  std::vector<unsigned char> straight_flags;
  std::vector<dtPolyRef> straight_refs;
  std::vector<dtPolyRef> reachable;  // Dijkstra results (partial paths)
  std::vector<dtPolyRef> reachable_parents;
  CorridorScratch search;
  size_t Bytes() const {
    // Detour's node pool: a dtNode (~28 bytes) per node, a hash bucket per
    // 4 nodes, and the open list (a pointer per node).
    return sizeof(*this) + static_cast<size_t>(max_nodes) * (28 + 8 + 1) +
           (corridor.capacity() + straight_refs.capacity() + reachable.capacity() +
            reachable_parents.capacity()) *
               sizeof(dtPolyRef) +
           straight.capacity() * sizeof(float) + straight_flags.capacity() + search.HeapBytes();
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

 private:
  QueryPool* pool_;
  std::unique_ptr<QueryScratch> scratch_;
};

}  // namespace internal

using internal::CheckRange;
using internal::Format;
using internal::PortalGraph;
using internal::QueryLease;
using internal::QueryPool;
using internal::QueryScratch;
using internal::SearchCorridor;
using internal::ToVec;

namespace {

// Query parameters.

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

using geometry::HorizontalDistance;

absl::Status ValidateLimits(const PathLimits& limits) {
  SAMP_RETURN_IF_ERROR(CheckRange("limits.max_search_nodes", limits.max_search_nodes,
                                  kMinSearchNodes, kMaxSearchNodes));
  SAMP_RETURN_IF_ERROR(
      CheckRange("limits.max_corridor_polys", limits.max_corridor_polys, 1, kMaxBufferLimit));
  SAMP_RETURN_IF_ERROR(
      CheckRange("limits.max_waypoints", limits.max_waypoints, 2, kMaxBufferLimit));
  return absl::OkStatus();
}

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

NavMesh::Impl::Impl() = default;
NavMesh::Impl::~Impl() = default;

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
    : agent_(agent), impl_(std::move(impl)) {
  // The pool is the query side's; Build hands over everything else.
  impl_->pool = std::make_unique<QueryPool>(impl_->nav.get());
}

NavMesh::~NavMesh() = default;

int NavMesh::polygon_count() const { return impl_->polygon_count; }

size_t NavMesh::MemoryBytes() const {
  return sizeof(*this) + sizeof(Impl) + sizeof(dtNavMesh) + impl_->data_bytes +
         impl_->graph.Bytes() + impl_->pool->Bytes();
}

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
                     goal_point, limits.max_search_nodes, &scratch->search, &scratch->corridor);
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
      corridor_size = SearchCorridor(
          impl_->graph, static_cast<int>(impl_->nav->decodePolyIdPoly(start_ref)), start_point,
          static_cast<int>(impl_->nav->decodePolyIdPoly(best_ref)), ToVec(end_pos),
          limits.max_search_nodes, &scratch->search, &scratch->corridor);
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

absl::StatusOr<Vec3> NavMesh::NearestNavigable(const Vec3& p, float max_distance) const {
  SAMP_RETURN_IF_ERROR(CheckQueryPoint("point", p, impl_->bounds, agent_.height));
  SAMP_RETURN_IF_ERROR(CheckRange("max_distance", max_distance, 0.01f, 10.0f));
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<QueryScratch> borrowed,
                        impl_->pool->Borrow(PathLimits{}.max_search_nodes));
  QueryLease scratch(impl_->pool.get(), std::move(borrowed));
  Vec3 snapped;
  const dtPolyRef ref = SnapToMesh(*scratch->query, impl_->filter, p, agent_.radius, agent_.height,
                                   max_distance, &snapped);
  if (ref == 0 || HorizontalDistance(p, snapped) > max_distance) {
    return absl::NotFoundError(
        absl::StrFormat("no navigable floor within %g m of %s", max_distance, Format(p)));
  }
  return OnFloor(*scratch->query, ref, snapped);
}

absl::StatusOr<Vec3> NavMesh::MoveAlongSurface(const Vec3& start, const Vec3& end) const {
  SAMP_RETURN_IF_ERROR(CheckQueryPoint("start", start, impl_->bounds, agent_.height));
  // The end may lie anywhere (a body pushed off the scene is brought back
  // by the slide); only a non-finite one has no meaning.
  if (!geometry::IsFinite(end)) {
    return absl::InvalidArgumentError(absl::StrCat("end: not finite ", Format(end)));
  }
  SAMP_ASSIGN_OR_RETURN(std::unique_ptr<QueryScratch> borrowed,
                        impl_->pool->Borrow(PathLimits{}.max_search_nodes));
  QueryLease scratch(impl_->pool.get(), std::move(borrowed));
  const dtNavMeshQuery& query = *scratch->query;
  Vec3 start_point;
  const dtPolyRef start_ref = SnapToMesh(query, impl_->filter, start, agent_.radius, agent_.height,
                                         kMaxSnapDistance, &start_point);
  if (start_ref == 0) {
    return absl::InvalidArgumentError(absl::StrFormat("start: no navigable floor within %g m of %s",
                                                      kMaxSnapDistance, Format(start)));
  }
  // The walk keeps the start's height so that a step up or down within the
  // agent's climb still finds the polygons on the way.
  const float from[3] = {start_point.x(), start_point.y(), start_point.z()};
  const float to[3] = {end.x(), start_point.y(), end.z()};
  constexpr int kMaxVisited = 16;
  dtPolyRef visited[kMaxVisited];
  int visited_count = 0;
  float result[3];
  if (dtStatusFailed(query.moveAlongSurface(start_ref, from, to, &impl_->filter, result, visited,
                                            &visited_count, kMaxVisited)) ||
      visited_count == 0) {
    return OnFloor(query, start_ref, start_point);
  }
  return OnFloor(query, visited[visited_count - 1], ToVec(result));
}

// ---------------------------------------------------------------------------

NavMeshSet::NavMeshSet(NavInput input, NavBuildOptions options, size_t max_variants,
                       size_t max_total_columns)
    : input_(std::move(input)),
      options_(options),
      max_variants_(max_variants),
      max_total_columns_(max_total_columns) {}

absl::StatusOr<std::shared_ptr<const NavMesh>> NavMeshSet::Get(
    const AgentParams& agent, const std::function<bool()>& abandoned) {
  SAMP_RETURN_IF_ERROR(ValidateAgent(agent));
  const auto cm = [](float metres) { return static_cast<int>(std::lround(metres * 100.0f)); };
  const Key key{cm(agent.radius), cm(agent.height), cm(agent.max_climb),
                static_cast<int>(std::lround(agent.max_slope_deg))};
  AgentParams rounded = agent;
  rounded.radius = std::get<0>(key) / 100.0f;
  rounded.height = std::get<1>(key) / 100.0f;
  rounded.max_climb = std::get<2>(key) / 100.0f;
  rounded.max_slope_deg = static_cast<float>(std::get<3>(key));
  const HeightfieldSize size = HeightfieldSizeFor(input_.bounds, rounded, options_);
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
          "a navmesh for a new agent size (radius %g m, height %g m) would exceed the "
          "limit of %d variants per scene",
          agent.radius, agent.height, max_variants_));
    }
    // Reserved before the build, so that concurrent Gets of new sizes cannot
    // together exceed the bound either.
    if (columns_ + size.columns() > static_cast<double>(max_total_columns_)) {
      return absl::ResourceExhaustedError(absl::StrFormat(
          "a navmesh for a new agent size (radius %g m: %.0f x %.0f columns of %.3g m, "
          "%.1f M) would bring this scene's navmeshes to %.1f M columns (the %d agent sizes it "
          "has: %.1f M), over its limit of %.1f M; use an agent size it has, a larger radius "
          "(coarser cells), or a scene of smaller extent",
          rounded.radius, size.width, size.depth, size.cell_size, size.columns() / 1e6,
          (columns_ + size.columns()) / 1e6, meshes_.size(), columns_ / 1e6,
          static_cast<double>(max_total_columns_) / 1e6));
    }
    columns_ += size.columns();
    meshes_.emplace(key, promise.get_future().share());
  }
  // Build without the lock: other sizes stay available meanwhile.
  Result result = NavMesh::Build(input_, rounded, options_, abandoned);
  promise.set_value(result);
  if (!result.ok()) {
    // A failed build must use up neither a variant slot nor columns; callers
    // already waiting on it get the same error.
    std::lock_guard<std::mutex> lock(mu_);
    meshes_.erase(key);
    columns_ -= size.columns();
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
