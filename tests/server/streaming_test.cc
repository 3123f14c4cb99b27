// StepFrames streams through a real in-process server and channel: the
// message order, the end reasons, one stream per session, the stream limit,
// cancellation, deadlines, CloseSession and shutdown mid-stream, and
// real-time pacing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "grpc/grpc.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "gtest/gtest.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;
using Steady = std::chrono::steady_clock;

constexpr double kFrame = 1.0 / 30.0;

// A stream read message by message, for tests that act in the middle of it.
class OpenStream {
 public:
  OpenStream(samp::v1::MotionService::Stub* stub, const samp::v1::StepFramesRequest& request,
             std::chrono::milliseconds deadline = std::chrono::seconds(60)) {
    context_.set_deadline(std::chrono::system_clock::now() + deadline);
    reader_ = stub->StepFrames(&context_, request);
  }
  // The next message; false at the end of the stream.
  bool Next(samp::v1::StepFramesResponse* message) { return reader_->Read(message); }
  // Reads until a frame arrives; nullptr-like false if the stream ended.
  bool NextFrame(samp::v1::Frame* frame) {
    samp::v1::StepFramesResponse message;
    while (Next(&message)) {
      if (message.has_frame()) {
        *frame = message.frame();
        return true;
      }
    }
    return false;
  }
  void Cancel() { context_.TryCancel(); }
  grpc::Status Finish() {
    samp::v1::StepFramesResponse message;
    while (Next(&message)) {
    }
    return reader_->Finish();
  }

 private:
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReader<samp::v1::StepFramesResponse>> reader_;
};

using StreamingTest = ServerTest;

TEST_F(StreamingTest, StreamsTheSkeletonThenFramesThenTheBudgetsEnd) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 3);
  const StreamResult result = StepFrames(Steps(id, 10));
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  ASSERT_EQ(result.messages.size(), 12u);
  ASSERT_TRUE(result.messages.front().has_skeleton());
  const samp::v1::Skeleton& skeleton = result.messages.front().skeleton();
  ASSERT_EQ(skeleton.joint_names_size(), 22);
  ASSERT_EQ(skeleton.parents_size(), 22);
  ASSERT_EQ(skeleton.rest_offsets_size(), 22);
  EXPECT_EQ(skeleton.joint_names(0), "pelvis");
  EXPECT_EQ(skeleton.parents(0), -1);
  for (int j = 1; j < 22; ++j) {
    EXPECT_GE(skeleton.parents(j), 0);
    EXPECT_LT(skeleton.parents(j), j);  // parents first
  }
  EXPECT_EQ(result.plan(), nullptr);  // idling plans no route
  const std::vector<const samp::v1::Frame*> frames = result.frames();
  ASSERT_EQ(frames.size(), 10u);
  for (size_t f = 0; f < frames.size(); ++f) {
    const samp::v1::Frame& frame = *frames[f];
    EXPECT_NEAR(frame.time(), (f + 1) * kFrame, 1e-6);
    EXPECT_EQ(frame.local_rotations_size(), 22);
    EXPECT_EQ(frame.global_positions_size(), 22);
    EXPECT_EQ(frame.contacts_size(), 5);
    EXPECT_EQ(frame.action_weights_size(), 5);
    EXPECT_EQ(frame.phase(), samp::v1::PHASE_IDLE);
    for (const samp::v1::Vec3& p : frame.global_positions()) {
      ASSERT_TRUE(std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()));
    }
    // Standing in the room near its start, on the floor (y = 0).
    EXPECT_NEAR(frame.root().translation().x(), -3.0f, 0.5f);
    EXPECT_NEAR(frame.root().translation().y(), 0.0f, 0.05f);
  }
  ASSERT_NE(result.end(), nullptr);
  EXPECT_EQ(result.end()->reason(), samp::v1::END_REASON_BUDGET_EXHAUSTED);
}

TEST_F(StreamingTest, AGoToSendsItsPlanAndEndsWhenReached) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 4);
  samp::v1::StepFramesRequest request = Steps(id, 900);
  *request.mutable_command()->mutable_go_to()->mutable_target() = V(3, 0, 0);
  const StreamResult result = StepFrames(request);
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  ASSERT_GE(result.messages.size(), 3u);
  ASSERT_TRUE(result.messages[1].has_plan());
  const samp::v1::TaskPlan& plan = result.messages[1].plan();
  EXPECT_FALSE(plan.partial());
  EXPECT_GE(plan.waypoints_size(), 3);  // around the crate
  ASSERT_NE(result.end(), nullptr);
  EXPECT_EQ(result.end()->reason(), samp::v1::END_REASON_TASK_REACHED) << result.end()->detail();
  const samp::v1::Frame& last = *result.frames().back();
  EXPECT_NEAR(last.root().translation().x(), 3.0f, 0.35f);
  EXPECT_NEAR(last.root().translation().z(), 0.0f, 0.35f);
}

TEST_F(StreamingTest, AnUnreachableGoalEndsTheStreamWithTheReason) {
  samp::v1::SetSceneResponse scene;
  ASSERT_TRUE(SetScene(BoxRoomWithEnclosure(), &scene).ok());
  const std::string id = NewSession(scene.scene_id(), V(-3, 0, 0), 5);
  samp::v1::StepFramesRequest request = Steps(id, 3000);
  *request.mutable_command()->mutable_go_to()->mutable_target() = V(3.5f, 0, 3.5f);
  request.mutable_command()->set_time_budget(8);
  const StreamResult result = StepFrames(request);
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  ASSERT_NE(result.plan(), nullptr);
  EXPECT_TRUE(result.plan()->partial());
  ASSERT_NE(result.end(), nullptr);
  EXPECT_EQ(result.end()->reason(), samp::v1::END_REASON_TASK_FAILED);
  EXPECT_FALSE(result.end()->detail().empty());
  // Within the task's time budget (8 s = 240 frames), not the frame budget.
  EXPECT_LE(result.frames().size(), 241u);
}

TEST_F(StreamingTest, AStreamWithoutACommandContinuesWhereTheLastStopped) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 6);
  samp::v1::StepFramesRequest walk = Steps(id, 20);
  *walk.mutable_command()->mutable_locomote()->mutable_direction() = V(0, 0, 1);
  const StreamResult first = StepFrames(walk);
  ASSERT_TRUE(first.status.ok()) << Describe(first.status);
  const StreamResult second = StepFrames(Steps(id, 20));
  ASSERT_TRUE(second.status.ok()) << Describe(second.status);
  ASSERT_EQ(first.frames().size(), 20u);
  ASSERT_EQ(second.frames().size(), 20u);
  const samp::v1::Frame& before = *first.frames().back();
  const samp::v1::Frame& after = *second.frames().front();
  EXPECT_NEAR(after.time(), before.time() + kFrame, 1e-6);
  EXPECT_EQ(after.phase(), samp::v1::PHASE_LOCOMOTING);  // still walking
  const float step = std::hypot(after.root().translation().x() - before.root().translation().x(),
                                after.root().translation().z() - before.root().translation().z());
  EXPECT_LT(step, 0.2f);  // continuous: at most a fast frame's distance
  // It walked on along +z.
  EXPECT_GT(second.frames().back()->root().translation().z(), before.root().translation().z());
}

TEST_F(StreamingTest, ASecondStreamOnADrivenSessionIsFailedPrecondition) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 7);
  OpenStream first(stub_.get(), Steps(id, 3000, samp::v1::PACING_REAL_TIME));
  samp::v1::Frame frame;
  ASSERT_TRUE(first.NextFrame(&frame));
  const StreamResult second = StepFrames(Steps(id, 5));
  EXPECT_CODE(second.status, grpc::StatusCode::FAILED_PRECONDITION, "already being driven");
  EXPECT_TRUE(second.messages.empty());
  // Other sessions are not affected.
  const std::string other = NewSession(BoxRoomId(), V(-3, 0, 1), 8);
  EXPECT_TRUE(StepFrames(Steps(other, 5)).status.ok());
  first.Cancel();
  EXPECT_EQ(first.Finish().error_code(), grpc::StatusCode::CANCELLED);
}

TEST_F(StreamingTest, StreamsBeyondTheLimitAreResourceExhausted) {
  ServerConfig config = TestConfig();
  config.limits.max_streams = 2;
  StartServer(config);
  std::vector<std::unique_ptr<OpenStream>> running;
  for (int i = 0; i < 2; ++i) {
    const std::string id = NewSession(BoxRoomId(), V(-3, 0, i), 10 + i);
    running.push_back(
        std::make_unique<OpenStream>(stub_.get(), Steps(id, 3000, samp::v1::PACING_REAL_TIME)));
    samp::v1::Frame frame;
    ASSERT_TRUE(running.back()->NextFrame(&frame));
  }
  const std::string third = NewSession(BoxRoomId(), V(-3, 0, 2), 12);
  EXPECT_CODE(StepFrames(Steps(third, 5)).status, grpc::StatusCode::RESOURCE_EXHAUSTED,
              "max_streams");
  running[0]->Cancel();
  running[0]->Finish();
  // The cancelled stream's place is free again (its end may take a tick).
  grpc::Status status;
  for (int attempt = 0; attempt < 50; ++attempt) {
    status = StepFrames(Steps(third, 5)).status;
    if (status.ok()) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_TRUE(status.ok()) << Describe(status);
  running[1]->Cancel();
}

TEST_F(StreamingTest, ACancelledStreamLeavesTheSessionUsable) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 9);
  samp::v1::StepFramesRequest walk = Steps(id, 3000, samp::v1::PACING_REAL_TIME);
  *walk.mutable_command()->mutable_locomote()->mutable_direction() = V(0, 0, 1);
  double last_time = 0;
  {
    OpenStream stream(stub_.get(), walk);
    samp::v1::Frame frame;
    for (int i = 0; i < 5; ++i) {
      ASSERT_TRUE(stream.NextFrame(&frame));
      last_time = frame.time();
    }
    const Steady::time_point cancelled = Steady::now();
    stream.Cancel();
    EXPECT_EQ(stream.Finish().error_code(), grpc::StatusCode::CANCELLED);
    EXPECT_LT(Steady::now() - cancelled, std::chrono::seconds(1));
  }
  // At once: the server may not have noticed the cancellation yet, and the
  // new stream waits for it rather than failing.
  const StreamResult next = StepFrames(Steps(id, 5));
  ASSERT_TRUE(next.status.ok()) << Describe(next.status);
  ASSERT_EQ(next.frames().size(), 5u);
  // It goes on from where the server stopped (the cancelled stream may have
  // computed a frame the client never read), walking still.
  EXPECT_GT(next.frames().front()->time(), last_time);
  EXPECT_LT(next.frames().front()->time(), last_time + 0.5);
  EXPECT_EQ(next.frames().front()->phase(), samp::v1::PHASE_LOCOMOTING);
}

TEST_F(StreamingTest, ADeadlineEndsTheStreamAndLeavesTheSessionUsable) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 10);
  const Steady::time_point start = Steady::now();
  const StreamResult result =
      StepFrames(Steps(id, 3000, samp::v1::PACING_REAL_TIME), std::chrono::milliseconds(400));
  EXPECT_EQ(result.status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED)
      << Describe(result.status);
  EXPECT_LT(Steady::now() - start, std::chrono::seconds(2));
  EXPECT_GE(result.frames().size(), 5u);
  const StreamResult next = StepFrames(Steps(id, 3));
  ASSERT_TRUE(next.status.ok()) << Describe(next.status);
  EXPECT_EQ(next.frames().size(), 3u);
}

TEST_F(StreamingTest, ClosingTheSessionEndsItsStream) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 11);
  OpenStream stream(stub_.get(), Steps(id, 3000, samp::v1::PACING_REAL_TIME));
  samp::v1::Frame frame;
  ASSERT_TRUE(stream.NextFrame(&frame));
  ASSERT_TRUE(CloseSession(id).ok());
  samp::v1::StepFramesResponse message, last;
  while (stream.Next(&message)) last = message;
  EXPECT_TRUE(stream.Finish().ok());
  ASSERT_TRUE(last.has_end());
  EXPECT_EQ(last.end().reason(), samp::v1::END_REASON_SESSION_CLOSED);
  EXPECT_CODE(StepFrames(Steps(id, 1)).status, grpc::StatusCode::NOT_FOUND, "session_id");
}

TEST_F(StreamingTest, ShutdownEndsRunningStreamsPromptly) {
  std::vector<std::unique_ptr<OpenStream>> streams;
  for (int i = 0; i < 3; ++i) {
    const std::string id = NewSession(BoxRoomId(), V(-3, 0, i), 20 + i);
    streams.push_back(std::make_unique<OpenStream>(
        stub_.get(),
        Steps(id, 3000,
              i == 0 ? samp::v1::PACING_AS_FAST_AS_POSSIBLE : samp::v1::PACING_REAL_TIME)));
    samp::v1::Frame frame;
    ASSERT_TRUE(streams.back()->NextFrame(&frame));
  }
  const Steady::time_point start = Steady::now();
  std::thread stopper([this] { server_->Shutdown(/*grace_seconds=*/5.0); });
  for (auto& stream : streams) {
    samp::v1::StepFramesResponse message, last;
    while (stream->Next(&message)) last = message;
    const grpc::Status status = stream->Finish();
    if (status.ok()) {
      ASSERT_TRUE(last.has_end());
      EXPECT_EQ(last.end().reason(), samp::v1::END_REASON_SESSION_CLOSED);
      EXPECT_THAT(last.end().detail(), HasSubstr("shutting down"));
    } else {
      EXPECT_THAT(status.error_code(),
                  AnyOf(grpc::StatusCode::UNAVAILABLE, grpc::StatusCode::CANCELLED))
          << Describe(status);
    }
  }
  stopper.join();
  // Well before the 5 s grace: streams do not hold the shutdown up.
  EXPECT_LT(Steady::now() - start, std::chrono::seconds(3));
}

TEST_F(StreamingTest, RealTimeStreamsDeliverThirtyFramesPerSecond) {
  // Two streams at once, so that the shared grid is exercised too.
  const std::string a = NewSession(BoxRoomId(), V(-3, 0, 0), 30);
  const std::string b = NewSession(BoxRoomId(), V(-3, 0, 1), 31);
  constexpr int kFrames = 4 * 30 + 1;  // four seconds between the first and last
  std::vector<double> rates(2);
  auto measure = [&](const std::string& id, double* fps) {
    OpenStream stream(stub_.get(), Steps(id, kFrames, samp::v1::PACING_REAL_TIME),
                      std::chrono::seconds(30));
    samp::v1::Frame frame;
    ASSERT_TRUE(stream.NextFrame(&frame));
    const Steady::time_point first = Steady::now();
    int received = 1;
    while (stream.NextFrame(&frame)) ++received;
    const double seconds = std::chrono::duration<double>(Steady::now() - first).count();
    EXPECT_TRUE(stream.Finish().ok());
    ASSERT_EQ(received, kFrames);
    *fps = (received - 1) / seconds;
  };
  std::thread other([&] { measure(b, &rates[1]); });
  measure(a, &rates[0]);
  other.join();
  for (double fps : rates) EXPECT_NEAR(fps, 30.0, 1.0);
  std::printf("real-time pacing: %.2f and %.2f frames/s\n", rates[0], rates[1]);
}

TEST_F(StreamingTest, RealTimeFramesAreTheSameComputedAheadOrWhenDue) {
  // ServerConfig::compute_ahead moves when a real-time frame is computed,
  // never what it is: the same session gives the same frames at 30 frames/s
  // either way.
  constexpr int kFrames = 2 * 30 + 1;
  std::vector<std::vector<samp::v1::Frame>> streamed;
  for (bool compute_ahead : {true, false}) {
    SCOPED_TRACE(compute_ahead ? "computed ahead" : "computed when due");
    ServerConfig config = TestConfig();
    config.compute_ahead = compute_ahead;
    StartServer(config);
    const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 62);
    samp::v1::StepFramesRequest walk = Steps(id, kFrames, samp::v1::PACING_REAL_TIME);
    *walk.mutable_command()->mutable_locomote()->mutable_direction() = V(1, 0, 0.2f);
    OpenStream stream(stub_.get(), walk, std::chrono::seconds(30));
    std::vector<samp::v1::Frame> frames(1);
    ASSERT_TRUE(stream.NextFrame(&frames[0]));
    const Steady::time_point first = Steady::now();
    samp::v1::Frame frame;
    while (stream.NextFrame(&frame)) frames.push_back(frame);
    const double seconds = std::chrono::duration<double>(Steady::now() - first).count();
    EXPECT_TRUE(stream.Finish().ok());
    ASSERT_EQ(frames.size(), static_cast<size_t>(kFrames));
    EXPECT_NEAR((kFrames - 1) / seconds, 30.0, 1.0);
    streamed.push_back(std::move(frames));
  }
  for (int f = 0; f < kFrames; ++f) {
    SCOPED_TRACE(::testing::Message() << "frame " << f);
    const samp::v1::Frame& ahead = streamed[0][f];
    const samp::v1::Frame& due = streamed[1][f];
    EXPECT_EQ(ahead.root().translation().x(), due.root().translation().x());
    EXPECT_EQ(ahead.root().translation().z(), due.root().translation().z());
    ASSERT_EQ(ahead.global_positions_size(), due.global_positions_size());
    for (int j = 0; j < ahead.global_positions_size(); ++j) {
      EXPECT_EQ(ahead.global_positions(j).y(), due.global_positions(j).y()) << "joint " << j;
    }
  }
  // The character moved (the frames are not all one held pose): it starts
  // from standing and has walked about 0.16 m after 2 s.
  const samp::v1::Vec3& from = streamed[0].front().root().translation();
  const samp::v1::Vec3& to = streamed[0].back().root().translation();
  EXPECT_GT(std::hypot(to.x() - from.x(), to.z() - from.z()), 0.1f);
}

// How many frames an as-fast-as-possible stream produces for a reader that
// takes one and then stops reading, on a channel made with `args`.
uint64_t FramesForAStalledReader(Server* server, const std::string& address,
                                 const std::string& session_id, grpc::ChannelArguments args,
                                 size_t* frame_bytes) {
  auto channel = grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), args);
  auto stub = samp::v1::MotionService::NewStub(channel);
  const uint64_t before = server->stream_stats().frames;
  OpenStream stream(stub.get(), Steps(session_id, 18000));  // 10 min of motion
  samp::v1::Frame frame;
  EXPECT_TRUE(stream.NextFrame(&frame));
  *frame_bytes = frame.ByteSizeLong();
  // Wait until flow control has stopped the writes (and with them the
  // frames: one write in flight per stream).
  uint64_t produced = 0;
  for (int i = 0; i < 20; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    const uint64_t now = server->stream_stats().frames - before;
    if (now == produced) break;
    produced = now;
  }
  EXPECT_EQ(server->stream_stats().frames - before, produced) << "still producing after 5 s";
  stream.Cancel();
  stream.Finish();
  return produced;
}

TEST_F(StreamingTest, AReaderThatStopsReadingStopsTheStream) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 41);
  size_t frame_bytes = 0;
  // gRPC's default client grows its receive window with bandwidth-delay
  // probing, so it takes in megabytes before it pushes back; the server
  // itself holds one frame per stream and the transport's write buffer.
  const uint64_t with_probing =
      FramesForAStalledReader(server_.get(), address(), id, grpc::ChannelArguments(), &frame_bytes);
  grpc::ChannelArguments fixed_window;
  fixed_window.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  // A client that keeps HTTP/2's default window is not flooded.
  const uint64_t with_fixed_window =
      FramesForAStalledReader(server_.get(), address(), id, fixed_window, &frame_bytes);
  std::printf(
      "a stalled reader took %llu frames (%.0f KiB) with window probing, %llu (%.0f KiB) "
      "without\n",
      static_cast<unsigned long long>(with_probing), with_probing * frame_bytes / 1024.0,
      static_cast<unsigned long long>(with_fixed_window), with_fixed_window * frame_bytes / 1024.0);
  EXPECT_LT(with_fixed_window * frame_bytes, size_t{1} << 20);
  EXPECT_LT(with_probing * frame_bytes, size_t{16} << 20);
}

TEST_F(StreamingTest, RealTimeStreamsShareTheirBatches) {
  constexpr int kStreams = 8;
  std::vector<std::string> ids;
  for (int i = 0; i < kStreams; ++i) {
    ids.push_back(NewSession(BoxRoomId(), V(-3, 0, -2 + 0.5f * i), 50 + i));
  }
  const StreamStats before = server_->stream_stats();
  std::vector<std::thread> readers;
  for (int i = 0; i < kStreams; ++i) {
    readers.emplace_back([&, i] {
      // Started a few milliseconds apart, as independent clients would.
      std::this_thread::sleep_for(std::chrono::milliseconds(4 * i));
      const StreamResult result =
          StepFrames(Steps(ids[i], 45, samp::v1::PACING_REAL_TIME), std::chrono::seconds(20));
      EXPECT_TRUE(result.status.ok()) << Describe(result.status);
      EXPECT_EQ(result.frames().size(), 45u);
    });
  }
  for (std::thread& t : readers) t.join();
  const StreamStats after = server_->stream_stats();
  const double mean_batch = static_cast<double>(after.frames - before.frames) /
                            std::max<uint64_t>(1, after.ticks - before.ticks);
  std::printf("%d real-time streams: %.1f characters per batch\n", kStreams, mean_batch);
  // On the shared 30 Hz grid nearly every tick steps all of them.
  EXPECT_GT(mean_batch, 0.75 * kStreams);
}

TEST_F(StreamingTest, AsFastAsPossibleOutrunsRealTime) {
  const std::string id = NewSession(BoxRoomId(), V(-3, 0, 0), 40);
  const Steady::time_point start = Steady::now();
  const StreamResult result = StepFrames(Steps(id, 300));  // 10 s of motion
  const double seconds = std::chrono::duration<double>(Steady::now() - start).count();
  ASSERT_TRUE(result.status.ok()) << Describe(result.status);
  EXPECT_EQ(result.frames().size(), 300u);
  EXPECT_LT(seconds, 5.0);
  std::printf("as fast as possible: 300 frames in %.3f s (%.0f frames/s)\n", seconds,
              300 / seconds);
  const StreamStats stats = server_->stream_stats();
  EXPECT_GE(stats.frames, 300u);
  EXPECT_GT(stats.latency_p50_ms, 0.0);
}

}  // namespace
}  // namespace samp::server::testing
