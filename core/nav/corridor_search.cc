// The portal graph and the A* over its samples; the contract is in
// corridor_search.h.
#include "core/nav/corridor_search.h"

#include <DetourNavMesh.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/geometry/geometry.h"
#include "core/nav/navmesh_internal.h"

namespace samp::nav::internal {
namespace {

// Points along each portal at most this far apart.
constexpr float kPortalSampleSpacing = 0.5f;  // metres

}  // namespace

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

size_t CorridorScratch::HeapBytes() const {
  return (seen.capacity() + closed.capacity()) * sizeof(uint32_t) +
         cost.capacity() * sizeof(float) + parent.capacity() * sizeof(int) +
         open.capacity() * sizeof(std::pair<float, int>);
}

int SearchCorridor(const PortalGraph& graph, int start_polygon, const Vec3& start, int goal_polygon,
                   const Vec3& goal, int max_nodes, CorridorScratch* scratch,
                   std::vector<dtPolyRef>* corridor) {
  const int states = graph.state_count();
  if (static_cast<int>(scratch->seen.size()) != states) {
    scratch->seen.assign(states, 0);
    scratch->closed.assign(states, 0);
    scratch->cost.assign(states, 0.0f);
    scratch->parent.assign(states, -1);
    scratch->generation = 0;
  }
  const uint32_t gen = ++scratch->generation;
  if (gen == 0) {  // wrapped: stale stamps could alias
    std::fill(scratch->seen.begin(), scratch->seen.end(), 0);
    std::fill(scratch->closed.begin(), scratch->closed.end(), 0);
    scratch->generation = 1;
  }
  const uint32_t now = scratch->generation;
  scratch->open.clear();
  const auto later = [](const std::pair<float, int>& a, const std::pair<float, int>& b) {
    return a.first > b.first;
  };
  int touched = 0;
  const int goal_state = graph.goal_state();
  const auto position = [&](int state) {
    return state == goal_state ? goal : graph.samples[state / 2];
  };
  const auto relax = [&](int state, float cost, int from) {
    if (scratch->seen[state] != now) {
      if (touched >= max_nodes) return;
      ++touched;
      scratch->seen[state] = now;
      scratch->cost[state] = geometry::kInfinity;
    }
    if (scratch->closed[state] == now || cost >= scratch->cost[state]) return;
    scratch->cost[state] = cost;
    scratch->parent[state] = from;
    scratch->open.emplace_back(cost + (position(state) - goal).norm(), state);
    std::push_heap(scratch->open.begin(), scratch->open.end(), later);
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
    (*corridor)[0] = graph.base | static_cast<dtPolyRef>(start_polygon);
    return 1;
  }
  expand(start_polygon, start, 0.0f, -1, -1);
  while (!scratch->open.empty()) {
    std::pop_heap(scratch->open.begin(), scratch->open.end(), later);
    const int state = scratch->open.back().second;
    scratch->open.pop_back();
    if (scratch->closed[state] == now) continue;  // a stale heap entry
    scratch->closed[state] = now;
    if (state == goal_state) break;
    expand(graph.EnteredPolygon(state), graph.samples[state / 2], scratch->cost[state],
           graph.sample_portal[state / 2], state);
  }
  if (scratch->closed[goal_state] != now) return 0;

  int count = 1;  // the start polygon
  for (int state = scratch->parent[goal_state]; state != -1; state = scratch->parent[state]) {
    ++count;
  }
  if (count > static_cast<int>(corridor->size())) return 0;  // caller's corridor limit
  int i = count - 1;
  for (int state = scratch->parent[goal_state]; state != -1; state = scratch->parent[state]) {
    (*corridor)[i--] = graph.base | static_cast<dtPolyRef>(graph.EnteredPolygon(state));
  }
  (*corridor)[0] = graph.base | static_cast<dtPolyRef>(start_polygon);
  return count;
}

}  // namespace samp::nav::internal
