// The corridor search behind NavMesh::FindPath: which polygons a path
// crosses. Internal to samp_nav (included only by core/nav); not part of the
// public contract.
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
#ifndef SAMP_CORE_NAV_CORRIDOR_SEARCH_H_
#define SAMP_CORE_NAV_CORRIDOR_SEARCH_H_

#include <DetourNavMesh.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry/geometry.h"

namespace samp::nav::internal {

using geometry::Vec3;

// The polygon adjacency of the single tile, with the portal samples; world
// metres. Immutable once built: every query of a NavMesh shares it.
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

// The portal graph of `nav`'s only tile (NavMesh::Build makes one). Each
// portal is sampled at both endpoints and at points at most
// kPortalSampleSpacing (corridor_search.cc) apart, three points at least.
PortalGraph BuildPortalGraph(const dtNavMesh& nav);

// SearchCorridor's working state, indexed by PortalGraph state. `seen` holds
// the generation that last touched a state, so nothing is cleared per query.
struct CorridorScratch {
  uint32_t generation = 0;
  std::vector<uint32_t> seen;
  std::vector<uint32_t> closed;
  std::vector<float> cost;
  std::vector<int> parent;
  std::vector<std::pair<float, int>> open;  // min-heap on estimated total
  // Heap memory held by the vectors; the struct itself lives in its owner.
  size_t HeapBytes() const;
};

// A* from `start`, a point inside polygon `start_polygon`, to `goal`, a point
// inside `goal_polygon` (polygon indices of the tile; world metres). A state
// is a portal sample entered towards one side of its portal, plus the goal
// (PortalGraph::state_count). Moves cost their straight length and the
// estimate is the straight distance to the goal, so unless a limit cuts it
// the corridor is that of the shortest route through the portal samples.
// Bounds: at most `max_nodes` states enter the search; `corridor` is owned
// by the caller, who sizes it (at least 1) to the longest corridor accepted;
// it is never resized.
// Returns N > 0 with corridor[0, N) holding the polygon refs crossed
// (graph.base | index), `start_polygon` first and `goal_polygon` last.
// Returns 0, leaving `corridor` unchanged, when the goal is unreachable, the
// node limit stopped the search first, or the corridor would be longer than
// corridor->size().
// Thread-safety: `graph` is only read and may be shared; `scratch` and
// `corridor` are written, so each concurrent caller brings its own. A
// scratch serves any number of searches, on any graph.
int SearchCorridor(const PortalGraph& graph, int start_polygon, const Vec3& start, int goal_polygon,
                   const Vec3& goal, int max_nodes, CorridorScratch* scratch,
                   std::vector<dtPolyRef>* corridor);

}  // namespace samp::nav::internal

#endif  // SAMP_CORE_NAV_CORRIDOR_SEARCH_H_
