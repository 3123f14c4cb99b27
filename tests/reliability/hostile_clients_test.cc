// The attacks of docs/reliability.md replayed against a real in-process
// server over real connections: a client that opens StepFrames streams and
// never reads them (raw HTTP/2, raw_http2.h), CloseSession on such a
// stream, many streams on one connection, and a gzip-compressed request.
// Each test failed on the server before its defence and is bounded to a few
// seconds.
#include <chrono>
#include <cstdio>
#include <future>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "grpc/grpc.h"
#include "grpcpp/client_context.h"
#include "grpcpp/create_channel.h"
#include "grpcpp/generic/generic_stub.h"
#include "grpcpp/security/credentials.h"
#include "grpcpp/support/channel_arguments.h"
#include "gtest/gtest.h"
#include "tests/reliability/raw_http2.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

using reliability::NeverReadingCall;

constexpr char kStepFrames[] = "/samp.v1.MotionService/StepFrames";
constexpr samp::v1::Pacing kRealTime = samp::v1::PACING_REAL_TIME;

// Polls `done` every 20 ms until it holds or `timeout` passes.
template <typename Predicate>
bool Eventually(Predicate done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

class HostileClientTest : public ServerTest {
 protected:
  void SetUp() override {}  // each test starts the server it needs

  size_t OpenStreams() const { return server_->stream_stats().streams_open; }
};

TEST_F(HostileClientTest, StreamsWhoseClientNeverReadsAreCancelledAndTheirSessionsFreed) {
  ServerConfig config = TestConfig();
  config.limits.max_streams = 2;
  config.stream_stall_seconds = 2.0;
  StartServer(config);
  const std::string scene = BoxRoomId();
  const std::string a = NewSession(scene, V(-3, 0, 0), 1);
  const std::string b = NewSession(scene, V(3, 0, 0), 2);
  const std::string c = NewSession(scene, V(0, 0, 3), 3);
  NeverReadingCall stall_a, stall_b;
  ASSERT_TRUE(
      stall_a.Start(server_->port(), kStepFrames, Steps(a, 9000, kRealTime).SerializeAsString())
          .ok());
  ASSERT_TRUE(
      stall_b.Start(server_->port(), kStepFrames, Steps(b, 9000, kRealTime).SerializeAsString())
          .ok());
  ASSERT_TRUE(Eventually([&] { return OpenStreams() == 2; }, std::chrono::seconds(2)));
  // Both slots are held: a well-behaved client is refused meanwhile.
  EXPECT_CODE(StepFrames(Steps(c, 3, kRealTime)).status, grpc::StatusCode::RESOURCE_EXHAUSTED,
              "--max_streams");
  // Within the stall timeout (and a margin for a slow machine) both are
  // cancelled and counted.
  EXPECT_TRUE(Eventually([&] { return OpenStreams() == 0; }, std::chrono::seconds(8)))
      << OpenStreams() << " streams still open";
  EXPECT_EQ(server_->stream_stats().streams_stalled, 2u);
  // The slots and the sessions are free again.
  for (const std::string& session : {a, c}) {
    const StreamResult result = StepFrames(Steps(session, 3));
    EXPECT_TRUE(result.status.ok()) << Describe(result.status);
    EXPECT_EQ(result.frames().size(), 3u);
  }
}

TEST_F(HostileClientTest, CloseSessionEndsAStreamWhoseClientNeverReadsAtOnce) {
  ServerConfig config = TestConfig();
  config.stream_stall_seconds = 600.0;  // only the close may end it
  StartServer(config);
  const std::string session = NewSession(BoxRoomId(), V(-3, 0, 0), 1);
  NeverReadingCall stall;
  ASSERT_TRUE(
      stall.Start(server_->port(), kStepFrames, Steps(session, 9000, kRealTime).SerializeAsString())
          .ok());
  ASSERT_TRUE(Eventually([&] { return OpenStreams() == 1; }, std::chrono::seconds(2)));
  const auto closed_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(CloseSession(session).ok());
  EXPECT_TRUE(Eventually([&] { return OpenStreams() == 0; }, std::chrono::seconds(2)))
      << "the stream still holds its slot after CloseSession";
  const auto took = std::chrono::steady_clock::now() - closed_at;
  EXPECT_LT(took, std::chrono::seconds(2));
  EXPECT_EQ(server_->stream_stats().streams_stalled, 0u);  // closed, not stalled
}

TEST_F(HostileClientTest, OneConnectionGetsAtMostItsShareOfTheStreams) {
  ServerConfig config = TestConfig();
  config.limits.max_streams_per_connection = 2;
  StartServer(config);
  const std::string scene = BoxRoomId();
  // Two real-time streams held open on the fixture's connection.
  struct Held {
    grpc::ClientContext context;
    std::unique_ptr<grpc::ClientReader<samp::v1::StepFramesResponse>> reader;
  };
  std::vector<std::unique_ptr<Held>> held;
  for (uint64_t seed : {1, 2}) {
    auto h = std::make_unique<Held>();
    h->context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
    h->reader = stub_->StepFrames(&h->context,
                                  Steps(NewSession(scene, V(-3, 0, 0), seed), 9000, kRealTime));
    samp::v1::StepFramesResponse first;
    ASSERT_TRUE(h->reader->Read(&first));  // admitted and streaming
    held.push_back(std::move(h));
  }
  const std::string third = NewSession(scene, V(3, 0, 0), 3);
  EXPECT_CODE(StepFrames(Steps(third, 3, kRealTime)).status, grpc::StatusCode::RESOURCE_EXHAUSTED,
              "--max_streams_per_connection");
  // Another connection (its own subchannel, not the shared one) may stream.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  auto other = samp::v1::MotionService::NewStub(
      grpc::CreateCustomChannel(address(), grpc::InsecureChannelCredentials(), args));
  const StreamResult result = RunStepFrames(other.get(), Steps(third, 3, kRealTime));
  EXPECT_TRUE(result.status.ok()) << Describe(result.status);
  for (auto& h : held) {
    h->context.TryCancel();
    h->reader->Finish();
  }
}

TEST_F(HostileClientTest, ACompressedRequestIsRefusedBeforeItIsInflated) {
  StartServer(TestConfig());
  // A valid scene whose OBJ carries 32 MiB of blank lines: about 32 KiB
  // once gzip-compressed.
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::SceneObject* padded = request.add_objects();
  padded->set_id("padded");
  padded->set_category(samp::v1::OBJECT_CATEGORY_OBSTACLE);
  samp::v1::MeshFile* file = padded->mutable_mesh()->mutable_file();
  file->set_format(samp::v1::MESH_FORMAT_OBJ);
  file->set_data(BoxObj(3, 0, 3, 4, 1, 4) + std::string(size_t{32} << 20, '\n'));
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(60));
  context.set_compression_algorithm(GRPC_COMPRESS_GZIP);
  samp::v1::SetSceneResponse response;
  const grpc::Status status = stub_->SetScene(&context, request, &response);
  EXPECT_CODE(status, grpc::StatusCode::UNIMPLEMENTED, "'gzip' is disabled");
  ExpectStillServes();
}

// A scene whose one OBJ file is `obj`.
samp::v1::SetSceneRequest OneObjScene(const std::string& obj) {
  samp::v1::SetSceneRequest request = BoxRoom();
  samp::v1::SceneObject* object = request.add_objects();
  object->set_id("hostile");
  object->set_category(samp::v1::OBJECT_CATEGORY_OBSTACLE);
  samp::v1::MeshFile* file = object->mutable_mesh()->mutable_file();
  file->set_format(samp::v1::MESH_FORMAT_OBJ);
  file->set_data(obj);
  return request;
}

TEST_F(HostileClientTest, ErrorsQuoteAShortEscapedExcerptOfWhatTheClientSent) {
  StartServer(TestConfig());
  // A 10 MiB coordinate: the error used to quote it whole, which does not
  // fit in gRPC's trailers (the client saw RESOURCE_EXHAUSTED about
  // metadata instead of the error).
  samp::v1::SetSceneResponse response;
  grpc::Status status =
      SetScene(OneObjScene("v 1 2 " + std::string(10 << 20, 'x') + "\n"), &response);
  EXPECT_CODE(status, grpc::StatusCode::INVALID_ARGUMENT, "(10485760 bytes)");
  EXPECT_LT(status.error_message().size(), 1024u) << status.error_message().substr(0, 2000);
  // Terminal escape sequences come back escaped.
  status = SetScene(OneObjScene("v 1 2 \x1b[2J\x1b[31m\n"), &response);
  EXPECT_CODE(status, grpc::StatusCode::INVALID_ARGUMENT, "'\\x1b[2J\\x1b[31m'");
  EXPECT_EQ(status.error_message().find('\x1b'), std::string::npos);
  ExpectStillServes();
}

// A build nobody waits for any more stops at its next stage: a 200 x 200 m
// floor takes a few seconds (32 M occupancy cells, a 5.8 M cell navmesh);
// its caller gives up after 50 ms.
TEST_F(HostileClientTest, ASceneBuildStopsOnceEveryCallerHasGone) {
  ServerConfig config = TestConfig();
  config.scene_store_bytes = size_t{2} << 30;
  StartServer(config);
  samp::v1::SetSceneRequest request;
  *request.add_objects() =
      BoxObject("floor", samp::v1::OBJECT_CATEGORY_FLOOR, -100, -0.1f, -100, 100, 0, 100);
  *request.add_objects() =
      BoxObject("crate", samp::v1::OBJECT_CATEGORY_OBSTACLE, -1, 0, -1, 1, 1, 1);
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(50));
  samp::v1::SetSceneResponse response;
  EXPECT_EQ(stub_->SetScene(&context, request, &response).error_code(),
            grpc::StatusCode::DEADLINE_EXCEEDED);
  EXPECT_TRUE(
      Eventually([&] { return server_->builds_abandoned() == 1; }, std::chrono::seconds(60)));
  // Nothing was stored; asked again with time to wait, it builds.
  const grpc::Status again = SetScene(request, &response);
  EXPECT_TRUE(again.ok()) << Describe(again);
  EXPECT_FALSE(response.already_present());
  EXPECT_EQ(server_->builds_abandoned(), 1u);
}

// A square floor of `side` metres with a crate on it.
samp::v1::SetSceneRequest SquareFloor(float side) {
  samp::v1::SetSceneRequest request;
  *request.add_objects() = BoxObject("floor", samp::v1::OBJECT_CATEGORY_FLOOR, -side / 2, -0.1f,
                                     -side / 2, side / 2, 0, side / 2);
  *request.add_objects() =
      BoxObject("crate", samp::v1::OBJECT_CATEGORY_OBSTACLE, -1, 0, -1, 1, 1, 1);
  return request;
}

// Each agent size a scene is asked for builds a navmesh of its own, whose
// time grows with its heightfield's columns: 8 sizes on a 200 m floor held
// a worker for 8 x 1.5 s. The scene's sizes together get at most
// --max_nav_scene_columns; here 2.5 times the 480 x 480 columns of a 40 m
// floor (cells of 1/12 m for every radius from 0.25 m up).
TEST_F(HostileClientTest, AScenesAgentSizesTogetherGetAtMostItsColumnBound) {
  ServerConfig config = TestConfig();
  config.limits.max_nav_scene_columns = static_cast<size_t>(2.5 * 480 * 480);
  StartServer(config);
  samp::v1::SetSceneResponse scene;
  ASSERT_TRUE(SetScene(SquareFloor(40), &scene).ok());
  auto plan = [&](float radius) {
    samp::v1::PlanPathRequest request = PathRequest(scene.scene_id(), V(-5, 0, 0), V(5, 0, 0));
    request.mutable_agent()->set_radius(radius);
    samp::v1::PlanPathResponse response;
    return PlanPath(request, &response);
  };
  EXPECT_TRUE(plan(0.3f).ok());  // the second size: 2 x 480 x 480 columns
  EXPECT_CODE(plan(0.35f), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "would bring this scene's navmeshes to 0.7 M columns (the 2 agent sizes it has: "
              "0.5 M), over its limit of 0.6 M; use an agent size it has");
  samp::v1::CreateSessionRequest session;
  session.set_scene_id(scene.scene_id());
  *session.mutable_start_position() = V(-5, 0, 0);
  session.mutable_agent()->set_radius(0.4f);
  samp::v1::CreateSessionResponse created;
  EXPECT_CODE(CreateSession(session, &created), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "over its limit of 0.6 M");
  // The sizes it has still serve.
  EXPECT_TRUE(plan(0.25f).ok());
  EXPECT_TRUE(plan(0.3f).ok());
}

// A scene whose default navmesh alone is over the bound is refused before
// anything is built (the scene stage of a large upload takes seconds),
// naming its extent, the columns, the flag and what to reduce.
TEST_F(HostileClientTest, ASceneTooWideForItsNavmeshBoundIsRefusedBeforeItIsBuilt) {
  ServerConfig config = TestConfig();
  config.limits.max_nav_scene_columns = 1'000'000;
  StartServer(config);
  samp::v1::SetSceneResponse response;
  EXPECT_CODE(SetScene(SquareFloor(200), &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "objects: the scene spans 200 x 200 m, so the navmesh of the default agent needs "
              "2400 x 2400 columns of 0.0833 m (5.8 M), more than the server's limit of 1.0 M "
              "(--max_nav_scene_columns); reduce the scene's horizontal extent");
  // Two crates at opposite corners of a 300 m square, no floor: every
  // object counts.
  samp::v1::SetSceneRequest apart;
  const auto obstacle = samp::v1::OBJECT_CATEGORY_OBSTACLE;
  *apart.add_objects() = BoxObject("a", obstacle, -150, 0, -150, -149, 1, -149);
  *apart.add_objects() = BoxObject("b", obstacle, 149, 0, 149, 150, 1, 150);
  EXPECT_CODE(SetScene(apart, &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "the scene spans 300 x 300 m");
  config.limits.max_nav_heightfield_cells = 500'000;  // one navmesh's bound, checked as early
  StartServer(config);
  EXPECT_CODE(SetScene(SquareFloor(100), &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
              "(1.4 M), more than the server's limit of 0.5 M (--max_nav_heightfield_cells)");
  ExpectStillServes();
}

// Floors stacked above one another cost the square of their count per
// column: 40 slabs over 100 x 100 m (480 triangles) took 148 s and 1.8 GiB
// before the bound on layered work; now they are refused before any is
// rasterised, naming what to reduce.
TEST_F(HostileClientTest, StackedFloorsAreRefusedBeforeTheirNavmeshIsBuilt) {
  StartServer(TestConfig());
  // `slabs` FLOOR slabs over 100 x 100 m, 0.3 m apart.
  auto stacked = [](int slabs) {
    samp::v1::SetSceneRequest request;
    request.set_occupancy_cell_size(0.25f);  // within the occupancy bound
    for (int i = 0; i < slabs; ++i) {
      const float y = 0.3f * static_cast<float>(i);
      *request.add_objects() = BoxObject(absl::StrCat("slab_", i), samp::v1::OBJECT_CATEGORY_FLOOR,
                                         0, y - 0.05f, 0, 100, y, 100);
    }
    return request;
  };
  samp::v1::SetSceneResponse response;
  for (const int slabs : {8, 40}) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_CODE(SetScene(stacked(slabs), &response), grpc::StatusCode::RESOURCE_EXHAUSTED,
                "(options.max_layer_work); reduce the surfaces stacked above one another");
    std::printf("%d stacked 100 m floors refused in %.3f s\n", slabs,
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  // Four are fine (about 93 M of layered work, 1.3 s in BM_NavMesh_StackedSlabs).
  EXPECT_TRUE(SetScene(stacked(4), &response).ok());
  ExpectStillServes();
}

// `bytes` sent as the request of `method`, unparsed: what a broken or
// hostile client puts on the wire.
grpc::Status CallWithRawRequest(grpc::Channel* channel, const std::string& method,
                                const std::string& bytes) {
  grpc::GenericStub stub(channel->shared_from_this());
  grpc::ClientContext context;
  context.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(30));
  const grpc::Slice slice(bytes);
  const grpc::ByteBuffer request(&slice, 1);
  grpc::ByteBuffer response;
  std::promise<grpc::Status> done;
  stub.UnaryCall(&context, method, grpc::StubOptions(), &request, &response,
                 [&done](grpc::Status status) { done.set_value(std::move(status)); });
  return done.get_future().get();
}

TEST_F(HostileClientTest, MalformedRequestsAreInvalidArgumentNamingTheMessage) {
  StartServer(TestConfig());
  struct Case {
    const char* method;
    std::string bytes;
  };
  const Case cases[] = {
      // session_id (field 1, a string) of 5 bytes, 2 sent.
      {"/samp.v1.MotionService/CloseSession", std::string("\x0a\x05"
                                                          "ab",
                                                          4)},
      // A varint that never ends.
      {"/samp.v1.MotionService/SampleGoals", std::string("\x20\xff\xff\xff", 4)},
      // Invalid UTF-8 in a string field.
      {"/samp.v1.MotionService/CreateSession", std::string("\x0a\x02\xff\xfe", 4)},
      // Field number 0.
      {"/samp.v1.MotionService/PlanPath", std::string("\x00\x01", 2)},
      // A server-streaming call, truncated.
      {"/samp.v1.MotionService/StepFrames", std::string("\x0a\x09sess", 6)},
  };
  for (const Case& c : cases) {
    const grpc::Status status = CallWithRawRequest(channel_.get(), c.method, c.bytes);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT)
        << c.method << ": " << Describe(status);
    EXPECT_THAT(status.error_message(), ::testing::HasSubstr("request: not a valid samp.v1."))
        << c.method;
  }
  // A method that does not exist is still UNIMPLEMENTED.
  EXPECT_EQ(CallWithRawRequest(channel_.get(), "/samp.v1.MotionService/Nope", "").error_code(),
            grpc::StatusCode::UNIMPLEMENTED);
  ExpectStillServes();
}

}  // namespace
}  // namespace samp::server::testing
