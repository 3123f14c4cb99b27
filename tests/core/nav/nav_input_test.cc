#include <memory>
#include <vector>

#include "core/nav/navmesh.h"
#include "core/scene/scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/nav/nav_test_support.h"

namespace samp::nav {
namespace {

using scene::ObjectCategory;
using scene::ObjectInput;

// A box object in its local frame, placed by a translation.
ObjectInput BoxObject(std::string id, ObjectCategory category, const Vec3& min, const Vec3& max,
                      const Vec3& at) {
  ObjectInput object;
  object.id = std::move(id);
  object.category = category;
  testing::AddBox(min, max, &object.local_mesh);
  object.pose = geometry::Rigid::Identity();
  object.pose.translation() = at;
  return object;
}

std::unique_ptr<const scene::Scene> BuildScene(std::vector<ObjectInput> objects) {
  auto scene = scene::Scene::Build(std::move(objects), scene::SceneBuildOptions{});
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scene.ok() ? std::move(scene).value() : nullptr;
}

size_t Triangles(const scene::Scene& scene, ObjectCategory category, bool equal) {
  size_t n = 0;
  for (const auto& object : scene.objects()) {
    if ((object.category == category) == equal) n += object.world_mesh.triangles.size();
  }
  return n;
}

TEST(NavInputFromSceneTest, FloorIsWalkableAndEverythingElseAnObstacle) {
  std::vector<ObjectInput> objects;
  objects.push_back(
      BoxObject("floor", ObjectCategory::kFloor, Vec3(0, -0.1f, 0), Vec3(6, 0, 5), Vec3::Zero()));
  objects.push_back(BoxObject("sofa", ObjectCategory::kSofa, Vec3(-1, 0, -0.45f),
                              Vec3(1, 0.45f, 0.45f), Vec3(3, 0, 2.5f)));
  objects.push_back(BoxObject("wall", ObjectCategory::kWall, Vec3(0, 0, 0), Vec3(6, 2.5f, 0.1f),
                              Vec3(0, 0, 4.9f)));
  auto scene = BuildScene(std::move(objects));
  ASSERT_NE(scene, nullptr);
  const NavInput input = NavInputFromScene(*scene);
  EXPECT_EQ(input.walkable.triangles.size(), Triangles(*scene, ObjectCategory::kFloor, true));
  EXPECT_EQ(input.obstacles.triangles.size(), Triangles(*scene, ObjectCategory::kFloor, false));
  EXPECT_TRUE(input.bounds.Contains(Vec3(0, -0.1f, 0)));
  EXPECT_TRUE(input.bounds.Contains(Vec3(6, 2.5f, 5)));
  EXPECT_NEAR(input.bounds.max.y(), 2.5f, 1e-5f);

  // The sofa seat is not floor: a goal on it is reached beside the sofa.
  auto mesh = NavMesh::Build(input, AgentParams{});
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  auto path = (*mesh)->FindPath(Vec3(0.6f, 0, 0.6f), Vec3(3, 0.45f, 2.5f));
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_FALSE(path->partial);
  EXPECT_NEAR(path->waypoints.back().y(), 0.0f, 0.03f);
  EXPECT_GE(testing::PointRectDistance(path->waypoints.back(), {2, 2.05f, 4, 2.95f}), 0.24f);
}

TEST(NavInputFromSceneTest, WithoutAFloorObjectEverySurfaceIsOfferedAsWalkable) {
  std::vector<ObjectInput> objects;
  objects.push_back(
      BoxObject("slab", ObjectCategory::kObstacle, Vec3(0, -0.1f, 0), Vec3(6, 0, 5), Vec3::Zero()));
  objects.push_back(BoxObject("platform", ObjectCategory::kTable, Vec3(-1, 0, -1),
                              Vec3(1, 0.45f, 1), Vec3(3, 0, 2.5f)));
  auto scene = BuildScene(std::move(objects));
  ASSERT_NE(scene, nullptr);
  const NavInput input = NavInputFromScene(*scene);
  EXPECT_TRUE(input.obstacles.triangles.empty());
  EXPECT_EQ(input.walkable.triangles.size(), scene->triangle_count());

  // Recast's slope test keeps the upward faces: the platform top is floor.
  auto mesh = NavMesh::Build(input, AgentParams{});
  ASSERT_TRUE(mesh.ok()) << mesh.status();
  auto path = (*mesh)->FindPath(Vec3(3, 0.45f, 2.5f), Vec3(3.3f, 0.45f, 2.6f));
  ASSERT_TRUE(path.ok()) << path.status();
  EXPECT_NEAR(path->waypoints.front().y(), 0.45f, 0.03f);
}

}  // namespace
}  // namespace samp::nav
