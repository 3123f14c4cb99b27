// One of the two translation units of samp_scene that include CGAL (the
// other is scene_cgal.cc): CGAL headers take ~1 GB and 15-30 s to compile.
#include <CGAL/IO/PLY.h>
#include <CGAL/Simple_cartesian.h>

#include <exception>
#include <sstream>
#include <string>

#include "core/scene/mesh_import_internal.h"

namespace samp::scene::internal {

bool ReadPlyWithCgal(std::string_view bytes, PlySoup* soup) {
  using Point = CGAL::Simple_cartesian<double>::Point_3;
  std::vector<Point> points;
  std::istringstream stream(std::string(bytes), std::ios::in | std::ios::binary);
  try {
    if (!CGAL::IO::read_PLY(stream, points, soup->polygons, CGAL::parameters::verbose(false))) {
      return false;
    }
  } catch (const std::exception&) {
    // std::bad_alloc, std::length_error or a CGAL precondition: all mean the
    // bytes are not a PLY file we can read.
    return false;
  }
  soup->points.reserve(points.size());
  for (const Point& p : points) soup->points.push_back({p.x(), p.y(), p.z()});
  return true;
}

}  // namespace samp::scene::internal
