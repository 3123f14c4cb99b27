// FloorMap: floor heights from the FLOOR objects' upward faces, on small
// scenes built here.
#include "core/motion/world.h"

#include <memory>
#include <vector>

#include "core/scene/mesh.h"
#include "core/scene/scene.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace samp::motion {
namespace {

using scene::ObjectCategory;
using ::testing::HasSubstr;

scene::ObjectInput Object(const std::string& id, ObjectCategory category, const Vec3& min,
                          const Vec3& max) {
  scene::ObjectInput input;
  input.id = id;
  input.category = category;
  input.local_mesh = scene::BoxMesh(min, max);
  return input;
}

std::unique_ptr<const scene::Scene> Build(std::vector<scene::ObjectInput> objects) {
  auto scene = scene::Scene::Build(std::move(objects), scene::SceneBuildOptions{});
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scene.ok() ? *std::move(scene) : nullptr;
}

TEST(FloorMapTest, FollowsFloorSlabsAndIgnoresFurnitureAndHighSurfaces) {
  std::vector<scene::ObjectInput> objects;
  objects.push_back(Object("floor", ObjectCategory::kFloor, Vec3(-2, -0.1f, -2), Vec3(2, 0, 2)));
  // A raised platform (floor), a table top (obstacle) and a floor-category
  // shelf 0.8 m up that no one stands on.
  objects.push_back(
      Object("step", ObjectCategory::kFloor, Vec3(0.5f, 0, 0.5f), Vec3(1.5f, 0.2f, 1.5f)));
  objects.push_back(
      Object("table", ObjectCategory::kTable, Vec3(-1.5f, 0, -1.5f), Vec3(-0.5f, 0.75f, -0.5f)));
  objects.push_back(
      Object("shelf", ObjectCategory::kFloor, Vec3(-1.5f, 0.7f, 0.5f), Vec3(-0.5f, 0.8f, 1.5f)));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  auto floor = FloorMap::Build(*scene);
  ASSERT_TRUE(floor.ok()) << floor.status();
  EXPECT_NEAR((*floor)->HeightAt(0.0f, 0.0f), 0.0f, 1e-4f);
  EXPECT_NEAR((*floor)->HeightAt(1.0f, 1.0f), 0.2f, 1e-4f);
  EXPECT_NEAR((*floor)->HeightAt(-1.0f, -1.0f), 0.0f, 1e-4f);  // under the table
  EXPECT_NEAR((*floor)->HeightAt(-1.0f, 1.0f), 0.0f, 1e-4f);   // under the shelf
  // Outside the grid: the nearest cell's height.
  EXPECT_NEAR((*floor)->HeightAt(50.0f, 0.0f), 0.0f, 1e-4f);
}

// 4 bytes and a bit per cell of 5 cm: a 10 x 10 m floor has 201 x 201.
TEST(FloorMapTest, MemoryBytesCountEveryCell) {
  std::vector<scene::ObjectInput> objects;
  objects.push_back(Object("floor", ObjectCategory::kFloor, Vec3(-5, -0.1f, -5), Vec3(5, 0, 5)));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  auto floor = FloorMap::Build(*scene);
  ASSERT_TRUE(floor.ok()) << floor.status();
  const size_t cells = 201 * 201;
  EXPECT_GE((*floor)->MemoryBytes(), cells * sizeof(float) + cells / 8);
  EXPECT_LT((*floor)->MemoryBytes(), cells * sizeof(float) + cells / 8 + 1024);
}

// A long thin strip along the diagonal (two slivers, 0.3 m wide, 14 m
// long): rasterised row by row over the cells it covers, not its box.
TEST(FloorMapTest, ADiagonalStripCoversItsCellsAndNoOthers) {
  scene::ObjectInput strip;
  strip.id = "strip";
  strip.category = ObjectCategory::kFloor;
  strip.local_mesh.vertices = {{0, 0, 0}, {0.3f, 0, 0}, {10.3f, 0, 10}, {10, 0, 10}};
  strip.local_mesh.triangles = {{0, 2, 1}, {0, 3, 2}};
  std::vector<scene::ObjectInput> objects;
  objects.push_back(std::move(strip));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  auto floor = FloorMap::Build(*scene);
  ASSERT_TRUE(floor.ok()) << floor.status();
  for (float t = 0.5f; t < 9.5f; t += 0.37f) {
    EXPECT_TRUE((*floor)->Covers(t + 0.15f, t)) << t;  // on the strip
    EXPECT_FALSE((*floor)->Covers(t + 1.0f, t)) << t;  // beside it, right
    EXPECT_FALSE((*floor)->Covers(t - 0.7f, t)) << t;  // and left
  }
}

TEST(FloorMapTest, SlopedFloorIsInterpolated) {
  scene::ObjectInput ramp;
  ramp.id = "ramp";
  ramp.category = ObjectCategory::kFloor;
  // A wedge rising 0.3 m over 3 m along +x.
  ramp.local_mesh.vertices = {{0, 0, 0}, {3, 0, 0}, {3, 0.3f, 0},
                              {0, 0, 1}, {3, 0, 1}, {3, 0.3f, 1}};
  ramp.local_mesh.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 3, 5}, {0, 5, 2},
                               {1, 2, 5}, {1, 5, 4}, {0, 1, 4}, {0, 4, 3}};
  std::vector<scene::ObjectInput> objects;
  objects.push_back(std::move(ramp));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  auto floor = FloorMap::Build(*scene, 0.02f);
  ASSERT_TRUE(floor.ok()) << floor.status();
  EXPECT_NEAR((*floor)->HeightAt(1.5f, 0.5f), 0.15f, 0.01f);
  EXPECT_NEAR((*floor)->HeightAt(2.9f, 0.5f), 0.29f, 0.01f);
}

TEST(FloorMapTest, SceneWithoutFloorIsLevelAtItsBottom) {
  std::vector<scene::ObjectInput> objects;
  objects.push_back(Object("box", ObjectCategory::kObstacle, Vec3(0, 0.25f, 0), Vec3(1, 1, 1)));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  auto floor = FloorMap::Build(*scene);
  ASSERT_TRUE(floor.ok()) << floor.status();
  EXPECT_FLOAT_EQ((*floor)->HeightAt(0.5f, 0.5f), 0.25f);
  EXPECT_FLOAT_EQ((*floor)->HeightAt(-3.0f, 9.0f), 0.25f);
}

TEST(FloorMapTest, RefusesBadCellSizes) {
  std::vector<scene::ObjectInput> objects;
  objects.push_back(Object("floor", ObjectCategory::kFloor, Vec3(-1, -0.1f, -1), Vec3(1, 0, 1)));
  auto scene = Build(std::move(objects));
  ASSERT_NE(scene, nullptr);
  for (float bad : {0.0f, 0.005f, 2.0f, std::nanf("")}) {
    auto floor = FloorMap::Build(*scene, bad);
    ASSERT_FALSE(floor.ok());
    EXPECT_EQ(floor.status().code(), absl::StatusCode::kInvalidArgument);
    EXPECT_THAT(floor.status().message(), HasSubstr("cell_size"));
  }
}

}  // namespace
}  // namespace samp::motion
