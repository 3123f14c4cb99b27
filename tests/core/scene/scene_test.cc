#include "core/scene/scene.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "core/scene/mesh_import.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

using testing::Box;
using ::testing::HasSubstr;

constexpr float kCell = 0.05f;

ObjectInput Object(std::string id, ObjectCategory category, TriangleMesh mesh,
                   geometry::Rigid pose = geometry::Rigid::Identity()) {
  ObjectInput in;
  in.id = std::move(id);
  in.category = category;
  in.local_mesh = std::move(mesh);
  in.pose = pose;
  return in;
}

// A 1 m cube resting on y = 0, centred on x and z.
TriangleMesh Cube() { return Box(Vec3(-0.5f, 0, -0.5f), Vec3(0.5f, 1, 0.5f)); }

std::unique_ptr<const Scene> BuildOrDie(std::vector<ObjectInput> objects) {
  auto scene = Scene::Build(std::move(objects), {});
  EXPECT_TRUE(scene.ok()) << scene.status();
  return scene.ok() ? *std::move(scene) : nullptr;
}

TEST(SceneTest, PenetrationDepthAtTheCentreOfAUnitCubeIsHalfAMetre) {
  const auto scene = BuildOrDie({Object("box", ObjectCategory::kObstacle, Cube(),
                                        geometry::YawTranslation(0.3f, Vec3(2, 0, 1)))});
  ASSERT_NE(scene, nullptr);
  EXPECT_NEAR(scene->PenetrationDepth(Vec3(2, 0.5f, 1)), 0.5f, kCell);
  EXPECT_NEAR(scene->SurfaceDistance(Vec3(2, 0.5f, 1)), 0.5f, 1e-5f);
  EXPECT_EQ(scene->PenetrationDepth(Vec3(2, 1.5f, 1)), 0.0f);
  EXPECT_EQ(scene->PenetrationDepth(Vec3(4, 0.5f, 1)), 0.0f);
  EXPECT_NEAR(scene->SurfaceDistance(Vec3(2, 1.5f, 1)), 0.5f, 1e-5f);
}

TEST(SceneTest, FloorTakesNoPartInOccupancyDistanceOrPenetration) {
  const TriangleMesh slab = Box(Vec3(-5, -0.2f, -5), Vec3(5, 0, 5));
  const auto floor_only = BuildOrDie({Object("floor", ObjectCategory::kFloor, slab)});
  ASSERT_NE(floor_only, nullptr);
  EXPECT_EQ(floor_only->occupancy().cell_count(), 0u);
  EXPECT_EQ(floor_only->PenetrationDepth(Vec3(0, -0.1f, 0)), 0.0f);
  EXPECT_EQ(floor_only->SurfaceDistance(Vec3(0, 0.5f, 0)), geometry::kInfinity);
  EXPECT_EQ(floor_only->triangle_count(), 12u);

  const auto room = BuildOrDie({Object("floor", ObjectCategory::kFloor, slab),
                                Object("box", ObjectCategory::kObstacle, Cube())});
  ASSERT_NE(room, nullptr);
  // The floor's top is 1 m below this point, the cube's side 2.5 m away.
  EXPECT_NEAR(room->SurfaceDistance(Vec3(3, 1, 0)), 2.5f, 1e-5f);
  EXPECT_EQ(room->PenetrationDepth(Vec3(3, -0.1f, 0)), 0.0f);
  EXPECT_GT(room->PenetrationDepth(Vec3(0, 0.5f, 0)), 0.4f);
  // The occupancy field covers the cube, not the 10 m floor.
  EXPECT_LT(room->occupancy().dims().x() * kCell, 1.5f);
  EXPECT_TRUE(room->bounds().Contains(Vec3(-4.9f, -0.1f, 4.9f)));
}

TEST(SceneTest, InteractableObjectsGetAGridOverTheirOrientedBounds) {
  const geometry::Rigid pose = geometry::YawTranslation(M_PI / 2, Vec3(1, 0, 2));
  const auto scene =
      BuildOrDie({Object("chair", ObjectCategory::kChair, Cube(), pose),
                  Object("table", ObjectCategory::kTable, Box(Vec3(3, 0, 0), Vec3(4, 1, 1)))});
  ASSERT_NE(scene, nullptr);
  const SceneObject* chair = scene->FindObject("chair");
  ASSERT_NE(chair, nullptr);
  ASSERT_TRUE(chair->grid.has_value());
  EXPECT_FALSE(scene->FindObject("table")->grid.has_value());
  EXPECT_EQ(scene->FindObject("lamp"), nullptr);

  const InteractionGrid& grid = *chair->grid;
  EXPECT_TRUE(grid.box_to_world().translation().isApprox(Vec3(1, 0.5f, 2)));
  EXPECT_TRUE(grid.half_extents().isApprox(Vec3(0.5f, 0.5f, 0.5f)));
  // Cells deep inside the cube are solid; the occupancy is that of
  // OccupancyValue at the cell centre, so none can exceed 1 or drop below 0.
  EXPECT_EQ(grid.occupancy()[(4 * 8 + 4) * 8 + 4], 1.0f);
  EXPECT_EQ(grid.occupancy()[(3 * 8 + 3) * 8 + 3], 1.0f);
  for (float o : grid.occupancy()) {
    EXPECT_GE(o, 0.0f);
    EXPECT_LE(o, 1.0f);
  }
  // Outer cells sit 1/16 m inside the surface: solid (1) where the field
  // calls them inside, else 1 - 0.0625 / 0.125 = 0.5.
  const float corner = grid.occupancy()[0];
  EXPECT_TRUE(corner == 1.0f || std::abs(corner - 0.5f) < 1e-4f) << corner;
}

TEST(SceneTest, GridCellsOutsideTheObjectSeeOtherObjectsAndEmptySpace) {
  // A sofa with a box 0.5 m away: the grid is over the sofa's own bounds, so
  // the box only shows through the distance-based occupancy of the sofa's
  // cells (none: 0.5 m is more than a grid cell).
  TriangleMesh sofa = Box(Vec3(-1, 0, -0.5f), Vec3(1, 0.2f, 0.5f));  // seat
  sofa.Append(Box(Vec3(-1, 0.2f, 0.3f), Vec3(1, 0.9f, 0.5f)));       // back
  const auto scene =
      BuildOrDie({Object("sofa", ObjectCategory::kSofa, sofa),
                  Object("box", ObjectCategory::kObstacle, Box(Vec3(1.5f, 0, 0), Vec3(2, 1, 1)))});
  ASSERT_NE(scene, nullptr);
  const InteractionGrid& grid = *scene->FindObject("sofa")->grid;
  // The back is at +z, so the grid's frame faces -z (its k runs from the
  // back to the front). Cell (4, 7, 7): above the seat at its front edge:
  // free air more than one grid cell from any surface.
  EXPECT_TRUE(grid.box_to_world().linear().col(2).isApprox(-Vec3::UnitZ(), 1e-5f));
  const Vec3 c = grid.world_centres()[(4 * 8 + 7) * 8 + 7];
  ASSERT_GT(scene->SurfaceDistance(c), grid.cell_size().maxCoeff());
  EXPECT_EQ(grid.occupancy()[(4 * 8 + 7) * 8 + 7], 0.0f);
}

// How a client may send one piece of world geometry.
enum class Upload {
  kRotationInTransform,  // the catalog mesh and its placement as the pose
  kRotationInVertices,   // the placed vertices, an identity pose
  kZUpFile,              // a Z-up file with up_axis Z, converted as SetScene does
  kMirrored,             // mirrored in its local z, placed turned 180 degrees (the same
                         // world geometry for a piece symmetric in x)
};

ObjectInput Uploaded(std::string id, ObjectCategory category, const TriangleMesh& local,
                     const geometry::Rigid& where, Upload upload) {
  Eigen::Affine3f placement = Eigen::Affine3f::Identity();
  placement.matrix() = where.matrix();
  switch (upload) {
    case Upload::kRotationInTransform:
      return Object(std::move(id), category, local, where);
    case Upload::kRotationInVertices:
      return Object(std::move(id), category, Transformed(local, placement));
    case Upload::kZUpFile: {
      MeshPlacement z_up;
      z_up.up_axis = geometry::UpAxis::kZ;
      const TriangleMesh file = Transformed(local, LocalFromFile(z_up).inverse());
      return Object(std::move(id), category, Transformed(file, LocalFromFile(z_up)), where);
    }
    case Upload::kMirrored: {
      Eigen::Affine3f mirror = Eigen::Affine3f::Identity();
      mirror.linear() = Vec3(1, 1, -1).asDiagonal();
      geometry::Rigid turned = where;
      turned.rotate(Eigen::AngleAxisf(static_cast<float>(M_PI), Vec3::UnitY()));
      return Object(std::move(id), category, Transformed(local, mirror), turned);
    }
  }
  return Object(std::move(id), category, local, where);
}

TEST(SceneTest, GridsAreTheSameHoweverTheSameGeometryIsUploaded) {
  // A sofa (back to the north wall) and a bed (headboard to the east wall),
  // both turned off the axes.
  const geometry::Rigid sofa_at = geometry::YawTranslation(0.3f, Vec3(-1.0f, 0, -1.1f));
  const geometry::Rigid bed_at = geometry::YawTranslation(-1.4f, Vec3(1.4f, 0, 0.5f));
  auto build = [&](Upload upload) {
    std::vector<ObjectInput> objects;
    objects.push_back(
        Object("floor", ObjectCategory::kFloor, Box(Vec3(-4, -0.1f, -3), Vec3(4, 0, 3))));
    objects.push_back(
        Object("wall_north", ObjectCategory::kWall, Box(Vec3(-4, 0, -2.1f), Vec3(4, 2.6f, -2.0f))));
    objects.push_back(
        Object("wall_east", ObjectCategory::kWall, Box(Vec3(2.6f, 0, -3), Vec3(2.7f, 2.6f, 3))));
    objects.push_back(Uploaded("sofa", ObjectCategory::kSofa, testing::BoxSofa(), sofa_at, upload));
    objects.push_back(Uploaded("bed", ObjectCategory::kBed, testing::BoxBed(), bed_at, upload));
    return BuildOrDie(std::move(objects));
  };
  const auto reference = build(Upload::kRotationInTransform);
  ASSERT_NE(reference, nullptr);
  for (const auto& [id, at] : {std::pair{"sofa", sofa_at}, std::pair{"bed", bed_at}}) {
    const InteractionGrid& grid = *reference->FindObject(id)->grid;
    // The catalog frame turned by the placement: front +Z, the back -Z.
    EXPECT_TRUE(grid.box_to_world().linear().isApprox(at.linear(), 1e-5f)) << id;
  }
  for (Upload upload : {Upload::kRotationInVertices, Upload::kZUpFile, Upload::kMirrored}) {
    SCOPED_TRACE(static_cast<int>(upload));
    const auto scene = build(upload);
    ASSERT_NE(scene, nullptr);
    for (const char* id : {"sofa", "bed"}) {
      SCOPED_TRACE(id);
      const InteractionGrid& want = *reference->FindObject(id)->grid;
      const InteractionGrid& got = *scene->FindObject(id)->grid;
      float centre_error = 0.0f, occupancy_error = 0.0f;
      for (int c = 0; c < InteractionGrid::kCells; ++c) {
        centre_error =
            std::max(centre_error, (got.world_centres()[c] - want.world_centres()[c]).norm());
        occupancy_error =
            std::max(occupancy_error, std::fabs(got.occupancy()[c] - want.occupancy()[c]));
      }
      EXPECT_LT(centre_error, 1e-4f);
      EXPECT_LT(occupancy_error, 1e-3f);
      EXPECT_TRUE(got.half_extents().isApprox(want.half_extents(), 1e-5f));
    }
  }
}

TEST(SceneTest, KeepsRepairReportsAndBounds) {
  TriangleMesh mesh = Cube();
  mesh.triangles.push_back(mesh.triangles[0]);
  const auto scene = BuildOrDie(
      {Object("box", ObjectCategory::kObstacle, mesh, geometry::YawTranslation(0, Vec3(0, 0, 3)))});
  ASSERT_NE(scene, nullptr);
  const SceneObject& box = scene->objects()[0];
  EXPECT_EQ(box.repair.duplicate_faces, 1u);
  EXPECT_EQ(box.world_mesh.triangles.size(), 12u);
  EXPECT_TRUE(box.local_bounds.min.isApprox(Vec3(-0.5f, 0, -0.5f)));
  EXPECT_TRUE(box.world_bounds.min.isApprox(Vec3(-0.5f, 0, 2.5f)));
  EXPECT_GT(scene->MemoryBytes(), scene->occupancy().MemoryBytes() + 8 * sizeof(Vec3));
}

TEST(SceneTest, RejectsBadIdsNamingTheObject) {
  auto build = [](std::vector<std::string> ids) {
    std::vector<ObjectInput> objects;
    for (std::string& id : ids) objects.push_back(Object(id, ObjectCategory::kObstacle, Cube()));
    return Scene::Build(std::move(objects), {}).status();
  };
  EXPECT_THAT(build({"sofa", "sofa"}).message(), HasSubstr("objects[1] 'sofa': id is used"));
  EXPECT_THAT(build({"a", ""}).message(), HasSubstr("objects[1]: id is empty"));
  EXPECT_THAT(build({"bad id"}).message(), HasSubstr("objects[0]: id may only contain"));
  EXPECT_THAT(build({std::string(129, 'x')}).message(), HasSubstr("at most 128"));
  EXPECT_TRUE(build({std::string(128, 'x'), "a.b-c_D9"}).ok());
  EXPECT_EQ(build({"sofa", "sofa"}).code(), absl::StatusCode::kInvalidArgument);
}

TEST(SceneTest, RejectsNonFiniteOrNonRigidPoses) {
  geometry::Rigid pose = geometry::Rigid::Identity();
  pose.translation().y() = NAN;
  auto status = Scene::Build({Object("box", ObjectCategory::kObstacle, Cube(), pose)}, {}).status();
  EXPECT_THAT(status.message(), HasSubstr("objects[0] 'box': pose is not finite"));
  pose = geometry::Rigid::Identity();
  pose.linear() *= 3.0f;
  status = Scene::Build({Object("box", ObjectCategory::kObstacle, Cube(), pose)}, {}).status();
  EXPECT_THAT(status.message(), HasSubstr("not a rotation"));
}

TEST(SceneTest, NamesTheObjectWhoseMeshIsEmptyOrDegenerate) {
  TriangleMesh flat;
  flat.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  flat.triangles = {{0, 1, 2}};
  auto status = Scene::Build({Object("ok", ObjectCategory::kObstacle, Cube()),
                              Object("flat", ObjectCategory::kObstacle, flat)},
                             {})
                    .status();
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("objects[1] 'flat': all 1 triangles are degenerate"));
  status = Scene::Build({Object("empty", ObjectCategory::kObstacle, {})}, {}).status();
  EXPECT_THAT(status.message(), HasSubstr("objects[0] 'empty': the mesh has no triangles"));
  status = Scene::Build({Object("odd", static_cast<ObjectCategory>(99), Cube())}, {}).status();
  EXPECT_THAT(status.message(), HasSubstr("objects[0] 'odd': category"));
}

TEST(SceneTest, EnforcesLimits) {
  SceneBuildOptions options;
  options.max_total_triangles = 20;
  auto status = Scene::Build({Object("a", ObjectCategory::kObstacle, Cube()),
                              Object("b", ObjectCategory::kObstacle, Cube())},
                             options)
                    .status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("objects[1] 'b'"));
  options = {};
  options.max_occupancy_cells = 1000;
  status = Scene::Build({Object("a", ObjectCategory::kObstacle, Cube())}, options).status();
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  options = {};
  options.occupancy_cell_size = 0.001f;
  status = Scene::Build({Object("a", ObjectCategory::kObstacle, Cube())}, options).status();
  EXPECT_THAT(status.message(), HasSubstr("occupancy_cell_size"));
}

TEST(SceneTest, ConcurrentQueriesAgreeWithSerialOnes) {
  const auto scene =
      BuildOrDie({Object("box", ObjectCategory::kObstacle, Cube()),
                  Object("bed", ObjectCategory::kBed, Box(Vec3(2, 0, 0), Vec3(4, 0.5f, 1.5f)))});
  ASSERT_NE(scene, nullptr);
  std::vector<Vec3> points;
  for (int i = 0; i < 400; ++i) {
    points.emplace_back(-1 + 0.0125f * i, 0.3f + 0.001f * i, 0.5f - 0.002f * i);
  }
  std::vector<float> expected;
  for (const Vec3& p : points) {
    expected.push_back(scene->SurfaceDistance(p) + 10 * scene->PenetrationDepth(p));
  }
  std::vector<std::vector<float>> got(4);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      for (const Vec3& p : points) {
        got[t].push_back(scene->SurfaceDistance(p) + 10 * scene->PenetrationDepth(p));
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (const auto& g : got) EXPECT_EQ(g, expected);
}

TEST(SceneTest, AnEmptySceneIsValid) {
  const auto scene = BuildOrDie({});
  ASSERT_NE(scene, nullptr);
  EXPECT_EQ(scene->triangle_count(), 0u);
  EXPECT_EQ(scene->PenetrationDepth(Vec3::Zero()), 0.0f);
  EXPECT_TRUE(scene->bounds().Empty());
}

}  // namespace
}  // namespace samp::scene
