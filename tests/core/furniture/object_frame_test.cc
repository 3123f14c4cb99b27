// scene::FindObjectFrame on every seat and bed of Debian's CC0 library: the
// frame found from the geometry is the catalog's (front +Z, backs and
// headboards toward -Z), which the shipped GoalNet and MotionNet were
// trained in, at any yaw (docs/furniture.md, "Frames and the front").
#include "core/scene/object_frame.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "gtest/gtest.h"

namespace samp::furniture {
namespace {

using geometry::Vec3;
using scene::AxesFrom;
using scene::FrontFrom;

constexpr float kDegree = static_cast<float>(M_PI / 180.0);

const char* AxesName(AxesFrom from) {
  switch (from) {
    case AxesFrom::kFootprint:
      return "footprint";
    case AxesFrom::kFaceNormals:
      return "normals";
    case AxesFrom::kBack:
      return "back";
    case AxesFrom::kPose:
      return "pose";
  }
  return "?";
}

const char* FrontName(FrontFrom from) {
  switch (from) {
    case FrontFrom::kGeometry:
      return "geometry";
    case FrontFrom::kShape:
      return "shape";
    case FrontFrom::kPose:
      return "pose";
  }
  return "?";
}

float AngleBetween(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f));
}

scene::ObjectFrame FrameOf(const scene::TriangleMesh& local, const geometry::Rigid& vertices,
                           const geometry::Rigid& pose, scene::ObjectCategory category) {
  Eigen::Affine3f placement = Eigen::Affine3f::Identity();
  placement.matrix() = vertices.matrix();
  const scene::TriangleMesh world = scene::Transformed(local, placement);
  scene::ObjectFrameInput input;
  input.world_mesh = &world;
  input.category = category;
  input.pose = pose;
  return scene::FindObjectFrame(input);
}

// Each piece alone at yaws 0, 37, 90, 180 and 253 degrees, the rotation in
// the pose (as the studio places them) and, for the pieces whose geometry
// decides, also in the vertices with an identity pose (the same frame).
TEST(Cc0ObjectFrameTest, EverySeatAndBedGetsTheCatalogFrameAtAnyYaw) {
  if (!std::ifstream(std::string(kDefaultCc0Library)).good()) {
    GTEST_SKIP() << kDefaultCc0Library << " is missing (Debian package sweethome3d-furniture)";
  }
  absl::StatusOr<std::unique_ptr<Catalog>> catalog = Catalog::Open(std::string(kDefaultCc0Library));
  ASSERT_TRUE(catalog.ok()) << catalog.status();
  int pieces = 0;
  float worst = 0.0f, worst_extent = 0.0f, worst_centre = 0.0f;
  std::set<std::string> by_tie_rule;
  for (const CatalogEntry& entry : (*catalog)->entries()) {
    const scene::ObjectCategory category = CategoriseEntry(entry);
    if (!scene::IsInteractable(category) || !ExclusionReason(entry).empty()) continue;
    absl::StatusOr<scene::TriangleMesh> mesh = (*catalog)->LoadModel(entry);
    ASSERT_TRUE(mesh.ok()) << entry.short_id << ": " << mesh.status();
    ++pieces;
    const Vec3 half(entry.width / 2, entry.height / 2, entry.depth / 2);
    float piece_worst = 0.0f;
    scene::ObjectFrame at37;
    for (float degrees : {0.0f, 37.0f, 90.0f, 180.0f, 253.0f}) {
      SCOPED_TRACE(entry.short_id + " at " + std::to_string(static_cast<int>(degrees)) + " deg");
      const geometry::Rigid pose = geometry::YawTranslation(degrees * kDegree, Vec3(1.5f, 0, -2));
      const scene::ObjectFrame frame = FrameOf(*mesh, pose, pose, category);
      const float error =
          AngleBetween(frame.box_to_world.linear().col(2), pose.linear() * Vec3::UnitZ());
      EXPECT_LT(error, 3.0f * kDegree);
      piece_worst = std::max(piece_worst, error);
      const float extent_error = (frame.half_extents - half).cwiseAbs().maxCoeff();
      EXPECT_LT(extent_error, 0.01f)
          << frame.half_extents.transpose() << " vs the catalog's " << half.transpose();
      const float centre_error =
          (frame.box_to_world.translation() - pose * Vec3(0, half.y(), 0)).norm();
      EXPECT_LT(centre_error, 0.015f);
      worst_extent = std::max(worst_extent, extent_error);
      worst_centre = std::max(worst_centre, centre_error);
      if (degrees == 37.0f) at37 = frame;
      if (frame.axes_from == AxesFrom::kPose || frame.front_from == FrontFrom::kPose) {
        by_tie_rule.insert(entry.short_id);
        continue;
      }
      const scene::ObjectFrame in_vertices =
          FrameOf(*mesh, pose, geometry::Rigid::Identity(), category);
      EXPECT_LT(AngleBetween(in_vertices.box_to_world.linear().col(2),
                             frame.box_to_world.linear().col(2)),
                0.5f * kDegree);
      EXPECT_LT((in_vertices.box_to_world.translation() - frame.box_to_world.translation()).norm(),
                0.005f);
    }
    worst = std::max(worst, piece_worst);
    std::printf("%-17s axes from %-9s front from %-8s worst forward error %.2f deg\n",
                entry.short_id.c_str(), AxesName(at37.axes_from), FrontName(at37.front_from),
                piece_worst / kDegree);
  }
  EXPECT_EQ(pieces, 30);
  std::printf(
      "worst over all pieces and yaws: forward %.2f deg, half extent %.1f mm, centre %.1f mm\n",
      worst / kDegree, worst_extent * 1e3f, worst_centre * 1e3f);
  // The genuinely ambiguous pieces, whose geometry is the same seen from two
  // or four sides: backless benches (a long side, which of the two the pose
  // says), a square stool with rungs all round and a folding camp stool.
  // Their frame follows the pose (the tie rule), so the studio's data, which
  // places them by pose, agrees; uploaded with the rotation in the vertices
  // they get another of their symmetric frames.
  EXPECT_EQ(by_tie_rule, (std::set<std::string>{"bench", "foldingChair", "pianoBench", "stool2"}));
}

}  // namespace
}  // namespace samp::furniture
