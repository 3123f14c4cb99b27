#include "core/scene/interaction_grid.h"

#include <cmath>
#include <cstring>
#include <vector>

#include "core/model/dataset.h"
#include "gtest/gtest.h"

namespace samp::scene {
namespace {

constexpr float kEps = 1e-5f;

// A 0.8 x 0.4 x 1.6 m box centred at (1, 0.5, 2), turned 90 degrees about +Y
// (local +x points along world -z, local +z along world +x).
geometry::Rigid BoxPose() { return geometry::YawTranslation(M_PI / 2, Vec3(1, 0.5f, 2)); }
const Vec3 kHalf(0.4f, 0.2f, 0.8f);

std::array<float, InteractionGrid::kCells> Ramp() {
  std::array<float, InteractionGrid::kCells> occupancy;
  for (int c = 0; c < InteractionGrid::kCells; ++c) occupancy[c] = c / 512.0f;
  return occupancy;
}

Vec3 Centre(const std::vector<float>& out, int i, int j, int k) {
  const int o = 4 * ((i * 8 + j) * 8 + k);
  return Vec3(out[o], out[o + 1], out[o + 2]);
}

TEST(InteractionGridTest, CellSizeIsTheBoxSplitIntoEight) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  EXPECT_TRUE(grid.cell_size().isApprox(Vec3(0.1f, 0.05f, 0.2f)));
}

TEST(InteractionGridTest, QueryInTheWorldFrameGivesWorldCentres) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  std::vector<float> out(InteractionGrid::kSize);
  grid.Query(geometry::Rigid::Identity(), absl::MakeSpan(out));
  // Cell (0, 0, 0): local (-0.35, -0.175, -0.7). Turned: world offset
  // (local z, local y, -local x) = (-0.7, -0.175, 0.35).
  EXPECT_LT((Centre(out, 0, 0, 0) - Vec3(0.3f, 0.325f, 2.35f)).norm(), kEps);
  // Cell (7, 3, 5): local (0.35, -0.025, 0.3) -> offset (0.3, -0.025, -0.35).
  EXPECT_LT((Centre(out, 7, 3, 5) - Vec3(1.3f, 0.475f, 1.65f)).norm(), kEps);
}

TEST(InteractionGridTest, QueryExpressesCentresInARotatedTranslatedFrame) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  std::vector<float> out(InteractionGrid::kSize);
  // A character root at (0.3, 0, 2.35) facing world -x (turned -90 degrees):
  // its +z (forward) is world -x, its +x is world +z.
  grid.Query(geometry::YawTranslation(-M_PI / 2, Vec3(0.3f, 0, 2.35f)), absl::MakeSpan(out));
  // Cell (0,0,0) sits 0.325 m above the root.
  EXPECT_LT((Centre(out, 0, 0, 0) - Vec3(0, 0.325f, 0)).norm(), kEps);
  // Cell (7,3,5) is at world (1.3, 0.475, 1.65): 1 m along world +x (behind
  // the root: local -z) and 0.7 m along world -z (local -x).
  EXPECT_LT((Centre(out, 7, 3, 5) - Vec3(-0.7f, 0.475f, -1.0f)).norm(), kEps);
}

TEST(InteractionGridTest, QueryInTheBoxFrameGivesLocalCentres) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  std::vector<float> out(InteractionGrid::kSize);
  grid.Query(grid.box_to_world(), absl::MakeSpan(out));
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      for (int k = 0; k < 8; ++k) {
        const Vec3 expected =
            -kHalf + Vec3(i + 0.5f, j + 0.5f, k + 0.5f).cwiseProduct(grid.cell_size());
        EXPECT_LT((Centre(out, i, j, k) - expected).norm(), kEps) << i << " " << j << " " << k;
      }
    }
  }
}

TEST(InteractionGridTest, QueryCopiesTheOccupancyOfEachCell) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  std::vector<float> out(InteractionGrid::kSize);
  grid.Query(geometry::Rigid::Identity(), absl::MakeSpan(out));
  for (int c = 0; c < InteractionGrid::kCells; ++c) EXPECT_EQ(out[4 * c + 3], c / 512.0f);
}

// The MotionNet dataset stores a grid once in world coordinates and
// rebuilds each frame's I with model::ExpressGrid: the same bits as Query
// (docs/datasets.md), so storing it that way loses nothing.
TEST(InteractionGridTest, TheDatasetsRebuildGivesQuerysBits) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  // The grid in world coordinates as the studio stores it (Query in the
  // identity frame), which is the world centres exactly.
  std::vector<float> world(InteractionGrid::kSize);
  grid.Query(geometry::Rigid::Identity(), absl::MakeSpan(world));
  for (int c = 0; c < InteractionGrid::kCells; ++c) {
    ASSERT_EQ(std::memcmp(&world[4 * c], grid.world_centres()[c].data(), 3 * sizeof(float)), 0);
  }
  std::vector<float> queried(InteractionGrid::kSize), rebuilt(InteractionGrid::kSize);
  for (int k = 0; k < 50; ++k) {
    const geometry::Rigid root = geometry::YawTranslation(
        0.37f * static_cast<float>(k), Vec3(0.11f * k - 2.0f, 0.0f, 1.3f - 0.07f * k));
    grid.Query(root, absl::MakeSpan(queried));
    model::ExpressGrid(world, root, absl::MakeSpan(rebuilt));
    EXPECT_EQ(std::memcmp(queried.data(), rebuilt.data(), queried.size() * sizeof(float)), 0)
        << "root " << k;
  }
}

TEST(InteractionGridDeathTest, QueryAbortsOnAWrongOutputSize) {
  const InteractionGrid grid(BoxPose(), kHalf, Ramp());
  std::vector<float> out(InteractionGrid::kSize - 1);
  EXPECT_DEATH(grid.Query(geometry::Rigid::Identity(), absl::MakeSpan(out)), "");
}

}  // namespace
}  // namespace samp::scene
