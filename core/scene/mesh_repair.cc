#include "core/scene/mesh_repair.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/str_format.h"
#include "core/scene/scene_index.h"

namespace samp::scene {
namespace {

struct CellKey {
  int64_t x, y, z;
  bool operator==(const CellKey& o) const { return x == o.x && y == o.y && z == o.z; }
  template <typename H>
  friend H AbslHashValue(H h, const CellKey& k) {
    return H::combine(std::move(h), k.x, k.y, k.z);
  }
};

// Exact key of a position: its bit pattern, with -0 folded into +0.
CellKey ExactKey(const Vec3& p) {
  int64_t k[3];
  for (int i = 0; i < 3; ++i) {
    const float c = p[i] == 0.0f ? 0.0f : p[i];
    uint32_t bits;
    std::memcpy(&bits, &c, 4);
    k[i] = bits;
  }
  return {k[0], k[1], k[2]};
}

// Maps every vertex to the first earlier vertex within `weld` (itself if
// none), hashing positions into a grid of cubic cells.
std::vector<uint32_t> WeldVertices(const std::vector<Vec3>& vertices, float weld,
                                   uint32_t* merged) {
  std::vector<uint32_t> remap(vertices.size());
  *merged = 0;
  float max_abs = 0.0f;
  for (const Vec3& v : vertices) max_abs = std::max(max_abs, v.cwiseAbs().maxCoeff());
  // Cell indices must fit an int64 exactly; far-out coordinates (or a zero
  // distance) fall back to merging identical positions only.
  const bool exact = !(weld > 0.0f) || static_cast<double>(max_abs) / weld > 1e15;
  if (exact) {
    absl::flat_hash_map<CellKey, uint32_t> first;
    first.reserve(vertices.size());
    for (uint32_t i = 0; i < vertices.size(); ++i) {
      const auto [it, inserted] = first.try_emplace(ExactKey(vertices[i]), i);
      remap[i] = it->second;
      if (!inserted) ++*merged;
    }
    return remap;
  }
  // Representatives per cell, as linked lists through `next`. Cells have
  // edge 2 * weld, so along each axis a partner can only lie in the own cell
  // or the neighbour on the side of the cell half the vertex is in: 8 cells
  // to look at, not 27.
  absl::flat_hash_map<CellKey, uint32_t> head;
  head.reserve(vertices.size());
  std::vector<uint32_t> next(vertices.size(), UINT32_MAX);
  const double inv = 0.5 / weld;
  const float weld2 = weld * weld;
  for (uint32_t i = 0; i < vertices.size(); ++i) {
    const Vec3& p = vertices[i];
    int64_t c[3];
    int side[3];
    for (int a = 0; a < 3; ++a) {
      const double g = p[a] * inv;
      const double f = std::floor(g);
      c[a] = static_cast<int64_t>(f);
      side[a] = g - f < 0.5 ? -1 : 1;
    }
    const CellKey cell{c[0], c[1], c[2]};
    uint32_t found = UINT32_MAX;
    for (int n = 0; n < 8 && found == UINT32_MAX; ++n) {
      const CellKey probe{c[0] + ((n & 1) ? side[0] : 0), c[1] + ((n & 2) ? side[1] : 0),
                          c[2] + ((n & 4) ? side[2] : 0)};
      const auto it = head.find(probe);
      if (it == head.end()) continue;
      for (uint32_t r = it->second; r != UINT32_MAX; r = next[r]) {
        if ((vertices[r] - p).squaredNorm() <= weld2) {
          found = r;
          break;
        }
      }
    }
    if (found != UINT32_MAX) {
      remap[i] = found;
      ++*merged;
      continue;
    }
    remap[i] = i;
    const auto [it, inserted] = head.try_emplace(cell, i);
    if (!inserted) {
      next[i] = it->second;
      it->second = i;
    }
  }
  return remap;
}

double TriangleArea(const std::vector<Vec3>& v, const std::array<uint32_t, 3>& t) {
  const Eigen::Vector3d a = v[t[0]].cast<double>();
  const Eigen::Vector3d b = v[t[1]].cast<double>();
  const Eigen::Vector3d c = v[t[2]].cast<double>();
  return 0.5 * (b - a).cross(c - a).norm();
}

// Whether `t` lists the same corners as `reference` in the same cyclic
// order; vertices are compared through `to_original`.
bool SameWinding(const std::array<uint32_t, 3>& t, const std::array<uint32_t, 3>& reference,
                 const std::vector<uint32_t>& to_original) {
  const std::array<uint32_t, 3> o = {to_original[t[0]], to_original[t[1]], to_original[t[2]]};
  for (int shift = 0; shift < 3; ++shift) {
    if (o[shift] == reference[0] && o[(shift + 1) % 3] == reference[1] &&
        o[(shift + 2) % 3] == reference[2]) {
      return true;
    }
  }
  return false;
}

// True if every edge is used by at most two triangles, and by two only in
// opposite directions: the soup is then already consistently oriented and
// CGAL would change nothing, so its (allocation-heavy) pass is skipped.
bool IsConsistentlyOriented(const std::vector<std::array<uint32_t, 3>>& triangles) {
  // Per undirected edge: bit 0 = seen low->high, bit 1 = seen high->low.
  absl::flat_hash_map<uint64_t, uint8_t> edges;
  edges.reserve(triangles.size() * 3 / 2 + 1);
  for (const auto& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = t[e], b = t[(e + 1) % 3];
      const uint64_t key = a < b ? (uint64_t{a} << 32) | b : (uint64_t{b} << 32) | a;
      const uint8_t dir = a < b ? 1 : 2;
      uint8_t& seen = edges[key];
      if (seen & dir) return false;  // same direction twice, or a third use
      seen |= dir;
    }
  }
  return true;
}

uint32_t Find(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

absl::StatusOr<RepairedMesh> RepairMesh(TriangleMesh mesh, const RepairOptions& options) {
  if (!(std::isfinite(options.weld_distance) && options.weld_distance >= 0.0f)) {
    return absl::InvalidArgumentError(absl::StrFormat(
        "repair.weld_distance must be finite and >= 0, got %g", options.weld_distance));
  }
  if (!(std::isfinite(options.min_area) && options.min_area >= 0.0f)) {
    return absl::InvalidArgumentError(
        absl::StrFormat("repair.min_area must be finite and >= 0, got %g", options.min_area));
  }
  if (absl::Status s = ValidateMesh(mesh); !s.ok()) return s;
  if (mesh.triangles.size() >= UINT32_MAX || mesh.vertices.size() >= UINT32_MAX) {
    return absl::ResourceExhaustedError("the mesh has 2^32 or more vertices or triangles");
  }

  RepairedMesh out;
  RepairReport& report = out.report;
  report.input_triangles = static_cast<uint32_t>(mesh.triangles.size());
  const std::vector<uint32_t> weld =
      WeldVertices(mesh.vertices, options.weld_distance, &report.merged_vertices);

  // Degenerate and duplicate faces, on welded indices.
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(mesh.triangles.size());
  absl::flat_hash_set<CellKey> seen;
  seen.reserve(mesh.triangles.size());
  for (const auto& input : mesh.triangles) {
    const std::array<uint32_t, 3> t = {weld[input[0]], weld[input[1]], weld[input[2]]};
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        TriangleArea(mesh.vertices, t) < options.min_area) {
      ++report.degenerate_faces;
      continue;
    }
    std::array<uint32_t, 3> sorted = t;
    std::sort(sorted.begin(), sorted.end());
    if (!seen.insert(CellKey{sorted[0], sorted[1], sorted[2]}).second) {
      ++report.duplicate_faces;
      continue;
    }
    kept.push_back(t);
  }
  if (kept.empty()) {
    return absl::InvalidArgumentError(
        absl::StrFormat("all %d triangles are degenerate (repeated vertex or area below %g m^2)",
                        mesh.triangles.size(), options.min_area));
  }

  // Drop unused vertices.
  std::vector<uint32_t> compact(mesh.vertices.size(), UINT32_MAX);
  std::vector<Vec3> vertices;
  for (auto& t : kept) {
    for (uint32_t& index : t) {
      if (compact[index] == UINT32_MAX) {
        compact[index] = static_cast<uint32_t>(vertices.size());
        vertices.push_back(mesh.vertices[index]);
      }
      index = compact[index];
    }
  }
  const size_t unique_vertices = vertices.size();

  if (IsConsistentlyOriented(kept)) {
    out.mesh.vertices = std::move(vertices);
    out.mesh.triangles = std::move(kept);
    report.output_triangles = static_cast<uint32_t>(out.mesh.triangles.size());
    return out;
  }

  // Orientation: CGAL makes each component consistent, but picks which of
  // its two orientations from whichever face it starts at. We keep the one
  // that agrees with most of the input (by area), so a single flipped face
  // in a good mesh is the one that gets flipped.
  std::vector<std::array<uint32_t, 3>> oriented = kept;
  std::vector<uint32_t> source;
  report.consistently_oriented = internal::OrientTriangleSoup(&vertices, &oriented, &source);
  std::vector<uint32_t> to_original(vertices.size());
  std::iota(to_original.begin(), to_original.begin() + unique_vertices, 0u);
  for (size_t k = 0; k < source.size(); ++k) to_original[unique_vertices + k] = source[k];

  std::vector<uint32_t> parent(vertices.size());
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& t : oriented) {
    const uint32_t r = Find(parent, t[0]);
    parent[Find(parent, t[1])] = r;
    parent[Find(parent, t[2])] = Find(parent, r);
  }
  std::vector<double> agree(vertices.size(), 0.0), disagree(vertices.size(), 0.0);
  std::vector<char> same(oriented.size());
  for (size_t i = 0; i < oriented.size(); ++i) {
    same[i] = SameWinding(oriented[i], kept[i], to_original);
    const double area = TriangleArea(vertices, oriented[i]);
    (same[i] ? agree : disagree)[Find(parent, oriented[i][0])] += area;
  }
  for (size_t i = 0; i < oriented.size(); ++i) {
    const uint32_t root = Find(parent, oriented[i][0]);
    if (disagree[root] > agree[root]) {
      std::swap(oriented[i][1], oriented[i][2]);
      same[i] = !same[i];
    }
    if (!same[i]) ++report.flipped_faces;
  }

  out.mesh.vertices = std::move(vertices);
  out.mesh.triangles = std::move(oriented);
  report.output_triangles = static_cast<uint32_t>(out.mesh.triangles.size());
  return out;
}

}  // namespace samp::scene
