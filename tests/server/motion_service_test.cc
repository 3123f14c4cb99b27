// MotionService through a real in-process server and a real channel.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

// The crate of BoxRoom, seen from above.
constexpr float kCrateX0 = -1, kCrateX1 = 1, kCrateZ0 = -2, kCrateZ1 = 2;

// Smallest horizontal distance from the polyline to the crate's footprint
// (0 if it passes through). Sampled finely enough for the sizes used here.
float CrateClearance(const samp::v1::PlanPathResponse& path) {
  float clearance = std::numeric_limits<float>::infinity();
  constexpr int kSamples = 200;
  for (int i = 1; i < path.waypoints_size(); ++i) {
    const samp::v1::Vec3& a = path.waypoints(i - 1);
    const samp::v1::Vec3& b = path.waypoints(i);
    for (int k = 0; k <= kSamples; ++k) {
      const float t = static_cast<float>(k) / kSamples;
      const float x = a.x() + t * (b.x() - a.x());
      const float z = a.z() + t * (b.z() - a.z());
      const float dx = std::max({kCrateX0 - x, 0.0f, x - kCrateX1});
      const float dz = std::max({kCrateZ0 - z, 0.0f, z - kCrateZ1});
      clearance = std::min(clearance, std::hypot(dx, dz));
    }
  }
  return clearance;
}

float HorizontalDistance(const samp::v1::Vec3& a, const samp::v1::Vec3& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

// ---------------------------------------------------------------- SetScene

using SetSceneTest = ServerTest;

TEST_F(SetSceneTest, ReturnsContentIdAndSummaryForBoxRoom) {
  samp::v1::SetSceneResponse response;
  const grpc::Status status = SetScene(BoxRoom(), &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  EXPECT_THAT(response.scene_id(), StartsWith("sc_"));
  EXPECT_EQ(response.scene_id().size(), 3u + 32u);
  EXPECT_FALSE(response.already_present());
  ASSERT_EQ(response.repairs_size(), 2);
  EXPECT_EQ(response.repairs(0).object_id(), "floor");
  EXPECT_EQ(response.repairs(1).object_id(), "crate");
  EXPECT_EQ(response.repairs(1).input_triangles(), 12u);
  EXPECT_EQ(response.triangle_count(), 24u);
  EXPECT_NEAR(response.bounds_min().x(), -5, 1e-4);
  EXPECT_NEAR(response.bounds_min().y(), -0.1, 1e-4);
  EXPECT_NEAR(response.bounds_max().y(), 1, 1e-4);
  EXPECT_NEAR(response.bounds_max().z(), 5, 1e-4);
  EXPECT_EQ(response.interactable_objects(), 0u);
  EXPECT_GT(response.build_seconds(), 0);
}

TEST_F(SetSceneTest, SameSceneTwiceGetsSameIdAndIsAlreadyPresent) {
  samp::v1::SetSceneResponse first, second;
  ASSERT_TRUE(SetScene(BoxRoom(), &first).ok());
  ASSERT_TRUE(SetScene(BoxRoom(), &second).ok());
  EXPECT_EQ(first.scene_id(), second.scene_id());
  EXPECT_FALSE(first.already_present());
  EXPECT_TRUE(second.already_present());
  EXPECT_EQ(second.build_seconds(), 0);
  EXPECT_EQ(second.triangle_count(), first.triangle_count());
  EXPECT_EQ(second.repairs_size(), first.repairs_size());
}

TEST_F(SetSceneTest, DifferentScenesGetDifferentIds) {
  samp::v1::SetSceneRequest moved = BoxRoom();
  moved.mutable_objects(1)->mutable_transform()->mutable_translation()->set_x(0.5f);
  samp::v1::SetSceneResponse a, b;
  ASSERT_TRUE(SetScene(BoxRoom(), &a).ok());
  ASSERT_TRUE(SetScene(moved, &b).ok());
  EXPECT_NE(a.scene_id(), b.scene_id());
  EXPECT_FALSE(b.already_present());
  EXPECT_NEAR(b.bounds_max().x(), 5, 1e-4);
}

TEST_F(SetSceneTest, ImportsMeshFilesAndCountsInteractableObjects) {
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::SceneObject* chair = request.add_objects();
  chair->set_id("chair.1");
  chair->set_category(samp::v1::OBJECT_CATEGORY_CHAIR);
  // A centimetre, Z-up file: 50 x 50 x 45 cm, placed at (3, 0, -3).
  chair->mutable_mesh()->set_unit_scale(0.01f);
  chair->mutable_mesh()->set_up_axis(samp::v1::UP_AXIS_Z);
  chair->mutable_mesh()->mutable_file()->set_format(samp::v1::MESH_FORMAT_OBJ);
  chair->mutable_mesh()->mutable_file()->set_data(BoxObj(-25, -25, 0, 25, 25, 45));
  *chair->mutable_transform()->mutable_translation() = V(3, 0, -3);

  samp::v1::SetSceneResponse response;
  const grpc::Status status = SetScene(request, &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  EXPECT_EQ(response.interactable_objects(), 1u);
  EXPECT_EQ(response.triangle_count(), 36u);
  // The chair's Z-up 45 cm became 0.45 m of +Y; nothing else is that tall
  // except the crate (1 m), so the bounds stay those of BoxRoom.
  EXPECT_NEAR(response.bounds_max().y(), 1, 1e-4);
}

TEST_F(SetSceneTest, IdenticalConcurrentUploadsShareOneBuild) {
  samp::v1::SetSceneRequest request = BoxRoomWithEnclosure();
  constexpr int kClients = 4;
  std::vector<samp::v1::SetSceneResponse> responses(kClients);
  std::vector<grpc::Status> statuses(kClients);
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i) {
    clients.emplace_back([&, i] { statuses[i] = SetScene(request, &responses[i]); });
  }
  for (std::thread& t : clients) t.join();
  int built = 0;
  for (int i = 0; i < kClients; ++i) {
    ASSERT_TRUE(statuses[i].ok()) << Describe(statuses[i]);
    EXPECT_EQ(responses[i].scene_id(), responses[0].scene_id());
    if (!responses[i].already_present()) ++built;
  }
  EXPECT_EQ(built, 1);
}

// Bad input: each answers INVALID_ARGUMENT naming the field, and the server
// keeps serving.

struct BadFile {
  std::string name;
  samp::v1::MeshFormat format;
  std::string bytes;
};

class MalformedFileTest : public ServerTest, public ::testing::WithParamInterface<BadFile> {};

TEST_P(MalformedFileTest, IsInvalidArgumentNamingTheObjectsFileData) {
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::MeshFile* file = request.mutable_objects(1)->mutable_mesh()->mutable_file();
  file->set_format(GetParam().format);
  file->set_data(GetParam().bytes);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].mesh.file.data");
  ExpectStillServes();
}

INSTANTIATE_TEST_SUITE_P(
    Formats, MalformedFileTest,
    ::testing::Values(
        BadFile{"ObjShortVertex", samp::v1::MESH_FORMAT_OBJ, "v 1 2\nv 0 0 0\nf 1 2 3 \n"},
        BadFile{"ObjIndexOutOfRange", samp::v1::MESH_FORMAT_OBJ,
                "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"},
        BadFile{"PlyTruncated", samp::v1::MESH_FORMAT_PLY,
                "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_header\n1\n"},
        BadFile{"OffTruncated", samp::v1::MESH_FORMAT_OFF, "OFF\n3 1 0\n0 0 0\n1 0 0\n"},
        BadFile{"GlbTruncatedHeader", samp::v1::MESH_FORMAT_GLB,
                std::string("glTF\x02\x00\x00\x00\xff\xff", 10)},
        BadFile{"GlbEmpty", samp::v1::MESH_FORMAT_GLB, ""}),
    [](const ::testing::TestParamInfo<BadFile>& info) { return info.param.name; });

TEST_F(SetSceneTest, NaNVertexIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_mesh()->mutable_triangles()->set_positions(4, kNaN);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].mesh.triangles");
  ExpectStillServes();
}

TEST_F(SetSceneTest, InfiniteVertexIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(0)->mutable_mesh()->mutable_triangles()->set_positions(0, -kInf);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[0].mesh.triangles");
  ExpectStillServes();
}

TEST_F(SetSceneTest, InfiniteTranslationIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_transform()->mutable_translation()->set_x(kInf);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].transform.translation.x");
  ExpectStillServes();
}

TEST_F(SetSceneTest, NaNRotationIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_transform()->mutable_rotation()->set_w(kNaN);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].transform.rotation.w");
  ExpectStillServes();
}

TEST_F(SetSceneTest, IndexOutOfRangeIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_mesh()->mutable_triangles()->set_indices(5, 8);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].mesh.triangles");
  ExpectStillServes();
}

TEST_F(SetSceneTest, PositionsNotInTriplesIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_mesh()->mutable_triangles()->add_positions(1);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].mesh.triangles.positions");
  ExpectStillServes();
}

TEST_F(SetSceneTest, EmptyMeshIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->mutable_mesh()->mutable_triangles()->Clear();
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "objects[1].mesh");
  ExpectStillServes();
}

TEST_F(SetSceneTest, MissingMeshIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->clear_mesh();
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "objects[1].mesh");
  ExpectStillServes();
}

TEST_F(SetSceneTest, UnspecifiedCategoryIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->set_category(samp::v1::OBJECT_CATEGORY_UNSPECIFIED);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[1].category");
  ExpectStillServes();
}

TEST_F(SetSceneTest, ZeroScaleComponentIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  *request.mutable_objects(0)->mutable_transform()->mutable_scale() = V(1, 0, 1);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects[0].transform.scale.y: must be finite and > 0");
  ExpectStillServes();
}

TEST_F(SetSceneTest, DuplicateObjectIdIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->set_id("floor");
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "objects[1].id");
  ExpectStillServes();
}

TEST_F(SetSceneTest, BadObjectIdIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.mutable_objects(1)->set_id("my crate");
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "objects[1].id");
  ExpectStillServes();
}

TEST_F(SetSceneTest, EmptySceneIsInvalidArgument) {
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(samp::v1::SetSceneRequest(), &response), grpc::StatusCode::INVALID_ARGUMENT,
              "objects");
  ExpectStillServes();
}

TEST_F(SetSceneTest, BadOccupancyCellSizeIsInvalidArgument) {
  samp::v1::SetSceneRequest request = BoxRoom();
  request.set_occupancy_cell_size(-0.1f);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "occupancy_cell_size");
  ExpectStillServes();
}

// Limits: RESOURCE_EXHAUSTED, and the server keeps serving.

TEST_F(SetSceneTest, TooManyObjectsIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_objects = 2;
  StartServer(config);
  samp::v1::SetSceneRequest request = BoxRoom();
  *request.add_objects() =
      BoxObject("crate2", samp::v1::OBJECT_CATEGORY_OBSTACLE, 2, 0, 2, 3, 1, 3);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "objects: 3 objects");
  ExpectStillServes();
}

TEST_F(SetSceneTest, TooManyInlineTrianglesIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_scene_triangles = 30;  // BoxRoom has 24
  StartServer(config);
  samp::v1::SetSceneRequest request = BoxRoom();
  *request.add_objects() =
      BoxObject("crate2", samp::v1::OBJECT_CATEGORY_OBSTACLE, 2, 0, 2, 3, 1, 3);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::RESOURCE_EXHAUSTED, "triangles");
  ExpectStillServes();
}

TEST_F(SetSceneTest, TooManyFileTrianglesIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_object_triangles = 12;
  config.limits.max_scene_triangles = 30;  // known only after the import
  StartServer(config);
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::SceneObject* extra = request.add_objects();
  extra->set_id("crate2");
  extra->set_category(samp::v1::OBJECT_CATEGORY_OBSTACLE);
  extra->mutable_mesh()->mutable_file()->set_format(samp::v1::MESH_FORMAT_OBJ);
  extra->mutable_mesh()->mutable_file()->set_data(BoxObj(2, 0, 2, 3, 1, 3));
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::RESOURCE_EXHAUSTED, "triangles");
  ExpectStillServes();
}

TEST_F(SetSceneTest, OversizedFileIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_file_bytes = 64;
  StartServer(config);
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::MeshFile* file = request.mutable_objects(1)->mutable_mesh()->mutable_file();
  file->set_format(samp::v1::MESH_FORMAT_OBJ);
  file->set_data(BoxObj(-1, 0, -2, 1, 1, 2));
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(request, &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "objects[1].mesh.file.data");
  ExpectStillServes();
}

TEST_F(SetSceneTest, OversizedMessageIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_message_bytes = 4096;
  StartServer(config);
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::MeshFile* file = request.mutable_objects(1)->mutable_mesh()->mutable_file();
  file->set_format(samp::v1::MESH_FORMAT_OBJ);
  file->set_data(std::string(8192, '#'));
  samp::v1::SetSceneResponse response;
  EXPECT_EQ(SetScene(request, &response).error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  ExpectStillServes();
}

TEST_F(SetSceneTest, SceneLargerThanTheStoreIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.scene_store_bytes = 1024;
  StartServer(config);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(BoxRoom(), &response), grpc::StatusCode::RESOURCE_EXHAUSTED, "scene store");
  // Still serving: the next request is answered (and the scene is absent).
  samp::v1::PlanPathResponse path;
  EXPECT_EQ(PlanPath(PathRequest("sc_00", V(0, 0, 0), V(1, 0, 1)), &path).error_code(),
            grpc::StatusCode::NOT_FOUND);
}

TEST_F(SetSceneTest, ClientsGivingUpMidBuildLeaveTheServerHealthy) {
  // One worker and eight distinct uploads with a 1 ms deadline: some calls
  // are cancelled while queued, some while building, some answer late.
  ServerConfig config = TestConfig();
  config.worker_threads = 1;
  StartServer(config);
  constexpr int kUploads = 8;
  std::vector<grpc::Status> statuses(kUploads);
  std::vector<std::thread> clients;
  for (int i = 0; i < kUploads; ++i) {
    clients.emplace_back([&, i] {
      samp::v1::SetSceneRequest request = BoxRoomWithEnclosure();
      request.mutable_objects(1)->mutable_transform()->mutable_translation()->set_x(0.01f * i);
      grpc::ClientContext context;
      context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(1));
      samp::v1::SetSceneResponse response;
      statuses[i] = stub_->SetScene(&context, request, &response);
    });
  }
  for (std::thread& t : clients) t.join();
  for (const grpc::Status& status : statuses) {
    EXPECT_THAT(status.error_code(),
                ::testing::AnyOf(grpc::StatusCode::OK, grpc::StatusCode::DEADLINE_EXCEEDED))
        << Describe(status);
  }
  ExpectStillServes();
}

// ---------------------------------------------------------------- PlanPath

using PlanPathTest = ServerTest;

TEST_F(PlanPathTest, GoesAroundTheObstacle) {
  const samp::v1::Vec3 start = V(-3, 0, 0), goal = V(3, 0, 0);
  samp::v1::PlanPathResponse response;
  const grpc::Status status = PlanPath(PathRequest(BoxRoomId(), start, goal), &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  EXPECT_FALSE(response.partial());
  ASSERT_GE(response.waypoints_size(), 3);
  EXPECT_LT(HorizontalDistance(response.waypoints(0), start), 0.1f);
  EXPECT_LT(HorizontalDistance(response.waypoints(response.waypoints_size() - 1), goal), 0.1f);
  EXPECT_LT(response.goal_distance(), 0.1f);

  float length = 0;
  for (int i = 1; i < response.waypoints_size(); ++i) {
    const samp::v1::Vec3& a = response.waypoints(i - 1);
    const samp::v1::Vec3& b = response.waypoints(i);
    length += std::sqrt((a.x() - b.x()) * (a.x() - b.x()) + (a.y() - b.y()) * (a.y() - b.y()) +
                        (a.z() - b.z()) * (a.z() - b.z()));
  }
  // Recast erodes the floor by the radius in voxels of radius / 3 and
  // simplifies contours by about one voxel: a bit less than the radius.
  EXPECT_GT(CrateClearance(response), 0.25f - 0.1f) << response.ShortDebugString();
  EXPECT_NEAR(response.length(), length, 1e-3f * length);
  // Around the 4 m deep crate: longer than the 6 m straight line.
  EXPECT_GT(response.length(), 7.0f);
}

TEST_F(PlanPathTest, EnclosedGoalGivesPartialPathNotError) {
  samp::v1::SetSceneResponse scene;
  ASSERT_TRUE(SetScene(BoxRoomWithEnclosure(), &scene).ok());
  samp::v1::PlanPathResponse response;
  const grpc::Status status =
      PlanPath(PathRequest(scene.scene_id(), V(-3, 0, 0), V(3.5f, 0, 3.5f)), &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  EXPECT_TRUE(response.partial());
  EXPECT_GT(response.goal_distance(), 0.2f);
  EXPECT_GE(response.waypoints_size(), 2);
  ExpectStillServes();
}

TEST_F(PlanPathTest, UnknownSceneIsNotFound) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest("sc_0123456789abcdef0123456789abcdef", V(0, 0, 0), V(1, 0, 1)),
                       &response),
              grpc::StatusCode::NOT_FOUND, "scene_id");
  // A huge id is not echoed back whole.
  const grpc::Status status =
      PlanPath(PathRequest(std::string(100000, 'x'), V(0, 0, 0), V(1, 0, 1)), &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_LT(status.error_message().size(), 300u);
  ExpectStillServes();
}

TEST_F(PlanPathTest, MissingSceneIdIsInvalidArgument) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest("", V(0, 0, 0), V(1, 0, 1)), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "scene_id");
  ExpectStillServes();
}

TEST_F(PlanPathTest, StartOutsideTheSceneIsInvalidArgument) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest(BoxRoomId(), V(40, 0, 0), V(3, 0, 0)), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "start");
  ExpectStillServes();
}

TEST_F(PlanPathTest, GoalOutsideTheSceneIsInvalidArgument) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, -40)), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "goal");
  ExpectStillServes();
}

TEST_F(PlanPathTest, NaNStartIsInvalidArgument) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest(BoxRoomId(), V(kNaN, 0, 0), V(3, 0, 0)), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "start.x");
  ExpectStillServes();
}

TEST_F(PlanPathTest, InfiniteGoalIsInvalidArgument) {
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, kInf)), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "goal.z");
  ExpectStillServes();
}

TEST_F(PlanPathTest, AgentOutOfRangeIsInvalidArgument) {
  samp::v1::PlanPathRequest request = PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, 0));
  request.mutable_agent()->set_radius(5);
  samp::v1::PlanPathResponse response;
  EXPECT_CODE(PlanPath(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "agent.radius");
  ExpectStillServes();
}

TEST_F(PlanPathTest, WiderAgentGetsItsOwnNavmeshAndKeepsFurtherAway) {
  samp::v1::PlanPathRequest request = PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, 0));
  request.mutable_agent()->set_radius(0.6f);
  // First on the pool (navmesh built), then inline (navmesh cached): same
  // answer both times.
  samp::v1::PlanPathResponse first, second;
  const grpc::Status status = PlanPath(request, &first);
  ASSERT_TRUE(status.ok()) << Describe(status);
  ASSERT_TRUE(PlanPath(request, &second).ok());
  EXPECT_EQ(first.SerializeAsString(), second.SerializeAsString());
  EXPECT_FALSE(first.partial());
  // Further than the default agent (0.25 m) could keep.
  EXPECT_GT(CrateClearance(first), 0.6f - 0.2f) << first.ShortDebugString();
}

TEST_F(PlanPathTest, TooManyAgentSizesIsResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_agent_variants = 2;  // the default agent and one more
  StartServer(config);
  samp::v1::PlanPathRequest request = PathRequest(BoxRoomId(), V(-3, 0, 0), V(3, 0, 0));
  samp::v1::PlanPathResponse response;
  request.mutable_agent()->set_radius(0.3f);
  ASSERT_TRUE(PlanPath(request, &response).ok());
  request.mutable_agent()->set_radius(0.4f);
  EXPECT_CODE(PlanPath(request, &response), grpc::StatusCode::RESOURCE_EXHAUSTED, "agent");
  ExpectStillServes();
}

using ConcurrencyTest = ServerTest;

TEST_F(ConcurrencyTest, ClientsUploadingAndPlanningAtOnceAllSucceed) {
  constexpr int kClients = 4;
  constexpr int kPathsEach = 20;
  const std::string shared_id = BoxRoomId();
  std::atomic<int> failures{0};
  std::vector<std::thread> clients;
  for (int c = 0; c < kClients; ++c) {
    clients.emplace_back([&, c] {
      // Each client uploads its own scene (the crate moved) and plans in it
      // and in the shared one, alternating.
      samp::v1::SetSceneRequest mine = BoxRoom();
      mine.mutable_objects(1)->mutable_transform()->mutable_translation()->set_z(0.1f * c);
      samp::v1::SetSceneResponse scene;
      grpc::Status status = SetScene(mine, &scene);
      if (!status.ok()) {
        ADD_FAILURE() << Describe(status);
        ++failures;
        return;
      }
      for (int i = 0; i < kPathsEach; ++i) {
        const std::string& id = (i % 2 == 0) ? scene.scene_id() : shared_id;
        samp::v1::PlanPathResponse path;
        status = PlanPath(PathRequest(id, V(-3, 0, 0.1f * i - 1), V(3, 0, 0)), &path);
        if (!status.ok() || path.partial()) {
          ADD_FAILURE() << Describe(status) << " partial=" << path.partial();
          ++failures;
        }
      }
    });
  }
  for (std::thread& t : clients) t.join();
  EXPECT_EQ(failures.load(), 0);
}

}  // namespace
}  // namespace samp::server::testing
