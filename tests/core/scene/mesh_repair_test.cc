#include "core/scene/mesh_repair.h"

#include <algorithm>
#include <set>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

using testing::Box;
using testing::FaceNormal;
using ::testing::HasSubstr;

// Every face of a closed mesh around `centre` points away from it.
void ExpectOutward(const TriangleMesh& mesh, const Vec3& centre) {
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& f = mesh.triangles[t];
    const Vec3 c = (mesh.vertices[f[0]] + mesh.vertices[f[1]] + mesh.vertices[f[2]]) / 3.0f;
    EXPECT_GT(FaceNormal(mesh, t).dot(c - centre), 0.0f) << "triangle " << t;
  }
}

// The unit box with each face using its own 4 vertices (24 in all), as
// exporters that split vertices per face normal write it.
TriangleMesh SplitBox() {
  const TriangleMesh box = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  TriangleMesh split;
  for (const auto& t : box.triangles) {
    const uint32_t base = static_cast<uint32_t>(split.vertices.size());
    for (uint32_t i : t) split.vertices.push_back(box.vertices[i]);
    split.triangles.push_back({base, base + 1, base + 2});
  }
  return split;
}

TEST(RepairMeshTest, WeldsVerticesWithinTheWeldDistance) {
  TriangleMesh mesh = SplitBox();
  // Move one copy of a corner by less than the weld distance.
  mesh.vertices[5] += Vec3(4e-6f, 0, 0);
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->mesh.vertices.size(), 8u);
  EXPECT_EQ(repaired->report.merged_vertices, 36u - 8u);
  EXPECT_EQ(repaired->report.output_triangles, 12u);
  EXPECT_TRUE(repaired->report.consistently_oriented);
}

TEST(RepairMeshTest, KeepsVerticesFartherApartThanTheWeldDistance) {
  TriangleMesh mesh = SplitBox();
  mesh.vertices[5] += Vec3(1e-3f, 0, 0);
  RepairOptions options;
  options.weld_distance = 1e-4f;
  const auto repaired = RepairMesh(mesh, options);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->mesh.vertices.size(), 9u);
  EXPECT_EQ(repaired->report.merged_vertices, 36u - 9u);
}

TEST(RepairMeshTest, ZeroWeldDistanceMergesOnlyIdenticalPositions) {
  TriangleMesh mesh = SplitBox();
  mesh.vertices[5] += Vec3(1e-6f, 0, 0);
  RepairOptions options;
  options.weld_distance = 0.0f;
  const auto repaired = RepairMesh(mesh, options);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->mesh.vertices.size(), 9u);
}

TEST(RepairMeshTest, CountsDegenerateDuplicateAndFlippedFaces) {
  TriangleMesh mesh = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(mesh.triangles[5][1], mesh.triangles[5][2]);  // flipped
  mesh.triangles.push_back(mesh.triangles[2]);            // duplicate
  mesh.triangles.push_back(
      {mesh.triangles[3][2], mesh.triangles[3][1], mesh.triangles[3][0]});  // duplicate, reversed
  mesh.triangles.push_back({0, 0, 1});                                      // repeated index
  mesh.vertices.emplace_back(0.5f, 0.0f, 0.0f);                             // on the edge 0-1
  mesh.triangles.push_back({0, 1, 8});                                      // zero area
  mesh.vertices.emplace_back(5.0f, 5.0f, 5.0f);                             // never used
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  const RepairReport& r = repaired->report;
  EXPECT_EQ(r.input_triangles, 16u);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(r.duplicate_faces, 2u);
  EXPECT_EQ(r.flipped_faces, 1u);
  EXPECT_EQ(r.merged_vertices, 0u);
  EXPECT_EQ(r.output_triangles, 12u);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_EQ(repaired->mesh.vertices.size(), 8u);  // the edge midpoint and (5,5,5) are gone
  ExpectOutward(repaired->mesh, Vec3(0.5f, 0.5f, 0.5f));
}

TEST(RepairMeshTest, FlipsTheMinorityEvenWhenTheFirstFaceIsTheFlippedOne) {
  TriangleMesh mesh = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  std::swap(mesh.triangles[0][1], mesh.triangles[0][2]);
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->report.flipped_faces, 1u);
  ExpectOutward(repaired->mesh, Vec3(0.5f, 0.5f, 0.5f));
}

TEST(RepairMeshTest, OrientsEachComponentOnItsOwn) {
  TriangleMesh mesh = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  TriangleMesh second = Box(Vec3(3, 0, 0), Vec3(4, 1, 1));
  for (size_t t = 0; t < 4; ++t) std::swap(second.triangles[t][1], second.triangles[t][2]);
  mesh.Append(second);
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->report.flipped_faces, 4u);
  EXPECT_TRUE(repaired->report.consistently_oriented);
}

TEST(RepairMeshTest, ReportsNonManifoldInputAsNotConsistentlyOriented) {
  // Three triangles on one edge (a "fin"): no manifold orientation exists.
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 0, 1)};
  mesh.triangles = {{0, 1, 2}, {0, 1, 3}, {0, 1, 4}};
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_FALSE(repaired->report.consistently_oriented);
  EXPECT_EQ(repaired->report.output_triangles, 3u);
  // CGAL splits the shared edge's vertices to make the pieces manifold.
  EXPECT_GT(repaired->mesh.vertices.size(), 5u);
}

TEST(RepairMeshTest, FailsWhenEveryFaceIsDegenerate) {
  TriangleMesh mesh;
  mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  mesh.triangles = {{0, 1, 2}, {0, 0, 1}};
  const auto repaired = RepairMesh(mesh);
  ASSERT_FALSE(repaired.ok());
  EXPECT_EQ(repaired.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(repaired.status().message(), HasSubstr("all 2 triangles are degenerate"));
}

TEST(RepairMeshTest, RejectsInvalidMeshesAndOptions) {
  TriangleMesh mesh = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  RepairOptions options;
  options.weld_distance = -1.0f;
  EXPECT_THAT(RepairMesh(mesh, options).status().message(), HasSubstr("weld_distance"));
  mesh.triangles[3][1] = 99;
  EXPECT_THAT(RepairMesh(mesh).status().message(), HasSubstr("triangles[3] index 99 >= 8"));
  EXPECT_THAT(RepairMesh(TriangleMesh{}).status().message(), HasSubstr("no triangles"));
}

TEST(RepairMeshTest, WeldsFarFromTheOriginWithoutOverflow) {
  TriangleMesh mesh = SplitBox();
  for (Vec3& v : mesh.vertices) v = v * 1e30f;
  const auto repaired = RepairMesh(mesh);
  ASSERT_TRUE(repaired.ok()) << repaired.status();
  EXPECT_EQ(repaired->mesh.vertices.size(), 8u);
}

}  // namespace
}  // namespace samp::scene
