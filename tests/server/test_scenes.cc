#include "tests/server/test_scenes.h"

#include <array>

#include "absl/strings/str_cat.h"

namespace samp::server::testing {
namespace {

// Corner i has x from bit 0, y from bit 1, z from bit 2.
constexpr std::array<std::array<uint32_t, 3>, 12> kBoxTriangles = {{
    {0, 2, 3},
    {0, 3, 1},  // z = min, facing -z
    {4, 5, 7},
    {4, 7, 6},  // z = max, facing +z
    {0, 4, 6},
    {0, 6, 2},  // x = min, facing -x
    {1, 3, 7},
    {1, 7, 5},  // x = max, facing +x
    {0, 1, 5},
    {0, 5, 4},  // y = min, facing -y
    {2, 6, 7},
    {2, 7, 3},  // y = max, facing +y
}};

std::array<std::array<float, 3>, 8> Corners(float min_x, float min_y, float min_z, float max_x,
                                            float max_y, float max_z) {
  std::array<std::array<float, 3>, 8> corners;
  for (int i = 0; i < 8; ++i) {
    corners[i] = {(i & 1) ? max_x : min_x, (i & 2) ? max_y : min_y, (i & 4) ? max_z : min_z};
  }
  return corners;
}

}  // namespace

samp::v1::TriangleArrays BoxTriangles(float min_x, float min_y, float min_z, float max_x,
                                      float max_y, float max_z) {
  samp::v1::TriangleArrays arrays;
  for (const auto& c : Corners(min_x, min_y, min_z, max_x, max_y, max_z)) {
    for (float v : c) arrays.add_positions(v);
  }
  for (const auto& t : kBoxTriangles) {
    for (uint32_t i : t) arrays.add_indices(i);
  }
  return arrays;
}

std::string BoxObj(float min_x, float min_y, float min_z, float max_x, float max_y, float max_z) {
  std::string obj = "# box\n";
  for (const auto& c : Corners(min_x, min_y, min_z, max_x, max_y, max_z)) {
    absl::StrAppend(&obj, "v ", c[0], " ", c[1], " ", c[2], "\n");
  }
  for (const auto& t : kBoxTriangles) {  // OBJ indices start at 1
    absl::StrAppend(&obj, "f ", t[0] + 1, " ", t[1] + 1, " ", t[2] + 1, "\n");
  }
  return obj;
}

samp::v1::SceneObject BoxObject(const std::string& id, samp::v1::ObjectCategory category,
                                float min_x, float min_y, float min_z, float max_x, float max_y,
                                float max_z) {
  samp::v1::SceneObject object;
  object.set_id(id);
  object.set_category(category);
  *object.mutable_mesh()->mutable_triangles() =
      BoxTriangles(min_x, min_y, min_z, max_x, max_y, max_z);
  return object;
}

samp::v1::SetSceneRequest BoxRoom() {
  samp::v1::SetSceneRequest request;
  *request.add_objects() =
      BoxObject("floor", samp::v1::OBJECT_CATEGORY_FLOOR, -5, -0.1f, -5, 5, 0, 5);
  *request.add_objects() =
      BoxObject("crate", samp::v1::OBJECT_CATEGORY_OBSTACLE, -1, 0, -2, 1, 1, 2);
  return request;
}

samp::v1::SetSceneRequest BoxRoomWithEnclosure() {
  samp::v1::SetSceneRequest request = BoxRoom();
  const auto wall = samp::v1::OBJECT_CATEGORY_WALL;
  *request.add_objects() = BoxObject("pen_south", wall, 2.3f, 0, 2.3f, 4.7f, 2, 2.5f);
  *request.add_objects() = BoxObject("pen_north", wall, 2.3f, 0, 4.5f, 4.7f, 2, 4.7f);
  *request.add_objects() = BoxObject("pen_west", wall, 2.3f, 0, 2.5f, 2.5f, 2, 4.5f);
  *request.add_objects() = BoxObject("pen_east", wall, 4.5f, 0, 2.5f, 4.7f, 2, 4.5f);
  return request;
}

samp::v1::Vec3 V(float x, float y, float z) {
  samp::v1::Vec3 v;
  v.set_x(x);
  v.set_y(y);
  v.set_z(z);
  return v;
}

}  // namespace samp::server::testing
