// The client library's sessions and motion streams against an in-process
// server (the shipped models) over a real loopback channel. Tests on the
// demo room skip when Debian's CC0 furniture library is not installed.
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "client/cli/scene_spec.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "samp/client/client.h"
#include "server/config.h"
#include "server/server.h"
#include "tests/client/test_room.h"

namespace samp::client {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;
using testing::RoomWithObstacle;

constexpr double kFrameSeconds = 1.0 / 30.0;

// The demo room as `samp demo` uploads it, or nullopt without the library.
std::optional<SceneSpec> DemoRoom() {
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
  if (!catalog.ok()) return std::nullopt;
  absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
  if (!room.ok()) return std::nullopt;
  return cli::ToSceneSpec(*room);
}

float Horizontal(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.z - b.z); }

class ClientMotionTest : public ::testing::Test {
 protected:
  void SetUp() override { StartServer(60); }

  void StartServer(double timeout_seconds) {
    server::ServerConfig config;
    config.host = "127.0.0.1";
    config.port = 0;
    config.worker_threads = 2;
    config.motion_threads = 1;
    config.shutdown_grace_seconds = 1.0;
    absl::StatusOr<std::unique_ptr<server::Server>> server = server::Server::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    ClientOptions options;
    options.timeout_seconds = timeout_seconds;
    client_ = Client::Connect("127.0.0.1:" + std::to_string(server_->port()), options);
  }

  std::string Upload(const SceneSpec& scene) {
    const Result<SceneInfo> info = client_->SetScene(scene);
    EXPECT_TRUE(info.ok()) << info.error().message;
    return info.ok() ? info.value().scene_id : "";
  }

  // A session standing at (-2, 0, 0) in RoomWithObstacle.
  std::string BoxRoomSession() {
    scene_id_ = Upload(RoomWithObstacle());
    SessionOptions options;
    options.start_position = {-2, 0, 0};
    options.seed = 3;
    const Result<SessionInfo> session = client_->CreateSession(scene_id_, options);
    EXPECT_TRUE(session.ok()) << session.error().message;
    return session.ok() ? session.value().session_id : "";
  }

  // StepFrames until it is not refused for a stream still running on the
  // session (the server notices a cancel asynchronously); at most ~5 s.
  Result<StreamSummary> StepWhenFree(const std::string& session, const Command& command,
                                     uint32_t frames,
                                     const std::function<bool(const StreamEvent&)>& on_event) {
    for (int attempt = 0;; ++attempt) {
      Result<StreamSummary> result =
          client_->StepFrames(session, command, frames, Pacing::kAsFastAsPossible, on_event);
      if (result.ok() || result.error().code != ErrorCode::kFailedPrecondition || attempt >= 100) {
        return result;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  std::unique_ptr<server::Server> server_;
  std::unique_ptr<Client> client_;
  std::string scene_id_;
};

TEST_F(ClientMotionTest, SessionIsCreatedAndClosedOnce) {
  const std::string session = BoxRoomSession();
  ASSERT_THAT(session, Not(IsEmpty()));
  EXPECT_TRUE(client_->CloseSession(session).ok());
  const Result<std::monostate> again = client_->CloseSession(session);
  ASSERT_FALSE(again.ok());
  EXPECT_EQ(again.error().code, ErrorCode::kNotFound);
  const Result<StreamSummary> stream = client_->StepFrames(
      session, Command{}, 10, Pacing::kAsFastAsPossible, [](const StreamEvent&) { return true; });
  ASSERT_FALSE(stream.ok());
  EXPECT_EQ(stream.error().code, ErrorCode::kNotFound);
}

TEST_F(ClientMotionTest, CreateSessionErrorsCarryCodesAndNameTheField) {
  SessionOptions options;
  const Result<SessionInfo> unknown = client_->CreateSession("no-such-scene", options);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);

  const std::string scene_id = Upload(RoomWithObstacle());
  options.start_position = {40, 0, 0};
  const Result<SessionInfo> outside = client_->CreateSession(scene_id, options);
  ASSERT_FALSE(outside.ok());
  EXPECT_EQ(outside.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(outside.error().message, HasSubstr("start_position"));

  options.start_position = {-2, 0, 0};
  options.latent_sigma = 11;
  const Result<SessionInfo> sigma = client_->CreateSession(scene_id, options);
  ASSERT_FALSE(sigma.ok());
  EXPECT_EQ(sigma.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(sigma.error().message, HasSubstr("latent_sigma"));
}

TEST_F(ClientMotionTest, CallbackGetsTheSkeletonThenEveryFrameThenTheEnd) {
  const std::string session = BoxRoomSession();
  std::vector<StreamEvent> events;
  const Result<StreamSummary> summary = client_->StepFrames(
      session, Command{Idle{}}, 30, Pacing::kAsFastAsPossible, [&](const StreamEvent& event) {
        events.push_back(event);
        return true;
      });
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_FALSE(summary.value().cancelled);
  EXPECT_EQ(summary.value().end.reason, EndReason::kBudgetExhausted);
  EXPECT_EQ(summary.value().frames, 30u);
  ASSERT_EQ(events.size(), 31u) << "skeleton + 30 frames; idle plans no route";
  const auto* skeleton = std::get_if<Skeleton>(&events[0]);
  ASSERT_NE(skeleton, nullptr);
  ASSERT_EQ(skeleton->joint_names.size(), 22u);
  EXPECT_EQ(skeleton->joint_names[0], "pelvis");
  EXPECT_EQ(skeleton->parents[0], -1);
  EXPECT_EQ(skeleton->rest_offsets.size(), 22u);
  double previous = 0;
  for (size_t i = 1; i < events.size(); ++i) {
    const auto* frame = std::get_if<Frame>(&events[i]);
    ASSERT_NE(frame, nullptr) << "event " << i;
    EXPECT_EQ(frame->local_rotations.size(), 22u);
    EXPECT_EQ(frame->global_positions.size(), 22u);
    EXPECT_EQ(frame->contacts.size(), 5u);
    EXPECT_EQ(frame->action_weights.size(), 5u);
    EXPECT_EQ(frame->phase, Phase::kIdle);
    EXPECT_LT(Horizontal(frame->root_translation, {-2, 0, 0}), 0.5f);
    if (i > 1) {
      EXPECT_NEAR(frame->time - previous, kFrameSeconds, 1e-6);
    }
    previous = frame->time;
  }
}

TEST_F(ClientMotionTest, FrameStreamPullsThePlanAroundTheObstacleAndTheFrames) {
  const std::string session = BoxRoomSession();
  const std::unique_ptr<FrameStream> stream =
      client_->OpenFrameStream(session, Command{GoTo{{2, 0, 0}}}, 60, Pacing::kAsFastAsPossible);
  std::optional<StreamEvent> first = stream->Next();
  ASSERT_TRUE(first.has_value());
  EXPECT_TRUE(std::holds_alternative<Skeleton>(*first));
  std::optional<StreamEvent> second = stream->Next();
  ASSERT_TRUE(second.has_value());
  const auto* plan = std::get_if<TaskPlan>(&*second);
  ASSERT_NE(plan, nullptr);
  EXPECT_FALSE(plan->partial);
  ASSERT_GE(plan->waypoints.size(), 3u) << "a straight line would cross the obstacle";
  EXPECT_LT(Horizontal(plan->waypoints.front(), {-2, 0, 0}), 0.3f);
  EXPECT_LT(Horizontal(plan->waypoints.back(), {2, 0, 0}), 0.3f);
  int frames = 0;
  while (std::optional<StreamEvent> event = stream->Next()) {
    const auto* frame = std::get_if<Frame>(&*event);
    ASSERT_NE(frame, nullptr);
    EXPECT_THAT(frame->phase, AnyOf(Phase::kNavigating, Phase::kApproaching));
    ++frames;
  }
  EXPECT_EQ(frames, 60);
  const Result<StreamSummary> summary = stream->Finish();
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().end.reason, EndReason::kBudgetExhausted);
  EXPECT_EQ(summary.value().frames, 60u);
}

TEST_F(ClientMotionTest, ReturningFalseCancelsAndLeavesTheSessionUsable) {
  const std::string session = BoxRoomSession();
  int frames = 0;
  double last_time = 0;
  const Result<StreamSummary> cancelled =
      client_->StepFrames(session, Command{Locomote{{1, 0, 0}}}, 3000, Pacing::kRealTime,
                          [&](const StreamEvent& event) {
                            if (const auto* frame = std::get_if<Frame>(&event)) {
                              last_time = frame->time;
                              return ++frames < 5;
                            }
                            return true;
                          });
  ASSERT_TRUE(cancelled.ok()) << cancelled.error().message;
  EXPECT_TRUE(cancelled.value().cancelled);
  EXPECT_EQ(cancelled.value().frames, 5u);
  EXPECT_EQ(frames, 5);

  double next_time = 0;
  const Result<StreamSummary> next =
      StepWhenFree(session, Command{Idle{}}, 10, [&](const StreamEvent& event) {
        if (const auto* frame = std::get_if<Frame>(&event)) {
          if (next_time == 0) next_time = frame->time;
        }
        return true;
      });
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_FALSE(next.value().cancelled);
  EXPECT_EQ(next.value().frames, 10u);
  EXPECT_GT(next_time, last_time) << "the character goes on from where it was";
}

TEST_F(ClientMotionTest, DestroyingAnUnfinishedFrameStreamCancelsIt) {
  const std::string session = BoxRoomSession();
  {
    const std::unique_ptr<FrameStream> stream =
        client_->OpenFrameStream(session, Command{Idle{}}, 3000, Pacing::kRealTime);
    ASSERT_TRUE(stream->Next().has_value());
  }
  const Result<StreamSummary> next =
      StepWhenFree(session, Command{}, 5, [](const StreamEvent&) { return true; });
  ASSERT_TRUE(next.ok()) << next.error().message;
  EXPECT_EQ(next.value().frames, 5u);
}

TEST_F(ClientMotionTest, SecondStreamOnASessionIsAFailedPrecondition) {
  const std::string session = BoxRoomSession();
  const std::unique_ptr<FrameStream> first =
      client_->OpenFrameStream(session, Command{Idle{}}, 3000, Pacing::kRealTime);
  ASSERT_TRUE(first->Next().has_value());  // the skeleton: the stream runs
  const Result<StreamSummary> second = client_->StepFrames(
      session, Command{}, 5, Pacing::kAsFastAsPossible, [](const StreamEvent&) { return true; });
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.error().code, ErrorCode::kFailedPrecondition) << second.error().message;
  first->Cancel();
  const Result<StreamSummary> summary = first->Finish();
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_TRUE(summary.value().cancelled);
}

TEST_F(ClientMotionTest, ClosingTheSessionEndsItsStream) {
  const std::string session = BoxRoomSession();
  const std::unique_ptr<FrameStream> stream =
      client_->OpenFrameStream(session, Command{Idle{}}, 3000, Pacing::kRealTime);
  ASSERT_TRUE(stream->Next().has_value());
  ASSERT_TRUE(client_->CloseSession(session).ok());
  while (stream->Next()) {
  }
  const Result<StreamSummary> summary = stream->Finish();
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().end.reason, EndReason::kSessionClosed);
  EXPECT_LT(summary.value().frames, 3000u);
}

TEST_F(ClientMotionTest, RealTimeStreamGetsItsBudgetOnTopOfTheTimeout) {
  // 1 s per call, but 45 real-time frames take 1.5 s: the stream's deadline
  // is 1 s + 45 / 30 s.
  StartServer(/*timeout_seconds=*/1.0);
  const std::string session = BoxRoomSession();
  const auto start = std::chrono::steady_clock::now();
  const Result<StreamSummary> summary = client_->StepFrames(
      session, Command{Idle{}}, 45, Pacing::kRealTime, [](const StreamEvent&) { return true; });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  EXPECT_EQ(summary.value().frames, 45u);
  EXPECT_GT(seconds, 1.2) << "real time: 45 frames take about 1.5 s";
}

TEST_F(ClientMotionTest, BadCommandsAreRefusedWithCodesNamingTheField) {
  const std::string session = BoxRoomSession();
  const auto step = [&](const Command& command, uint32_t frames) {
    return client_->StepFrames(session, command, frames, Pacing::kAsFastAsPossible,
                               [](const StreamEvent&) { return true; });
  };
  const Result<StreamSummary> unknown =
      step(Command{Interact{"no_such_object", Action::kSit, std::nullopt, {}}}, 10);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(unknown.error().message, HasSubstr("object_id"));
  const Result<StreamSummary> zero = step(Command{Idle{}}, 0);
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(zero.error().message, HasSubstr("frame_budget"));
  const Result<StreamSummary> nowhere = step(Command{Locomote{{0, 1, 0}}}, 10);
  ASSERT_FALSE(nowhere.ok());
  EXPECT_EQ(nowhere.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(nowhere.error().message, HasSubstr("direction"));
}

TEST(ClientMotionConnectTest, StreamToAnUnreachableServerIsUnavailableAndDeliversNothing) {
  ClientOptions options;
  options.timeout_seconds = 3;
  const std::unique_ptr<Client> client = Client::Connect("127.0.0.1:1", options);
  int events = 0;
  const auto start = std::chrono::steady_clock::now();
  const Result<StreamSummary> summary =
      client->StepFrames("any", Command{Idle{}}, 30, Pacing::kRealTime, [&](const StreamEvent&) {
        ++events;
        return true;
      });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(summary.ok());
  EXPECT_EQ(summary.error().code, ErrorCode::kUnavailable) << summary.error().message;
  EXPECT_EQ(events, 0);
  EXPECT_LT(seconds, options.timeout_seconds + 1.0 + 1.0);
}

class ClientDemoRoomTest : public ClientMotionTest {
 protected:
  void SetUp() override {
    room_ = DemoRoom();
    if (!room_) GTEST_SKIP() << "no furniture library at " << furniture::kDefaultCc0Library;
    ClientMotionTest::SetUp();
    scene_id_ = Upload(*room_);
  }
  std::optional<SceneSpec> room_;
};

TEST_F(ClientDemoRoomTest, SampleGoalsDrawsSeededGoalsOnTheSofa) {
  const Result<std::vector<Goal>> goals =
      client_->SampleGoals(scene_id_, "sofa", Action::kSit, 6, 1);
  ASSERT_TRUE(goals.ok()) << goals.error().message;
  ASSERT_EQ(goals.value().size(), 6u);
  for (const Goal& goal : goals.value()) {
    EXPECT_NEAR(std::hypot(goal.forward.x, goal.forward.z), 1.0f, 1e-3f);
    EXPECT_NEAR(goal.forward.y, 0.0f, 1e-3f);
    EXPECT_GT(goal.position.y, 0.1f) << "on the seat, above the floor";
  }
  const Result<std::vector<Goal>> again =
      client_->SampleGoals(scene_id_, "sofa", Action::kSit, 6, 1);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.value()[0].position.x, goals.value()[0].position.x);
  EXPECT_EQ(again.value()[5].position.z, goals.value()[5].position.z);

  const Result<std::vector<Goal>> unknown =
      client_->SampleGoals(scene_id_, "no_such_object", Action::kSit, 1, 1);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().code, ErrorCode::kNotFound);
  const Result<std::vector<Goal>> none =
      client_->SampleGoals(scene_id_, "sofa", Action::kSit, 0, 1);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(none.error().message, HasSubstr("count"));
}

TEST_F(ClientDemoRoomTest, InteractWithAGivenGoalPlansToItAndEndsTheTask) {
  const Result<std::vector<Goal>> goals =
      client_->SampleGoals(scene_id_, "sofa", Action::kSit, 1, 2);
  ASSERT_TRUE(goals.ok()) << goals.error().message;
  SessionOptions options;  // the room's centre
  const Result<SessionInfo> session = client_->CreateSession(scene_id_, options);
  ASSERT_TRUE(session.ok()) << session.error().message;
  Interact sit{"sofa", Action::kSit, goals.value()[0], {}};
  Command command{sit};
  command.time_budget_seconds = 40;
  std::optional<TaskPlan> plan;
  const Result<StreamSummary> summary =
      client_->StepFrames(session.value().session_id, command, 40 * 30 + 60,
                          Pacing::kAsFastAsPossible, [&](const StreamEvent& event) {
                            if (const auto* p = std::get_if<TaskPlan>(&event)) plan = *p;
                            return true;
                          });
  ASSERT_TRUE(summary.ok()) << summary.error().message;
  ASSERT_TRUE(plan.has_value());
  ASSERT_TRUE(plan->goal.has_value());
  EXPECT_EQ(plan->action, Action::kSit);
  EXPECT_NEAR(plan->goal->position.x, goals.value()[0].position.x, 1e-5f);
  EXPECT_NEAR(plan->goal->position.z, goals.value()[0].position.z, 1e-5f);
  // Within the time budget the task ends either way, never by the frame
  // budget; a failure says why.
  EXPECT_THAT(summary.value().end.reason, AnyOf(EndReason::kTaskReached, EndReason::kTaskFailed));
  if (summary.value().end.reason == EndReason::kTaskFailed) {
    EXPECT_THAT(summary.value().end.detail, Not(IsEmpty()));
  }
}

}  // namespace
}  // namespace samp::client
