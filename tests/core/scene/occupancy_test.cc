#include "core/scene/occupancy.h"

#include <vector>

#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

using testing::Box;

constexpr float kCell = 0.05f;

absl::StatusOr<OccupancyField> Voxelize(const std::vector<TriangleMesh>& meshes,
                                        VoxelizeOptions options = {}) {
  std::vector<const TriangleMesh*> pointers;
  for (const TriangleMesh& m : meshes) pointers.push_back(&m);
  options.cell_size = kCell;
  return VoxelizeMeshes(pointers, options);
}

// The centre of the grid cell that contains `p`.
Vec3 CellCentre(const OccupancyField& field, const Vec3& p) {
  const Eigen::Vector3f g = ((p - field.origin()) / field.cell_size()).array().floor();
  return field.origin() + (g + Vec3::Constant(0.5f)) * field.cell_size();
}

TEST(OccupancyValueTest, IsOneInsideAndFallsLinearlyToZeroAtOneCell) {
  EXPECT_EQ(OccupancyValue(0.3f, true, 0.05f), 1.0f);
  EXPECT_EQ(OccupancyValue(0.0f, false, 0.05f), 1.0f);
  EXPECT_FLOAT_EQ(OccupancyValue(0.025f, false, 0.05f), 0.5f);
  EXPECT_EQ(OccupancyValue(0.05f, false, 0.05f), 0.0f);
  EXPECT_EQ(OccupancyValue(7.0f, false, 0.05f), 0.0f);
}

TEST(VoxelizeMeshesTest, UnitCubeIsSolidInsideAndFallsOffOutside) {
  const auto field = Voxelize({Box(Vec3(0, 0, 0), Vec3(1, 1, 1))});
  ASSERT_TRUE(field.ok()) << field.status();
  // Two cells of padding on each side of the 1 m cube.
  EXPECT_TRUE(field->origin().isApprox(Vec3::Constant(-2 * kCell)));

  const Vec3 centre = CellCentre(*field, Vec3(0.5f, 0.5f, 0.5f));
  EXPECT_TRUE(field->Inside(centre));
  EXPECT_FLOAT_EQ(field->Sample(centre), 1.0f);
  // A cell centre half a cell outside the x = 0 face.
  const Vec3 near = CellCentre(*field, Vec3(-0.01f, 0.51f, 0.51f));
  ASSERT_NEAR(near.x(), -kCell / 2, 1e-6f);
  EXPECT_FALSE(field->Inside(near));
  EXPECT_NEAR(field->Sample(near), 0.5f, 1e-4f);
  // One and a half cells out: zero.
  const Vec3 far = near - Vec3(kCell, 0, 0);
  EXPECT_NEAR(field->Sample(far), 0.0f, 1e-5f);
  EXPECT_EQ(field->Sample(Vec3(10, 10, 10)), 0.0f);
  EXPECT_FALSE(field->Inside(Vec3(10, 10, 10)));
  EXPECT_FALSE(field->Inside(Vec3(NAN, 0, 0)));
}

TEST(VoxelizeMeshesTest, EveryCellCentreDeepInsideIsInside) {
  const auto field = Voxelize({Box(Vec3(0, 0, 0), Vec3(1, 1, 1))});
  ASSERT_TRUE(field.ok()) << field.status();
  int inside = 0;
  for (int i = 0; i < field->dims().x(); ++i) {
    for (int j = 0; j < field->dims().y(); ++j) {
      for (int k = 0; k < field->dims().z(); ++k) {
        const Vec3 c = field->origin() + (Vec3(i, j, k) + Vec3::Constant(0.5f)) * kCell;
        const float to_surface =
            std::min((c - Vec3::Zero()).minCoeff(), (Vec3::Ones() - c).minCoeff());
        if (to_surface > kCell) {
          EXPECT_TRUE(field->InsideAt(i, j, k)) << i << " " << j << " " << k;
          EXPECT_EQ(field->At(i, j, k), 1.0f);
        }
        if (to_surface < 0) {
          EXPECT_FALSE(field->InsideAt(i, j, k));
        }
        inside += field->InsideAt(i, j, k);
      }
    }
  }
  // Interior cells: those whose centre is more than 0.87 cells inside.
  EXPECT_EQ(inside, 18 * 18 * 18);
}

TEST(VoxelizeMeshesTest, OpenMeshHasNoInterior) {
  TriangleMesh open = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  open.triangles.resize(10);  // drop the +z face
  const auto field = Voxelize({open});
  ASSERT_TRUE(field.ok()) << field.status();
  EXPECT_FALSE(field->Inside(Vec3(0.5f, 0.5f, 0.5f)));
  EXPECT_EQ(field->Sample(CellCentre(*field, Vec3(0.5f, 0.5f, 0.5f))), 0.0f);
}

TEST(VoxelizeMeshesTest, AirEnclosedOnlyByTwoSeparateMeshesIsNotSolid) {
  // Two open half boxes that together close a 1 m cube: inside/outside is
  // decided per mesh, so the enclosed air stays empty.
  const TriangleMesh box = Box(Vec3(0, 0, 0), Vec3(1, 1, 1));
  TriangleMesh a, b;
  a.vertices = b.vertices = box.vertices;
  for (size_t t = 0; t < 12; ++t) (t < 6 ? a : b).triangles.push_back(box.triangles[t]);
  const auto field = Voxelize({a, b});
  ASSERT_TRUE(field.ok()) << field.status();
  EXPECT_FALSE(field->Inside(Vec3(0.5f, 0.5f, 0.5f)));
  const auto whole = Voxelize({box});
  ASSERT_TRUE(whole.ok());
  EXPECT_TRUE(whole->Inside(Vec3(0.5f, 0.5f, 0.5f)));
}

TEST(VoxelizeMeshesTest, MergesObjectsByMaximum) {
  const auto field =
      Voxelize({Box(Vec3(0, 0, 0), Vec3(1, 1, 1)), Box(Vec3(2, 0, 0), Vec3(2.5f, 0.5f, 0.5f))});
  ASSERT_TRUE(field.ok()) << field.status();
  EXPECT_TRUE(field->Inside(Vec3(0.5f, 0.5f, 0.5f)));
  EXPECT_TRUE(field->Inside(Vec3(2.25f, 0.25f, 0.25f)));
  EXPECT_FALSE(field->Inside(Vec3(1.5f, 0.25f, 0.25f)));
  EXPECT_EQ(field->Sample(CellCentre(*field, Vec3(1.5f, 0.25f, 0.25f))), 0.0f);
}

TEST(VoxelizeMeshesTest, SlantedTriangleMarksTheCellsAlongIt) {
  // A large triangle in the plane x + y + z = 1; its bounding box is mostly
  // far from it, and the cells near the plane must still be found.
  TriangleMesh tri;
  tri.vertices = {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  tri.triangles = {{0, 1, 2}};
  const auto field = Voxelize({tri});
  ASSERT_TRUE(field.ok()) << field.status();
  const Vec3 on_plane = CellCentre(*field, Vec3(1, 1, 1) / 3.0f);
  const float d = std::abs(on_plane.sum() - 1.0f) / std::sqrt(3.0f);
  EXPECT_NEAR(field->Sample(on_plane), 1.0f - d / kCell, 1e-4f);
  EXPECT_EQ(field->Sample(CellCentre(*field, Vec3(0.1f, 0.1f, 0.1f))), 0.0f);
}

TEST(VoxelizeMeshesTest, EnforcesTheCellLimitBeforeAllocating) {
  VoxelizeOptions options;
  options.max_cells = 1000;
  const auto field = Voxelize({Box(Vec3(0, 0, 0), Vec3(1, 1, 1))}, options);
  ASSERT_FALSE(field.ok());
  EXPECT_EQ(field.status().code(), absl::StatusCode::kResourceExhausted);
  // 1 km at 5 cm would be 8e12 cells.
  const auto huge = Voxelize({Box(Vec3(0, 0, 0), Vec3(1000, 1000, 1000))});
  EXPECT_EQ(huge.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(VoxelizeMeshesTest, EnforcesTheWorkLimit) {
  VoxelizeOptions options;
  options.max_distance_evaluations = 100;
  const auto field = Voxelize({Box(Vec3(0, 0, 0), Vec3(1, 1, 1))}, options);
  ASSERT_FALSE(field.ok());
  EXPECT_EQ(field.status().code(), absl::StatusCode::kResourceExhausted);
}

TEST(VoxelizeMeshesTest, NoMeshesGiveAnEmptyField) {
  const auto field = Voxelize({});
  ASSERT_TRUE(field.ok());
  EXPECT_EQ(field->cell_count(), 0u);
  EXPECT_EQ(field->Sample(Vec3::Zero()), 0.0f);
  EXPECT_FALSE(field->Inside(Vec3::Zero()));
}

TEST(OccupancyFieldTest, SampleInterpolatesBetweenCellCentres) {
  const OccupancyField field(Vec3::Zero(), 1.0f, Eigen::Vector3i(2, 1, 1), {0.0f, 1.0f}, {0, 1});
  EXPECT_FLOAT_EQ(field.Sample(Vec3(0.5f, 0.5f, 0.5f)), 0.0f);
  EXPECT_FLOAT_EQ(field.Sample(Vec3(1.5f, 0.5f, 0.5f)), 1.0f);
  EXPECT_FLOAT_EQ(field.Sample(Vec3(1.0f, 0.5f, 0.5f)), 0.5f);
  // Half a cell beyond the last centre the missing neighbour counts as 0.
  EXPECT_FLOAT_EQ(field.Sample(Vec3(2.0f, 0.5f, 0.5f)), 0.5f);
  EXPECT_TRUE(field.Inside(Vec3(1.2f, 0.1f, 0.9f)));
  EXPECT_FALSE(field.Inside(Vec3(0.2f, 0.1f, 0.9f)));
  EXPECT_GE(field.MemoryBytes(), 2 * sizeof(float) + 2);
}

}  // namespace
}  // namespace samp::scene
