#include "tests/client/test_room.h"

#include <utility>

namespace samp::client::testing {

TriangleArrays Box(const Vec3& min, const Vec3& max) {
  TriangleArrays box;
  for (int i = 0; i < 8; ++i) {
    box.positions.push_back(i & 1 ? max.x : min.x);
    box.positions.push_back(i & 2 ? max.y : min.y);
    box.positions.push_back(i & 4 ? max.z : min.z);
  }
  box.indices = {0, 4, 6, 0, 6, 2,   // -x
                 1, 3, 7, 1, 7, 5,   // +x
                 0, 1, 5, 0, 5, 4,   // -y
                 2, 6, 7, 2, 7, 3,   // +y
                 0, 2, 3, 0, 3, 1,   // -z
                 4, 5, 7, 4, 7, 6};  // +z
  return box;
}

ObjectSpec Object(std::string id, ObjectCategory category, TriangleArrays mesh) {
  ObjectSpec object;
  object.id = std::move(id);
  object.category = category;
  object.mesh = std::move(mesh);
  return object;
}

ObjectSpec Floor() {
  return Object("floor", ObjectCategory::kFloor,
                Box({-kHalfRoom, -0.1f, -kHalfRoom}, {kHalfRoom, 0.0f, kHalfRoom}));
}

SceneSpec RoomWithObstacle() {
  SceneSpec scene;
  scene.objects.push_back(Floor());
  scene.objects.push_back(
      Object("obstacle", ObjectCategory::kObstacle, Box(kObstacleMin, kObstacleMax)));
  return scene;
}

}  // namespace samp::client::testing
