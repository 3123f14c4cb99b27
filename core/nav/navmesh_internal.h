// Internal to samp_nav: what the Recast build (navmesh_build.cc), the
// corridor search (corridor_search.cc) and the query side (navmesh.cc)
// share. Not installed and included only by core/nav; not part of the public
// contract.
#ifndef SAMP_CORE_NAV_NAVMESH_INTERNAL_H_
#define SAMP_CORE_NAV_NAVMESH_INTERNAL_H_

#include <DetourNavMesh.h>
#include <DetourNavMeshQuery.h>
#include <Recast.h>

#include <cstddef>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "core/geometry/geometry.h"
#include "core/nav/corridor_search.h"
#include "core/nav/navmesh.h"

namespace samp::nav {
namespace internal {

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

// A Recast/Detour point (x, y, z floats).
inline Vec3 ToVec(const float* p) { return Vec3(p[0], p[1], p[2]); }

// "(x, y, z)", for error messages.
std::string Format(const Vec3& v);

// OK when lo <= value <= hi, else InvalidArgument
// "<field>: must be in [lo, hi], got <value>"; NaN lies in no range.
absl::Status CheckRange(const char* field, float value, float lo, float hi);
absl::Status CheckRange(const char* field, int value, int lo, int hi);

// The idle Detour query objects of one NavMesh, with their scratch
// (navmesh.cc).
class QueryPool;

}  // namespace internal

// What a NavMesh owns. NavMesh::Build (navmesh_build.cc) fills everything
// but `pool`, which the NavMesh constructor (navmesh.cc) adds. Nothing
// changes afterwards except inside the pool, which locks itself.
struct NavMesh::Impl {
  // Out of line (navmesh.cc), where QueryPool is a complete type.
  Impl();
  ~Impl();

  internal::RcPtr<dtNavMesh> nav;  // one tile; owns its data
  size_t data_bytes = 0;           // of the tile data
  int polygon_count = 0;
  geometry::Aabb bounds;  // of the input
  internal::PortalGraph graph;
  std::unique_ptr<internal::QueryPool> pool;
  dtQueryFilter filter;  // the polygons Build flagged walkable
};

}  // namespace samp::nav

#endif  // SAMP_CORE_NAV_NAVMESH_INTERNAL_H_
