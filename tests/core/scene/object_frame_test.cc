// FindObjectFrame on hand-built furniture: the frame comes from the world
// geometry (the back, the headboard, a wall behind), the same whether a
// rotation is in the pose or in the vertices; the pose only breaks ties.
#include "core/scene/object_frame.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gtest/gtest.h"
#include "tests/core/scene/test_meshes.h"

namespace samp::scene {
namespace {

using geometry::Rigid;

constexpr float kDegree = static_cast<float>(M_PI / 180.0);
constexpr float kYaws[] = {0.0f, 37.0f, 90.0f, 180.0f, 253.0f};

Rigid Yaw(float degrees, const Vec3& at = Vec3(0.7f, 0, -1.3f)) {
  return geometry::YawTranslation(degrees * kDegree, at);
}

TriangleMesh Placed(const TriangleMesh& local, const Rigid& where) {
  Eigen::Affine3f t = Eigen::Affine3f::Identity();
  t.matrix() = where.matrix();
  return Transformed(local, t);
}

// The frame of `local` placed at `where`, with the client's pose `pose`
// (`where` itself: the rotation in the transform; identity: in the
// vertices).
ObjectFrame FrameOf(const TriangleMesh& local, ObjectCategory category, const Rigid& where,
                    const Rigid& pose, absl::Span<const NearbyMesh> nearby = {}) {
  const TriangleMesh world = Placed(local, where);
  ObjectFrameInput input;
  input.world_mesh = &world;
  input.category = category;
  input.pose = pose;
  input.nearby = nearby;
  return FindObjectFrame(input);
}

Vec3 Forward(const ObjectFrame& frame) { return frame.box_to_world.linear().col(2); }

float AngleBetween(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f));
}

struct Piece {
  const char* name;
  ObjectCategory category;
  TriangleMesh mesh;
};

std::vector<Piece> FurnitureWithBacks() {
  return {{"sofa", ObjectCategory::kSofa, testing::BoxSofa()},
          {"chair", ObjectCategory::kChair, testing::BoxChair()},
          {"bed", ObjectCategory::kBed, testing::BoxBed()},
          {"corner sofa", ObjectCategory::kLShapedSofa, testing::CornerSofa()}};
}

TEST(ObjectFrameTest, FrontOfFurnitureWithABackIsFoundAtAnyYawWhereverTheRotationIs) {
  for (const Piece& piece : FurnitureWithBacks()) {
    const geometry::Aabb local = piece.mesh.Bounds();
    for (float degrees : kYaws) {
      const Rigid where = Yaw(degrees);
      for (bool in_vertices : {false, true}) {
        SCOPED_TRACE(std::string(piece.name) + " at " + std::to_string(degrees) +
                     (in_vertices ? " deg, rotation in the vertices" : " deg, in the pose"));
        const ObjectFrame frame =
            FrameOf(piece.mesh, piece.category, where, in_vertices ? Rigid::Identity() : where);
        EXPECT_LT(AngleBetween(Forward(frame), where.linear() * Vec3::UnitZ()), 0.1f * kDegree)
            << Forward(frame).transpose();
        EXPECT_TRUE(frame.box_to_world.linear().isUnitary(1e-5f));
        EXPECT_GT(frame.box_to_world.linear().determinant(), 0.0f);
        EXPECT_TRUE(frame.half_extents.isApprox(0.5f * local.Size(), 1e-4f))
            << frame.half_extents.transpose();
        EXPECT_LT((frame.box_to_world.translation() - where * local.Centre()).norm(), 1e-4f);
        EXPECT_NE(frame.axes_from, AxesFrom::kPose);
        EXPECT_NE(frame.front_from, FrontFrom::kPose);
      }
    }
  }
}

TEST(ObjectFrameTest, CornerSofaWhoseBacksAreEquallyHighFacesAcrossItsLongBack) {
  // Both backs rise as high and run their whole side: the long one (along
  // x) is the back, as the catalog's corner sofas have it.
  const ObjectFrame frame = FrameOf(testing::CornerSofa(), ObjectCategory::kLShapedSofa,
                                    Rigid::Identity(), Rigid::Identity());
  EXPECT_LT(AngleBetween(Forward(frame), Vec3::UnitZ()), 0.1f * kDegree);
  EXPECT_EQ(frame.front_from, FrontFrom::kShape);
}

TEST(ObjectFrameTest, BacklessSquareStoolTakesTheSideNearestThePoseAsItsFront) {
  const Rigid where = Yaw(53.0f);
  const ObjectFrame by_pose = FrameOf(testing::BoxStool(), ObjectCategory::kStool, where, where);
  EXPECT_NE(by_pose.axes_from, AxesFrom::kPose);
  EXPECT_EQ(by_pose.front_from, FrontFrom::kPose);
  EXPECT_LT(AngleBetween(Forward(by_pose), where.linear() * Vec3::UnitZ()), 0.1f * kDegree);
  // The same geometry sent with an identity pose: another of its four
  // sides, the one nearest world +Z; every call gives the same.
  const ObjectFrame by_vertices =
      FrameOf(testing::BoxStool(), ObjectCategory::kStool, where, Rigid::Identity());
  EXPECT_LT(AngleBetween(Forward(by_vertices), Yaw(-37.0f).linear() * Vec3::UnitZ()),
            0.1f * kDegree)
      << Forward(by_vertices).transpose();
  EXPECT_TRUE(by_vertices.box_to_world.isApprox(
      FrameOf(testing::BoxStool(), ObjectCategory::kStool, where, Rigid::Identity()).box_to_world));
}

TEST(ObjectFrameTest, RoundBacklessStoolTakesThePosesAxes) {
  for (float degrees : {0.0f, 37.0f, 253.0f}) {
    SCOPED_TRACE(degrees);
    const Rigid where = Yaw(degrees);
    const ObjectFrame frame = FrameOf(testing::RoundStool(), ObjectCategory::kStool, where, where);
    EXPECT_EQ(frame.axes_from, AxesFrom::kPose);
    EXPECT_EQ(frame.front_from, FrontFrom::kPose);
    EXPECT_LT(AngleBetween(Forward(frame), where.linear() * Vec3::UnitZ()), 0.1f * kDegree);
  }
}

TEST(ObjectFrameTest, RoundChairTakesItsAxesFromItsBack) {
  // A round seat with a round post for a back at +x: the footprint and the
  // faces leave the axes open, the back decides them.
  TriangleMesh chair = testing::RoundStool();
  chair.Append(Placed(testing::Prism(0.03f, 0.45f, 0.9f, 12),
                      geometry::YawTranslation(0, Vec3(0.12f, 0, 0))));
  for (float degrees : {0.0f, 37.0f, 253.0f}) {
    SCOPED_TRACE(degrees);
    const Rigid where = Yaw(degrees);
    const ObjectFrame frame = FrameOf(chair, ObjectCategory::kChair, where, Rigid::Identity());
    EXPECT_EQ(frame.axes_from, AxesFrom::kBack);
    EXPECT_LT(AngleBetween(Forward(frame), where.linear() * -Vec3::UnitX()), 0.5f * kDegree)
        << Forward(frame).transpose();
  }
}

TEST(ObjectFrameTest, BacklessStoolFacesAwayFromAWallRightBehindIt) {
  // A wall 5 cm beyond the stool's +x side; the pose would say +z.
  const TriangleMesh wall = BoxMesh(Vec3(0.23f, 0, -2), Vec3(0.33f, 2.6f, 2));
  const NearbyMesh nearby[] = {{&wall, wall.Bounds()}};
  const ObjectFrame frame = FrameOf(testing::BoxStool(), ObjectCategory::kStool, Rigid::Identity(),
                                    Rigid::Identity(), nearby);
  EXPECT_EQ(frame.front_from, FrontFrom::kGeometry);
  EXPECT_LT(AngleBetween(Forward(frame), -Vec3::UnitX()), 0.1f * kDegree);
  // A table there (0.75 m high) is no wall: the pose decides again.
  const TriangleMesh table = BoxMesh(Vec3(0.23f, 0, -0.5f), Vec3(1.0f, 0.75f, 0.5f));
  const NearbyMesh low[] = {{&table, table.Bounds()}};
  EXPECT_EQ(FrameOf(testing::BoxStool(), ObjectCategory::kStool, Rigid::Identity(),
                    Rigid::Identity(), low)
                .front_from,
            FrontFrom::kPose);
}

TEST(ObjectFrameTest, WallBehindASofaArmDoesNotTurnTheSofa) {
  const TriangleMesh wall = BoxMesh(Vec3(1.2f, 0, -2), Vec3(1.3f, 2.6f, 2));
  const NearbyMesh nearby[] = {{&wall, wall.Bounds()}};
  const ObjectFrame frame = FrameOf(testing::BoxSofa(), ObjectCategory::kSofa, Rigid::Identity(),
                                    Rigid::Identity(), nearby);
  EXPECT_LT(AngleBetween(Forward(frame), Vec3::UnitZ()), 0.1f * kDegree);
}

TEST(ObjectFrameTest, BacklessBenchFacesAcrossItsLength) {
  for (float degrees : {0.0f, 37.0f, 180.0f, 253.0f}) {
    SCOPED_TRACE(degrees);
    const Rigid where = Yaw(degrees);
    const ObjectFrame frame = FrameOf(testing::BoxBench(), ObjectCategory::kBench, where, where);
    EXPECT_LT(AngleBetween(Forward(frame), where.linear() * Vec3::UnitZ()), 0.1f * kDegree);
    EXPECT_NEAR(frame.half_extents.x(), 0.8f, 1e-4f);
    // Turned in its vertices, it still faces across its length.
    const ObjectFrame turned =
        FrameOf(testing::BoxBench(), ObjectCategory::kBench, where, Rigid::Identity());
    EXPECT_NEAR(std::fabs(Forward(turned).dot(where.linear() * Vec3::UnitZ())), 1.0f, 1e-4f);
  }
}

TEST(ObjectFrameTest, BedWithEqualEndsLiesAlongItsLength) {
  for (float degrees : {0.0f, 90.0f, 253.0f}) {
    SCOPED_TRACE(degrees);
    const Rigid where = Yaw(degrees);
    const ObjectFrame frame =
        FrameOf(testing::PlainBed(), ObjectCategory::kBed, where, Rigid::Identity());
    EXPECT_NEAR(std::fabs(Forward(frame).dot(where.linear() * Vec3::UnitZ())), 1.0f, 1e-4f);
    EXPECT_NEAR(frame.half_extents.z(), 1.05f, 1e-4f);
  }
}

TEST(ObjectFrameTest, MirroredPlacementOfASymmetricSofaGetsTheSameFrame) {
  // The sofa is symmetric in x, so mirrored in its z and turned 180 degrees
  // it is the same world geometry.
  const TriangleMesh sofa = testing::BoxSofa();
  const Rigid where = Yaw(37.0f);
  const ObjectFrame reference = FrameOf(sofa, ObjectCategory::kSofa, where, where);
  Eigen::Affine3f mirror = Eigen::Affine3f::Identity();
  mirror.linear() = Eigen::Vector3f(1, 1, -1).asDiagonal();
  const Rigid turned = Yaw(217.0f);
  const ObjectFrame mirrored =
      FrameOf(Transformed(sofa, mirror), ObjectCategory::kSofa, turned, turned);
  EXPECT_TRUE(mirrored.box_to_world.isApprox(reference.box_to_world, 1e-5f));
  EXPECT_TRUE(mirrored.half_extents.isApprox(reference.half_extents, 1e-5f));
}

TEST(ObjectFrameTest, VertexAndTriangleOrderDoNotMatter) {
  TriangleMesh sofa = testing::BoxSofa();
  const Rigid where = Yaw(253.0f);
  const ObjectFrame reference = FrameOf(sofa, ObjectCategory::kSofa, where, where);
  std::reverse(sofa.triangles.begin(), sofa.triangles.end());
  for (auto& t : sofa.triangles) std::swap(t[1], t[2]);
  const ObjectFrame shuffled = FrameOf(sofa, ObjectCategory::kSofa, where, where);
  EXPECT_TRUE(shuffled.box_to_world.isApprox(reference.box_to_world, 1e-6f));
}

}  // namespace
}  // namespace samp::scene
