// CreateSession, CloseSession, SampleGoals and StepFrames' request checks
// through a real in-process server and channel: every bad input gets its
// status code and a message naming the field; limits give
// RESOURCE_EXHAUSTED; idle sessions expire.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <thread>

#include "gmock/gmock.h"
#include "grpcpp/client_context.h"
#include "gtest/gtest.h"
#include "tests/server/demo_room.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

using SessionsTest = ServerTest;

samp::v1::CreateSessionRequest SessionRequest(const std::string& scene_id) {
  samp::v1::CreateSessionRequest request;
  request.set_scene_id(scene_id);
  *request.mutable_start_position() = V(-3, 0, 0);
  request.set_seed(7);
  return request;
}

samp::v1::StepFramesRequest Steps(const std::string& session_id, uint32_t budget) {
  samp::v1::StepFramesRequest request;
  request.set_session_id(session_id);
  request.set_frame_budget(budget);
  request.set_pacing(samp::v1::PACING_AS_FAST_AS_POSSIBLE);
  return request;
}

// ---- CreateSession ----------------------------------------------------------

TEST_F(SessionsTest, CreateSessionReturnsAnUnguessableId) {
  const std::string a = NewSession(BoxRoomId(), V(-3, 0, 0));
  const std::string b = NewSession(BoxRoomId(), V(-3, 0, 0));
  EXPECT_THAT(a, ::testing::StartsWith("se_"));
  EXPECT_EQ(a.size(), 35u);
  EXPECT_NE(a, b);
}

TEST_F(SessionsTest, CreateSessionInAnUnknownSceneIsNotFound) {
  samp::v1::CreateSessionResponse response;
  EXPECT_CODE(CreateSession(SessionRequest("sc_nope"), &response), grpc::StatusCode::NOT_FOUND,
              "scene_id");
}

TEST_F(SessionsTest, MalformedCreateSessionNamesTheField) {
  const std::string scene = BoxRoomId();
  samp::v1::CreateSessionResponse response;
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    request.clear_scene_id();
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT, "scene_id");
  }
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    request.mutable_start_position()->set_x(kNaN);
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
                "start_position.x");
  }
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    request.set_start_heading(kInf);
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
                "start_heading");
  }
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    request.set_latent_sigma(-1);
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
                "latent_sigma");
  }
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    request.mutable_agent()->set_radius(3);
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
                "agent.radius");
  }
  {
    samp::v1::CreateSessionRequest request = SessionRequest(scene);
    *request.mutable_start_position() = V(40, 0, 0);  // outside the 10 x 10 m room
    EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
                "start_position");
  }
}

// A start inside the crate (x, z in [-1, 1] x [-2, 2]) stands on the nearest
// navigable floor, and the response says where; one deeper than 1 m from
// any floor is refused naming the field.
TEST_F(SessionsTest, AStartInsideFurnitureIsMovedBesideItOrRefused) {
  samp::v1::CreateSessionRequest request = SessionRequest(BoxRoomId());
  *request.mutable_start_position() = V(0.8f, 0, 0.3f);
  samp::v1::CreateSessionResponse response;
  const grpc::Status status = CreateSession(request, &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  EXPECT_GE(response.start_position().x(), 1.0f + 0.2f) << "outside the crate, by the radius";
  EXPECT_NEAR(response.start_position().z(), 0.3f, 0.05f);
  EXPECT_NEAR(response.start_position().y(), 0.0f, 0.05f);
  const StreamResult result = StepFrames(Steps(response.session_id(), 1));
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  ASSERT_EQ(result.frames().size(), 1u);
  EXPECT_GE(result.frames()[0]->root().translation().x(), 1.15f);

  *request.mutable_start_position() = V(0, 0, 0);  // 1.25 m from the floor beside it
  EXPECT_CODE(CreateSession(request, &response), grpc::StatusCode::INVALID_ARGUMENT,
              "start_position");
}

TEST_F(SessionsTest, AStartOnTheFloorIsWhereTheCharacterStands) {
  samp::v1::CreateSessionRequest request = SessionRequest(BoxRoomId());
  *request.mutable_start_position() = V(-3, 0.7f, 1);
  samp::v1::CreateSessionResponse response;
  ASSERT_TRUE(CreateSession(request, &response).ok());
  EXPECT_NEAR(response.start_position().x(), -3.0f, 1e-4f);
  EXPECT_NEAR(response.start_position().y(), 0.0f, 1e-4f);  // the floor's height
  EXPECT_NEAR(response.start_position().z(), 1.0f, 1e-4f);
}

TEST_F(SessionsTest, ANewAgentSizeBuildsItsWorldAndWorks) {
  samp::v1::CreateSessionRequest request = SessionRequest(BoxRoomId());
  request.mutable_agent()->set_radius(0.4f);
  samp::v1::CreateSessionResponse response;
  const grpc::Status status = CreateSession(request, &response);
  ASSERT_TRUE(status.ok()) << Describe(status);
  const StreamResult result = StepFrames(Steps(response.session_id(), 3));
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  EXPECT_EQ(result.frames().size(), 3u);
}

TEST_F(SessionsTest, SessionsBeyondTheLimitAreResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_sessions = 2;
  StartServer(config);
  const std::string first = NewSession(BoxRoomId(), V(-3, 0, 0));
  NewSession(BoxRoomId(), V(-3, 0, 1));
  samp::v1::CreateSessionResponse response;
  EXPECT_CODE(CreateSession(SessionRequest(BoxRoomId()), &response),
              grpc::StatusCode::RESOURCE_EXHAUSTED, "sessions");
  EXPECT_EQ(server_->open_sessions(), 2u);
  // Closing one makes room for another.
  ASSERT_TRUE(CloseSession(first).ok());
  EXPECT_TRUE(CreateSession(SessionRequest(BoxRoomId()), &response).ok());
}

// ---- CloseSession, expiry ----------------------------------------------------

TEST_F(SessionsTest, ClosedAndUnknownSessionsAreNotFound) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0));
  ASSERT_TRUE(CloseSession(id).ok());
  EXPECT_CODE(CloseSession(id), grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_CODE(CloseSession("se_0123"), grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_CODE(CloseSession(""), grpc::StatusCode::INVALID_ARGUMENT, "session_id");
  const StreamResult result = StepFrames(Steps(id, 5));
  EXPECT_CODE(result.status, grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_TRUE(result.messages.empty());
}

TEST_F(SessionsTest, IdleSessionsExpireAfterTheTtl) {
  ServerConfig config = TestConfig();
  config.session_ttl_seconds = 0.5;
  StartServer(config);
  const std::string idle = NewSession(BoxRoomId(), V(-3, 0, 0));
  const std::string used = NewSession(BoxRoomId(), V(-3, 0, 1));
  for (int i = 0; i < 4; ++i) {  // 0.8 s in all, never 0.5 s idle
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    const StreamResult result = StepFrames(Steps(used, 1));
    ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  }
  EXPECT_CODE(StepFrames(Steps(idle, 1)).status, grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_CODE(CloseSession(idle), grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_TRUE(CloseSession(used).ok());
}

// ---- StepFrames requests -------------------------------------------------------

TEST_F(SessionsTest, StepFramesOnAnUnknownSessionIsNotFound) {
  EXPECT_CODE(StepFrames(Steps("se_00000000000000000000000000000000", 5)).status,
              grpc::StatusCode::NOT_FOUND, "session_id");
  EXPECT_CODE(StepFrames(Steps("", 5)).status, grpc::StatusCode::INVALID_ARGUMENT, "session_id");
}

TEST_F(SessionsTest, BadFrameBudgetsNameTheField) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0));
  EXPECT_CODE(StepFrames(Steps(id, 0)).status, grpc::StatusCode::INVALID_ARGUMENT, "frame_budget");
  // What a client's -1 becomes on the wire.
  EXPECT_CODE(StepFrames(Steps(id, static_cast<uint32_t>(-1))).status,
              grpc::StatusCode::INVALID_ARGUMENT, "frame_budget");
  EXPECT_CODE(StepFrames(Steps(id, ServerConfig().limits.max_frame_budget + 1)).status,
              grpc::StatusCode::RESOURCE_EXHAUSTED, "frame_budget");
}

TEST_F(SessionsTest, MalformedCommandsNameTheField) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0));
  struct Case {
    std::string field;
    std::function<void(samp::v1::StepFramesRequest&)> spoil;
  };
  const Case cases[] = {
      {"command.go_to.target.x",
       [](auto& r) { *r.mutable_command()->mutable_go_to()->mutable_target() = V(kNaN, 0, 0); }},
      {"command.go_to.target.z",
       [](auto& r) { *r.mutable_command()->mutable_go_to()->mutable_target() = V(0, 0, kInf); }},
      {"command.locomote.direction.y",
       [](auto& r) {
         *r.mutable_command()->mutable_locomote()->mutable_direction() = V(1, kNaN, 0);
       }},
      {"command.locomote.speed",
       [](auto& r) {
         samp::v1::Command::Locomote* l = r.mutable_command()->mutable_locomote();
         *l->mutable_direction() = V(1, 0, 0);
         l->set_speed(-2);
       }},
      {"command.time_budget",
       [](auto& r) {
         r.mutable_command()->mutable_idle();
         r.mutable_command()->set_time_budget(-1);
       }},
      {"command.time_budget",
       [](auto& r) {
         r.mutable_command()->mutable_idle();
         r.mutable_command()->set_time_budget(kNaN);
       }},
      {"command.interact.action",
       [](auto& r) {
         samp::v1::Command::Interact* i = r.mutable_command()->mutable_interact();
         i->set_object_id("crate");
         i->set_action(samp::v1::ACTION_WALK);
       }},
      {"command.interact.object_id",
       [](auto& r) { r.mutable_command()->mutable_interact()->set_action(samp::v1::ACTION_SIT); }},
      {"command.interact.goal.position.y",
       [](auto& r) {
         samp::v1::Command::Interact* i = r.mutable_command()->mutable_interact();
         i->set_object_id("crate");
         i->set_action(samp::v1::ACTION_SIT);
         *i->mutable_goal()->mutable_position() = V(0, kNaN, 0);
       }},
      {"command.interact.tolerance.position",
       [](auto& r) {
         samp::v1::Command::Interact* i = r.mutable_command()->mutable_interact();
         i->set_object_id("crate");
         i->set_action(samp::v1::ACTION_SIT);
         i->mutable_tolerance()->set_position(2.0f);
       }},
      {"command.interact.tolerance.facing_degrees",
       [](auto& r) {
         samp::v1::Command::Interact* i = r.mutable_command()->mutable_interact();
         i->set_object_id("crate");
         i->set_action(samp::v1::ACTION_SIT);
         i->mutable_tolerance()->set_facing_degrees(kNaN);
       }},
      {"command: ", [](auto& r) { r.mutable_command()->set_time_budget(5); }},
      {"pacing", [](auto& r) { r.set_pacing(static_cast<samp::v1::Pacing>(7)); }},
  };
  for (const Case& c : cases) {
    samp::v1::StepFramesRequest request = Steps(id, 5);
    c.spoil(request);
    const StreamResult result = StepFrames(request);
    EXPECT_CODE(result.status, grpc::StatusCode::INVALID_ARGUMENT, c.field);
    EXPECT_TRUE(result.messages.empty()) << c.field;
  }
  // None of it disturbed the session.
  const StreamResult result = StepFrames(Steps(id, 2));
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  EXPECT_EQ(result.frames().size(), 2u);
}

TEST_F(SessionsTest, InteractingWithAnUnknownObjectIsNotFound) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0));
  samp::v1::StepFramesRequest request = Steps(id, 5);
  request.mutable_command()->mutable_interact()->set_object_id("throne");
  request.mutable_command()->mutable_interact()->set_action(samp::v1::ACTION_SIT);
  EXPECT_CODE(StepFrames(request).status, grpc::StatusCode::NOT_FOUND,
              "command.interact.object_id");
}

TEST_F(SessionsTest, SittingOnAnObstacleIsInvalid) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0));
  samp::v1::StepFramesRequest request = Steps(id, 5);
  request.mutable_command()->mutable_interact()->set_object_id("crate");
  request.mutable_command()->mutable_interact()->set_action(samp::v1::ACTION_SIT);
  EXPECT_CODE(StepFrames(request).status, grpc::StatusCode::INVALID_ARGUMENT,
              "command.interact.action");
  EXPECT_TRUE(StepFrames(Steps(id, 1)).status.ok());
}

// ---- In the demo room: SampleGoals and furniture that affords nothing ----------

class DemoRoomSessionsTest : public ServerTest {
 protected:
  void SetUp() override {
    room_ = LoadDemoRoom();
    if (room_ == nullptr) GTEST_SKIP() << "the CC0 furniture library is not installed";
    ServerTest::SetUp();
    samp::v1::SetSceneResponse response;
    const grpc::Status status = SetScene(room_->request, &response);
    ASSERT_TRUE(status.ok()) << Describe(status);
    scene_id_ = response.scene_id();
  }
  samp::v1::SampleGoalsRequest GoalsRequest(const std::string& object, samp::v1::Action action,
                                            uint32_t count, uint64_t seed) {
    samp::v1::SampleGoalsRequest request;
    request.set_scene_id(scene_id_);
    request.set_object_id(object);
    request.set_action(action);
    request.set_count(count);
    request.set_seed(seed);
    return request;
  }

  const DemoRoom* room_ = nullptr;
  std::string scene_id_;
};

TEST_F(DemoRoomSessionsTest, SampleGoalsIsDeterministicInTheSeed) {
  samp::v1::SampleGoalsResponse a, b, c, most;
  // The server answers on the RPC thread (docs/sessions.md): a round trip at
  // the limit's 64 goals shows what that costs.
  for (uint32_t count : {1u, 8u, 64u}) {
    const auto start = std::chrono::steady_clock::now();
    ASSERT_TRUE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, count, 1), &most).ok());
    std::printf("SampleGoals of %u goals: %.2f ms round trip\n", count,
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count());
    EXPECT_EQ(most.goals_size(), static_cast<int>(count));
  }
  ASSERT_TRUE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, 8, 42), &a).ok());
  ASSERT_TRUE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, 8, 42), &b).ok());
  ASSERT_TRUE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, 8, 43), &c).ok());
  ASSERT_EQ(a.goals_size(), 8);
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
  EXPECT_NE(a.SerializeAsString(), c.SerializeAsString());
}

TEST_F(DemoRoomSessionsTest, SampledGoalsLieOnTheObjectFacingHorizontally) {
  const struct {
    const char* object;
    samp::v1::Action action;
  } cases[] = {{"sofa", samp::v1::ACTION_SIT},
               {"chair_1", samp::v1::ACTION_SIT},
               {"bed", samp::v1::ACTION_LIE_DOWN}};
  for (const auto& c : cases) {
    samp::v1::SampleGoalsResponse response;
    const grpc::Status status = SampleGoals(GoalsRequest(c.object, c.action, 16, 5), &response);
    ASSERT_TRUE(status.ok()) << c.object << ": " << Describe(status);
    ASSERT_EQ(response.goals_size(), 16);
    const geometry::Aabb bounds = WorldBoundsOf(*room_, c.object);
    constexpr float kPad = 0.2f;  // goals.h: within the box padded by 0.2 m
    for (const samp::v1::Goal& goal : response.goals()) {
      const geometry::Vec3 p(goal.position().x(), goal.position().y(), goal.position().z());
      SCOPED_TRACE(::testing::Message() << c.object << " goal " << p.transpose());
      EXPECT_TRUE((p.array() >= bounds.min.array() - kPad).all() &&
                  (p.array() <= bounds.max.array() + kPad).all());
      // Above the floor and not buried in the furniture.
      EXPECT_GT(p.y(), bounds.min.y() + 0.15f);
      EXPECT_EQ(room_->scene->PenetrationDepth(p), 0.0f);
      EXPECT_NEAR(std::hypot(goal.forward().x(), goal.forward().z()), 1.0f, 1e-4f);
      EXPECT_NEAR(goal.forward().y(), 0.0f, 1e-5f);
    }
  }
}

TEST_F(DemoRoomSessionsTest, BadSampleGoalsRequestsNameTheField) {
  samp::v1::SampleGoalsResponse response;
  EXPECT_CODE(SampleGoals(GoalsRequest("throne", samp::v1::ACTION_SIT, 4, 1), &response),
              grpc::StatusCode::NOT_FOUND, "object_id");
  samp::v1::SampleGoalsRequest unknown_scene = GoalsRequest("sofa", samp::v1::ACTION_SIT, 4, 1);
  unknown_scene.set_scene_id("sc_nope");
  EXPECT_CODE(SampleGoals(unknown_scene, &response), grpc::StatusCode::NOT_FOUND, "scene_id");
  EXPECT_CODE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_WALK, 4, 1), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "action");
  EXPECT_CODE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, 0, 1), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "count");
  EXPECT_CODE(SampleGoals(GoalsRequest("sofa", samp::v1::ACTION_SIT, 65, 1), &response),
              grpc::StatusCode::RESOURCE_EXHAUSTED, "count");
  // Objects that afford no such action.
  EXPECT_CODE(SampleGoals(GoalsRequest("dining_table", samp::v1::ACTION_SIT, 4, 1), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "action");
  EXPECT_CODE(SampleGoals(GoalsRequest("chair_1", samp::v1::ACTION_LIE_DOWN, 4, 1), &response),
              grpc::StatusCode::INVALID_ARGUMENT, "action");
}

TEST_F(DemoRoomSessionsTest, SittingOnTheTableIsInvalidAndNamesTheAction) {
  const std::string id = NewSession(scene_id_, V(0, 0, 0));
  samp::v1::StepFramesRequest request = Steps(id, 5);
  request.mutable_command()->mutable_interact()->set_object_id("dining_table");
  request.mutable_command()->mutable_interact()->set_action(samp::v1::ACTION_SIT);
  const StreamResult result = StepFrames(request);
  EXPECT_CODE(result.status, grpc::StatusCode::INVALID_ARGUMENT, "command.interact.action");
  EXPECT_TRUE(result.messages.empty());
}

}  // namespace
}  // namespace samp::server::testing
