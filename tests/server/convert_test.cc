#include "server/convert.h"

#include <cmath>
#include <limits>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/test_scenes.h"

namespace samp::server {
namespace {

using ::testing::HasSubstr;
using testing::V;

samp::v1::Quaternion Q(float x, float y, float z, float w) {
  samp::v1::Quaternion q;
  q.set_x(x);
  q.set_y(y);
  q.set_z(z);
  q.set_w(w);
  return q;
}

TEST(ToPlacementTest, UnsetRotationAndScaleAreIdentity) {
  absl::StatusOr<Placement> placement = ToPlacement(samp::v1::Transform(), "t");
  ASSERT_TRUE(placement.ok()) << placement.status();
  EXPECT_TRUE(placement->pose.matrix().isApprox(geometry::Rigid::Identity().matrix()));
  EXPECT_EQ(placement->scale, geometry::Vec3::Ones());
}

TEST(ToPlacementTest, NormalisesTheRotation) {
  samp::v1::Transform transform;
  // Twice the quarter turn about +Y.
  *transform.mutable_rotation() = Q(0, 2 * std::sin(M_PI / 4), 0, 2 * std::cos(M_PI / 4));
  *transform.mutable_translation() = V(1, 2, 3);
  absl::StatusOr<Placement> placement = ToPlacement(transform, "t");
  ASSERT_TRUE(placement.ok()) << placement.status();
  // +X turns to -Z, then moves by the translation.
  const geometry::Vec3 p = placement->pose * geometry::Vec3(1, 0, 0);
  EXPECT_TRUE(p.isApprox(geometry::Vec3(1, 2, 2), 1e-5f)) << p.transpose();
  EXPECT_NEAR(placement->pose.linear().determinant(), 1.0f, 1e-5f);
}

TEST(ToPlacementTest, TinyQuaternionIsRejected) {
  samp::v1::Transform transform;
  *transform.mutable_rotation() = Q(0, 1e-9f, 0, 0);
  absl::StatusOr<Placement> placement = ToPlacement(transform, "objects[3].transform");
  EXPECT_EQ(placement.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(placement.status().message(), HasSubstr("objects[3].transform.rotation"));
}

TEST(ToPlacementTest, EachScaleComponentMustBePositive) {
  samp::v1::Transform transform;
  *transform.mutable_scale() = V(2, 1, -1);
  absl::StatusOr<Placement> placement = ToPlacement(transform, "objects[0].transform");
  EXPECT_EQ(placement.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(placement.status().message(),
              HasSubstr("objects[0].transform.scale.z: must be finite and > 0, got -1"));
  *transform.mutable_scale() = V(2, 1, 0.5f);
  placement = ToPlacement(transform, "objects[0].transform");
  ASSERT_TRUE(placement.ok());
  EXPECT_EQ(placement->scale, geometry::Vec3(2, 1, 0.5f));
}

TEST(ToCategoryTest, UnspecifiedAndUnknownValuesAreRejected) {
  EXPECT_EQ(*ToCategory(samp::v1::OBJECT_CATEGORY_SOFA, "c"), scene::ObjectCategory::kSofa);
  EXPECT_EQ(*ToCategory(samp::v1::OBJECT_CATEGORY_L_SHAPED_SOFA, "c"),
            scene::ObjectCategory::kLShapedSofa);
  EXPECT_THAT(
      ToCategory(samp::v1::OBJECT_CATEGORY_UNSPECIFIED, "objects[1].category").status().message(),
      HasSubstr("objects[1].category: must be set"));
  EXPECT_EQ(ToCategory(static_cast<samp::v1::ObjectCategory>(99), "c").status().code(),
            absl::StatusCode::kInvalidArgument);
}

TEST(ToAgentTest, UnsetFieldsTakeDefaults) {
  absl::StatusOr<nav::AgentParams> agent = ToAgent(samp::v1::Agent());
  ASSERT_TRUE(agent.ok()) << agent.status();
  EXPECT_EQ(agent->radius, 0.25f);
  EXPECT_EQ(agent->height, 1.8f);
  samp::v1::Agent nan;
  nan.set_height(std::numeric_limits<float>::quiet_NaN());
  EXPECT_THAT(ToAgent(nan).status().message(), HasSubstr("agent.height"));
}

TEST(ToPathQueryTest, NamesTheBadPoint) {
  samp::v1::PlanPathRequest request;
  request.set_scene_id("sc_x");
  *request.mutable_goal() = V(0, std::numeric_limits<float>::infinity(), 0);
  EXPECT_THAT(ToPathQuery(request).status().message(), HasSubstr("goal.y: must be finite"));
}

TEST(ValidateSetSceneRequestTest, NamesTheFieldAndPicksTheCode) {
  RequestLimits limits;
  EXPECT_TRUE(ValidateSetSceneRequest(testing::BoxRoom(), limits).ok());

  samp::v1::SetSceneRequest bad_unit = testing::BoxRoom();
  bad_unit.mutable_objects(1)->mutable_mesh()->set_unit_scale(-0.01f);
  absl::Status status = ValidateSetSceneRequest(bad_unit, limits);
  EXPECT_EQ(status.code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(status.message(), HasSubstr("objects[1].mesh.unit_scale"));

  samp::v1::SetSceneRequest no_format = testing::BoxRoom();
  no_format.mutable_objects(0)->mutable_mesh()->mutable_file()->set_data("v 0 0 0\n");
  status = ValidateSetSceneRequest(no_format, limits);
  EXPECT_THAT(status.message(), HasSubstr("objects[0].mesh.file.format: must be set"));

  limits.max_object_triangles = 11;
  status = ValidateSetSceneRequest(testing::BoxRoom(), limits);
  EXPECT_EQ(status.code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(status.message(), HasSubstr("objects[0].mesh.triangles.indices: 12 triangles"));
}

TEST(ToSceneBuildInputTest, AppliesUnitScaleUpAxisAndScaleBeforeThePose) {
  samp::v1::SetSceneRequest request;
  samp::v1::SceneObject* object = request.add_objects();
  *object = testing::BoxObject("b", samp::v1::OBJECT_CATEGORY_OBSTACLE, 0, 0, 0, 100, 200, 300);
  object->mutable_mesh()->set_unit_scale(0.01f);             // cm -> m: 1 x 2 x 3
  object->mutable_mesh()->set_up_axis(samp::v1::UP_AXIS_Z);  // file z (3 m) becomes +y
  *object->mutable_transform()->mutable_scale() = V(2, 1, 1);
  *object->mutable_transform()->mutable_translation() = V(10, 0, 0);
  absl::StatusOr<SceneBuildInput> input = ToSceneBuildInput(request, RequestLimits());
  ASSERT_TRUE(input.ok()) << input.status();
  ASSERT_EQ(input->objects.size(), 1u);
  const geometry::Aabb local = input->objects[0].local_mesh.Bounds();
  EXPECT_TRUE(local.Size().isApprox(geometry::Vec3(2, 3, 2), 1e-4f)) << local.Size().transpose();
  EXPECT_TRUE(input->objects[0].pose.translation().isApprox(geometry::Vec3(10, 0, 0)));
  EXPECT_EQ(input->options.occupancy_cell_size, 0.05f);
}

TEST(ToSceneBuildInputTest, ImporterErrorsNameTheObjectField) {
  samp::v1::SetSceneRequest request = testing::BoxRoom();
  samp::v1::MeshFile* file = request.mutable_objects(1)->mutable_mesh()->mutable_file();
  file->set_format(samp::v1::MESH_FORMAT_PLY);
  file->set_data("not a ply file");
  absl::StatusOr<SceneBuildInput> input = ToSceneBuildInput(request, RequestLimits());
  EXPECT_EQ(input.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(input.status().message(), HasSubstr("objects[1].mesh.file.data: "));
}

TEST(ToGrpcStatusTest, KeepsCodeAndMessage) {
  EXPECT_TRUE(ToGrpcStatus(absl::OkStatus()).ok());
  const grpc::Status status = ToGrpcStatus(absl::ResourceExhaustedError("objects: too many"));
  EXPECT_EQ(status.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_EQ(status.error_message(), "objects: too many");
  EXPECT_EQ(ToGrpcStatus(absl::NotFoundError("x")).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(ToGrpcStatus(absl::InvalidArgumentError("x")).error_code(),
            grpc::StatusCode::INVALID_ARGUMENT);
}

}  // namespace
}  // namespace samp::server
