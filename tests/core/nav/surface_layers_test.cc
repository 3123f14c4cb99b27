#include "core/nav/surface_layers.h"

#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/nav/nav_test_support.h"

namespace samp::nav {
namespace {

using testing::AddBox;
using ::testing::HasSubstr;

constexpr float kCell = 0.1f;

// `slabs` closed floor slabs of side `side` m stacked `gap` m apart.
NavInput StackedSlabs(int slabs, float side, float gap = 0.3f) {
  NavInput input;
  for (int i = 0; i < slabs; ++i) {
    const float y = gap * static_cast<float>(i);
    AddBox({0, y - 0.05f, 0}, {side, y, side}, &input.walkable);
  }
  input.bounds = input.walkable.Bounds();
  return input;
}

std::string Msg(const absl::Status& status) { return std::string(status.message()); }

TEST(SurfaceLayersTest, AFloorSlabIsTwoSurfacesOverEveryColumn) {
  const SurfaceLayers layers = EstimateSurfaceLayers(StackedSlabs(1, 32), kCell);
  EXPECT_NEAR(layers.max_layers, 2.0, 0.01);                    // its top and bottom
  EXPECT_NEAR(layers.layer_work / (320.0 * 320.0), 4.0, 0.05);  // 2 squared a column
}

TEST(SurfaceLayersTest, GrowsWithTheSquareOfTheStackAndLinearlyWithTheArea) {
  const double one = EstimateSurfaceLayers(StackedSlabs(1, 32), kCell).layer_work;
  EXPECT_NEAR(EstimateSurfaceLayers(StackedSlabs(10, 32), kCell).layer_work / one, 100.0, 1.0);
  EXPECT_NEAR(EstimateSurfaceLayers(StackedSlabs(1, 64), kCell).layer_work / one, 4.0, 0.1);
}

TEST(SurfaceLayersTest, AFineMeshCountsAsTheSurfaceItIs) {
  // A 10 x 10 m sheet of 2 cm triangles (500,000 of them, far finer than
  // the 10 cm columns): one surface, like one big triangle pair.
  NavInput fine;
  constexpr int kN = 500;
  for (int j = 0; j <= kN; ++j) {
    for (int i = 0; i <= kN; ++i) fine.walkable.vertices.push_back({0.02f * i, 0, 0.02f * j});
  }
  for (uint32_t j = 0; j < kN; ++j) {
    for (uint32_t i = 0; i < kN; ++i) {
      const uint32_t v = j * (kN + 1) + i;
      fine.walkable.triangles.push_back({v, v + kN + 1, v + 1});
      fine.walkable.triangles.push_back({v + 1, v + kN + 1, v + kN + 2});
    }
  }
  fine.bounds = fine.walkable.Bounds();
  const SurfaceLayers layers = EstimateSurfaceLayers(fine, kCell);
  EXPECT_NEAR(layers.max_layers, 1.0, 0.01);
  EXPECT_NEAR(layers.layer_work / (100.0 * 100.0), 1.0, 0.02);
}

TEST(SurfaceLayersTest, ALongThinTriangleCountsWhereItLies) {
  // 50 slivers along the diagonal of a 100 m square, stacked: deep along
  // the line, nothing elsewhere (over the whole box they would be a trace).
  NavInput input;
  for (int i = 0; i < 50; ++i) {
    const float y = 0.3f * static_cast<float>(i);
    const uint32_t base = static_cast<uint32_t>(input.walkable.vertices.size());
    input.walkable.vertices.push_back({0, y, 0});
    input.walkable.vertices.push_back({100, y, 100});
    input.walkable.vertices.push_back({100, y, 99});
    input.walkable.triangles.push_back({base, base + 1, base + 2});
  }
  input.bounds = input.walkable.Bounds();
  EXPECT_GT(EstimateSurfaceLayers(input, kCell).max_layers, 5.0);
}

NavBuildOptions Options() {
  NavBuildOptions options;
  options.cell_size = kCell;
  return options;
}

TEST(NavMeshLayeredWorkTest, RefusesStackedSlabsBeforeRasterisingThem) {
  NavBuildOptions options = Options();
  options.max_layer_work = 4e6;
  // One 40 m slab: 160,000 columns of 2 spans, 0.64 M units; ten: 64 M.
  EXPECT_TRUE(NavMesh::Build(StackedSlabs(1, 40), AgentParams(), options).ok());
  auto refused = NavMesh::Build(StackedSlabs(10, 40), AgentParams(), options);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(refused.status()), HasSubstr("surfaces stacked up to 20 deep"));
  EXPECT_THAT(Msg(refused.status()), HasSubstr("options.max_layer_work"));
}

TEST(NavMeshLayeredWorkTest, CountsTinyStackedTrianglesTheEstimateCannotSee) {
  // 300 triangles of 1 cm stacked 10 cm apart (apart enough for Recast not
  // to merge their spans) over one spot of a 10 m floor: no area to speak
  // of, but 300 spans in a column (90,000 units).
  NavInput input;
  AddBox({0, -0.1f, 0}, {10, 0, 10}, &input.walkable);
  for (int i = 0; i < 300; ++i) {
    const float y = 0.5f + 0.1f * static_cast<float>(i);
    const uint32_t base = static_cast<uint32_t>(input.obstacles.vertices.size());
    input.obstacles.vertices.push_back({5, y, 5});
    input.obstacles.vertices.push_back({5.01f, y, 5});
    input.obstacles.vertices.push_back({5, y, 5.01f});
    input.obstacles.triangles.push_back({base, base + 1, base + 2});
  }
  input.bounds = input.walkable.Bounds();
  input.bounds.Extend(input.obstacles.Bounds());
  NavBuildOptions options = Options();
  options.max_layer_work = 100'000;  // the floor: 10,000 columns x 4
  ASSERT_LT(EstimateSurfaceLayers(input, kCell).layer_work, options.max_layer_work);
  auto refused = NavMesh::Build(input, AgentParams(), options);
  ASSERT_EQ(refused.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(refused.status()), HasSubstr("stacked up to 30"));  // 300 + the floor's 2
}

TEST(NavMeshLayeredWorkTest, SpansAndTimeAreBoundedWhileRasterising) {
  NavBuildOptions options = Options();
  options.max_spans = 10'000;  // the slab needs 2 x 160,000
  auto spans = NavMesh::Build(StackedSlabs(1, 40), AgentParams(), options);
  EXPECT_EQ(spans.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(spans.status()), HasSubstr("options.max_spans"));
  options = Options();
  options.max_seconds = 1e-9;
  auto slow = NavMesh::Build(StackedSlabs(1, 40), AgentParams(), options);
  EXPECT_EQ(slow.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(slow.status()), HasSubstr("options.max_seconds"));
}

}  // namespace
}  // namespace samp::nav
