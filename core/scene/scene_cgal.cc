// One of the two translation units of samp_scene that include CGAL (the
// other is mesh_io_cgal.cc).
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <exception>

#include "core/scene/scene_index.h"

// Scene queries run on many threads at once; CGAL's AABB tree is only safe
// for that with its thread support on (it is with Boost threads).
#ifndef CGAL_HAS_THREADS
#error "SurfaceIndex needs CGAL_HAS_THREADS"
#endif

namespace samp::scene {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

Point ToPoint(const Vec3& v) { return Point(v.x(), v.y(), v.z()); }

}  // namespace

struct SurfaceIndex::Impl {
  Triangles triangles;
  Tree tree;
};

SurfaceIndex::SurfaceIndex(absl::Span<const TriangleMesh* const> meshes)
    : impl_(std::make_unique<Impl>()) {
  size_t n = 0;
  for (const TriangleMesh* mesh : meshes) n += mesh->triangles.size();
  impl_->triangles.reserve(n);
  for (const TriangleMesh* mesh : meshes) {
    for (const auto& t : mesh->triangles) {
      impl_->triangles.emplace_back(ToPoint(mesh->vertices[t[0]]), ToPoint(mesh->vertices[t[1]]),
                                    ToPoint(mesh->vertices[t[2]]));
    }
  }
  if (impl_->triangles.empty()) return;
  impl_->tree.insert(impl_->triangles.cbegin(), impl_->triangles.cend());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

SurfaceIndex::~SurfaceIndex() = default;

bool SurfaceIndex::empty() const { return impl_->triangles.empty(); }

size_t SurfaceIndex::triangle_count() const { return impl_->triangles.size(); }

float SurfaceIndex::Distance(const Vec3& p) const {
  if (impl_->triangles.empty()) return geometry::kInfinity;
  return static_cast<float>(std::sqrt(impl_->tree.squared_distance(ToPoint(p))));
}

size_t SurfaceIndex::MemoryBytes() const {
  const size_t n = impl_->triangles.size();
  // The triangles, one primitive and about one tree node (a box and two
  // child pointers) per triangle, and the distance KD-tree of one point per
  // triangle.
  return sizeof(Impl) + impl_->triangles.capacity() * sizeof(Kernel::Triangle_3) +
         n * (sizeof(Primitive) + sizeof(CGAL::Bbox_3) + 2 * sizeof(void*)) +
         n * (sizeof(Point) + sizeof(Primitive::Id) + 4 * sizeof(void*));
}

namespace internal {
namespace {

struct DuplicationRecorder : public CGAL::Polygon_mesh_processing::Default_orientation_visitor {
  std::vector<uint32_t>* source_vertex;
  size_t first_new;
  void duplicated_vertex(std::size_t original, std::size_t copy) {
    // Duplicates of duplicates refer back to the first original.
    size_t root = original;
    while (root >= first_new) root = (*source_vertex)[root - first_new];
    source_vertex->resize(std::max(source_vertex->size(), copy - first_new + 1));
    (*source_vertex)[copy - first_new] = static_cast<uint32_t>(root);
  }
};

}  // namespace

bool OrientTriangleSoup(std::vector<Vec3>* vertices,
                        std::vector<std::array<uint32_t, 3>>* triangles,
                        std::vector<uint32_t>* source_vertex) {
  std::vector<Point> points;
  points.reserve(vertices->size());
  for (const Vec3& v : *vertices) points.push_back(ToPoint(v));
  std::vector<std::array<std::size_t, 3>> polygons;
  polygons.reserve(triangles->size());
  for (const auto& t : *triangles) polygons.push_back({t[0], t[1], t[2]});

  const size_t n = vertices->size();
  source_vertex->clear();
  DuplicationRecorder recorder;
  recorder.source_vertex = source_vertex;
  recorder.first_new = n;
  bool ok = false;
  try {
    ok = CGAL::Polygon_mesh_processing::orient_polygon_soup(points, polygons,
                                                            CGAL::parameters::visitor(recorder));
  } catch (const std::exception&) {
    // Leave the soup as it was; the caller reports it as not consistently
    // oriented.
    source_vertex->clear();
    return false;
  }
  if (source_vertex->size() != points.size() - n || polygons.size() != triangles->size()) {
    // CGAL changed the soup in a way its visitor did not describe: keep the
    // input rather than guess.
    source_vertex->clear();
    return false;
  }
  for (size_t i = n; i < points.size(); ++i) {
    vertices->push_back((*vertices)[(*source_vertex)[i - n]]);
  }
  for (size_t i = 0; i < polygons.size(); ++i) {
    (*triangles)[i] = {static_cast<uint32_t>(polygons[i][0]), static_cast<uint32_t>(polygons[i][1]),
                       static_cast<uint32_t>(polygons[i][2])};
  }
  return ok;
}

}  // namespace internal
}  // namespace samp::scene
