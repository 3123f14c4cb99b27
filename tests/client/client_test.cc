// The client library against an in-process server over a real loopback
// channel: what a game engine sees.
#include "samp/client/client.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/config.h"
#include "server/server.h"
#include "tests/client/test_room.h"

namespace samp::client {
namespace {

using testing::Box;
using testing::Floor;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using testing::kHalfRoom;
using testing::kObstacleMax;
using testing::kObstacleMin;
using ::testing::Not;
using testing::Object;
using testing::RoomWithObstacle;

// The same box as Wavefront OBJ text: six quads, fan-triangulated by the
// server into the 12 triangles of testing::Box.
std::string BoxObj(const Vec3& min, const Vec3& max) {
  std::string obj = "# box\n";
  for (int i = 0; i < 8; ++i) {
    obj += "v " + std::to_string(i & 1 ? max.x : min.x) + " " +
           std::to_string(i & 2 ? max.y : min.y) + " " + std::to_string(i & 4 ? max.z : min.z) +
           "\n";
  }
  obj += "f 1 5 7 3\nf 2 4 8 6\nf 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n";
  return obj;
}

constexpr Vec3 kStart{-2.0f, 0.0f, 0.0f};
constexpr Vec3 kGoal{2.0f, 0.0f, 0.0f};

float Distance(const Vec3& a, const Vec3& b) { return std::hypot(a.x - b.x, a.y - b.y, a.z - b.z); }

// True if the segment a-b, sampled every centimetre, enters the obstacle's
// footprint (shrunk by `margin` so that grazing a corner does not count).
bool CrossesObstacle(const Vec3& a, const Vec3& b, float margin) {
  const int steps = std::max(1, static_cast<int>(Distance(a, b) / 0.01f));
  for (int i = 0; i <= steps; ++i) {
    const float t = static_cast<float>(i) / steps;
    const float x = a.x + t * (b.x - a.x);
    const float z = a.z + t * (b.z - a.z);
    if (x > kObstacleMin.x + margin && x < kObstacleMax.x - margin && z > kObstacleMin.z + margin &&
        z < kObstacleMax.z - margin) {
      return true;
    }
  }
  return false;
}

// Checks a path from kStart to kGoal in RoomWithObstacle.
void ExpectDetourAroundObstacle(const Path& path) {
  EXPECT_FALSE(path.partial);
  ASSERT_GE(path.waypoints.size(), 3u) << "a straight line would cross the obstacle";
  EXPECT_LT(Distance(path.waypoints.front(), kStart), 0.1f);
  EXPECT_LT(Distance(path.waypoints.back(), kGoal), 0.1f);
  EXPECT_LT(path.goal_distance, 0.1f);
  float length = 0;
  for (size_t i = 1; i < path.waypoints.size(); ++i) {
    const Vec3& a = path.waypoints[i - 1];
    const Vec3& b = path.waypoints[i];
    length += Distance(a, b);
    EXPECT_FALSE(CrossesObstacle(a, b, 0.05f)) << "segment " << i;
  }
  EXPECT_NEAR(path.length, length, 1e-3f * length + 1e-3f);
  // Around an end of the obstacle: at least 2 * sqrt(2^2 + 2^2).
  EXPECT_GT(path.length, 5.6f);
}

server::ServerConfig TestConfig() {
  server::ServerConfig config;
  config.host = "127.0.0.1";
  config.port = 0;
  config.worker_threads = 2;
  config.shutdown_grace_seconds = 1.0;
  return config;
}

class ClientTest : public ::testing::Test {
 protected:
  void SetUp() override { StartServer(TestConfig()); }

  void StartServer(const server::ServerConfig& config) {
    absl::StatusOr<std::unique_ptr<server::Server>> server = server::Server::Start(config);
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = *std::move(server);
    ClientOptions options;
    options.timeout_seconds = 60;
    client_ = Client::Connect("127.0.0.1:" + std::to_string(server_->port()), options);
    ASSERT_NE(client_, nullptr);
  }

  std::string UploadRoom() {
    const Result<SceneInfo> info = client_->SetScene(RoomWithObstacle());
    EXPECT_TRUE(info.ok()) << info.error().message;
    return info.ok() ? info.value().scene_id : "";
  }

  std::unique_ptr<server::Server> server_;
  std::unique_ptr<Client> client_;
};

TEST_F(ClientTest, SetSceneFromTriangleArraysReportsTheBuiltScene) {
  const Result<SceneInfo> info = client_->SetScene(RoomWithObstacle());
  ASSERT_TRUE(info.ok()) << info.error().message;
  const SceneInfo& scene = info.value();
  EXPECT_THAT(scene.scene_id, Not(IsEmpty()));
  EXPECT_FALSE(scene.already_present);
  EXPECT_EQ(scene.triangle_count, 24u);
  EXPECT_EQ(scene.interactable_objects, 0u);
  EXPECT_NEAR(scene.bounds_min.x, -kHalfRoom, 1e-4f);
  EXPECT_NEAR(scene.bounds_min.y, -0.1f, 1e-4f);
  EXPECT_NEAR(scene.bounds_max.y, kObstacleMax.y, 1e-4f);
  EXPECT_NEAR(scene.bounds_max.z, kHalfRoom, 1e-4f);
  ASSERT_EQ(scene.repairs.size(), 2u);
  for (const RepairReport& report : scene.repairs) {
    EXPECT_EQ(report.input_triangles, 12u) << report.object_id;
    EXPECT_EQ(report.output_triangles, 12u) << report.object_id;
    EXPECT_EQ(report.flipped_faces, 0u) << report.object_id;
    EXPECT_TRUE(report.consistently_oriented) << report.object_id;
  }
}

TEST_F(ClientTest, PlanPathGoesAroundTheObstacle) {
  const std::string scene_id = UploadRoom();
  const Result<Path> path = client_->PlanPath(scene_id, kStart, kGoal);
  ASSERT_TRUE(path.ok()) << path.error().message;
  ExpectDetourAroundObstacle(path.value());
}

TEST_F(ClientTest, ObjMeshFileObstacleIsImportedAndAvoided) {
  SceneSpec scene;
  scene.objects.push_back(Floor());
  ObjectSpec obstacle;
  obstacle.id = "obj_obstacle";
  obstacle.category = ObjectCategory::kObstacle;
  // Authored in centimetres with +Z up, as many exporters write: unit_scale
  // and up_axis must bring it back to kObstacleMin..Max. Z-up (x, y, z) maps
  // to Y-up (x, z, -y), so the file's z in [0, 100] becomes y in [0, 1] and
  // its y in [-200, 200] becomes z in [-2, 2].
  obstacle.mesh = MeshFile{MeshFormat::kObj, BoxObj({-25, -200, 0}, {25, 200, 100})};
  obstacle.unit_scale = 0.01f;
  obstacle.up_axis = UpAxis::kZ;
  scene.objects.push_back(obstacle);

  const Result<SceneInfo> info = client_->SetScene(scene);
  ASSERT_TRUE(info.ok()) << info.error().message;
  ASSERT_EQ(info.value().repairs.size(), 2u);
  const RepairReport& report = info.value().repairs[1];
  EXPECT_EQ(report.object_id, "obj_obstacle");
  EXPECT_EQ(report.input_triangles, 12u);
  EXPECT_NEAR(info.value().bounds_max.y, 1.0f, 1e-4f);

  const Result<Path> path = client_->PlanPath(info.value().scene_id, kStart, kGoal);
  ASSERT_TRUE(path.ok()) << path.error().message;
  ExpectDetourAroundObstacle(path.value());
}

TEST_F(ClientTest, SameSceneGetsTheSameIdAndADifferentSceneAnother) {
  const Result<SceneInfo> first = client_->SetScene(RoomWithObstacle());
  const Result<SceneInfo> second = client_->SetScene(RoomWithObstacle());
  ASSERT_TRUE(first.ok()) << first.error().message;
  ASSERT_TRUE(second.ok()) << second.error().message;
  EXPECT_EQ(second.value().scene_id, first.value().scene_id);
  EXPECT_FALSE(first.value().already_present);
  EXPECT_TRUE(second.value().already_present);

  SceneSpec moved = RoomWithObstacle();
  moved.objects[1].translation = {0.5f, 0, 0};
  const Result<SceneInfo> third = client_->SetScene(moved);
  ASSERT_TRUE(third.ok()) << third.error().message;
  EXPECT_NE(third.value().scene_id, first.value().scene_id);
  EXPECT_FALSE(third.value().already_present);
}

TEST_F(ClientTest, GoalInsideAnObstacleEndsNextToIt) {
  const std::string scene_id = UploadRoom();
  const Vec3 inside{0, 0, 0};
  const Result<Path> path = client_->PlanPath(scene_id, kStart, inside);
  ASSERT_TRUE(path.ok()) << path.error().message;
  ASSERT_FALSE(path.value().waypoints.empty());
  const Vec3& end = path.value().waypoints.back();
  EXPECT_FALSE(end.x > kObstacleMin.x && end.x < kObstacleMax.x && end.z > kObstacleMin.z &&
               end.z < kObstacleMax.z)
      << "the path ends inside the obstacle";
  EXPECT_GT(path.value().goal_distance, 0.2f);
  EXPECT_NEAR(path.value().goal_distance, std::hypot(end.x - inside.x, end.z - inside.z), 1e-3f);
}

TEST_F(ClientTest, GoalInsideAClosedRingOfWallsGivesAPartialPath) {
  SceneSpec scene;
  scene.objects.push_back(Floor());
  // A 2 x 2 m pen around (1.5, 1.5), walls 0.2 m thick and 1.5 m high.
  const float lo = 0.5f, hi = 2.5f, t = 0.2f, h = 1.5f;
  scene.objects.push_back(
      Object("pen_s", ObjectCategory::kWall, Box({lo, 0, lo}, {hi, h, lo + t})));
  scene.objects.push_back(
      Object("pen_n", ObjectCategory::kWall, Box({lo, 0, hi - t}, {hi, h, hi})));
  scene.objects.push_back(
      Object("pen_w", ObjectCategory::kWall, Box({lo, 0, lo}, {lo + t, h, hi})));
  scene.objects.push_back(
      Object("pen_e", ObjectCategory::kWall, Box({hi - t, 0, lo}, {hi, h, hi})));
  const Result<SceneInfo> info = client_->SetScene(scene);
  ASSERT_TRUE(info.ok()) << info.error().message;

  const Vec3 pen_centre{1.5f, 0, 1.5f};
  const Result<Path> path = client_->PlanPath(info.value().scene_id, {-2, 0, -2}, pen_centre);
  ASSERT_TRUE(path.ok()) << path.error().message;
  EXPECT_TRUE(path.value().partial);
  EXPECT_GT(path.value().goal_distance, 1.0f - t);
}

TEST_F(ClientTest, UnknownSceneIsNotFound) {
  const Result<Path> path = client_->PlanPath("no-such-scene", kStart, kGoal);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().code, ErrorCode::kNotFound);
  EXPECT_THAT(path.error().message, Not(IsEmpty()));
}

TEST_F(ClientTest, NanGoalIsAnInvalidArgumentNamingTheGoal) {
  const std::string scene_id = UploadRoom();
  const Vec3 nan_goal{std::numeric_limits<float>::quiet_NaN(), 0, 0};
  const Result<Path> path = client_->PlanPath(scene_id, kStart, nan_goal);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(path.error().message, HasSubstr("goal"));
}

TEST_F(ClientTest, GoalOutsideTheSceneIsAnInvalidArgumentNamingTheGoal) {
  const std::string scene_id = UploadRoom();
  const Result<Path> path = client_->PlanPath(scene_id, kStart, {kHalfRoom + 5, 0, 0});
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(path.error().message, HasSubstr("goal"));
}

TEST_F(ClientTest, MalformedMeshIsAnInvalidArgumentNamingTheObject) {
  SceneSpec scene = RoomWithObstacle();
  std::get<TriangleArrays>(scene.objects[1].mesh).indices.back() = 99;  // out of range
  const Result<SceneInfo> info = client_->SetScene(scene);
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.error().code, ErrorCode::kInvalidArgument);
  EXPECT_THAT(info.error().message, HasSubstr("objects[1]"));
}

TEST_F(ClientTest, SceneOverAServerLimitIsResourceExhausted) {
  server::ServerConfig config = TestConfig();
  config.limits.max_objects = 1;
  StartServer(config);
  const Result<SceneInfo> info = client_->SetScene(RoomWithObstacle());
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.error().code, ErrorCode::kResourceExhausted);
  EXPECT_THAT(info.error().message, Not(IsEmpty()));
}

TEST_F(ClientTest, DrainingServerIsUnavailable) {
  const std::string scene_id = UploadRoom();
  server_->Shutdown(/*grace_seconds=*/1.0);
  const Result<Path> path = client_->PlanPath(scene_id, kStart, kGoal);
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().code, ErrorCode::kUnavailable) << path.error().message;
}

TEST_F(ClientTest, ClientIsUsableFromSeveralThreadsAtOnce) {
  const std::string scene_id = UploadRoom();
  const Result<Path> reference = client_->PlanPath(scene_id, kStart, kGoal);
  ASSERT_TRUE(reference.ok()) << reference.error().message;

  constexpr int kThreads = 8;
  constexpr int kCallsPerThread = 25;
  std::vector<int> failures(kThreads, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kCallsPerThread; ++i) {
        if (t % 4 == 0 && i % 5 == 0) {
          // Interleave uploads of the same scene: same id, no disturbance.
          const Result<SceneInfo> info = client_->SetScene(RoomWithObstacle());
          if (!info.ok() || info.value().scene_id != scene_id) ++failures[t];
          continue;
        }
        const Result<Path> path = client_->PlanPath(scene_id, kStart, kGoal);
        if (!path.ok() || path.value().length != reference.value().length ||
            path.value().waypoints.size() != reference.value().waypoints.size()) {
          ++failures[t];
        }
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  for (int t = 0; t < kThreads; ++t) EXPECT_EQ(failures[t], 0) << "thread " << t;
}

TEST(ClientConnectTest, UnreachableServerIsUnavailableWithinTheTimeout) {
  ClientOptions options;
  options.timeout_seconds = 3;
  // Nothing listens on port 1 here: connecting is refused at once.
  const std::unique_ptr<Client> client = Client::Connect("127.0.0.1:1", options);
  const auto start = std::chrono::steady_clock::now();
  const Result<Path> path = client->PlanPath("any", kStart, kGoal);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(path.ok());
  EXPECT_EQ(path.error().code, ErrorCode::kUnavailable) << path.error().message;
  EXPECT_LT(seconds, options.timeout_seconds + 1.0);
}

// A TCP socket that listens but never accepts: the kernel completes the
// handshake, but no HTTP/2 settings frame ever comes back.
class SilentListener {
 public:
  SilentListener() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    socklen_t len = sizeof(addr);
    if (fd_ < 0 || bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0 ||
        listen(fd_, 16) != 0 || getsockname(fd_, reinterpret_cast<sockaddr*>(&addr), &len) != 0) {
      return;
    }
    port_ = ntohs(addr.sin_port);
  }
  ~SilentListener() {
    if (fd_ >= 0) close(fd_);
  }
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

TEST(ClientConnectTest, SilentServerFailsAtTheDeadline) {
  SilentListener listener;
  ASSERT_NE(listener.port(), 0) << "cannot listen on loopback";
  ClientOptions options;
  options.timeout_seconds = 1;
  const std::unique_ptr<Client> client =
      Client::Connect("127.0.0.1:" + std::to_string(listener.port()), options);
  const auto start = std::chrono::steady_clock::now();
  const Result<SceneInfo> info = client->SetScene(RoomWithObstacle());
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_FALSE(info.ok());
  EXPECT_EQ(info.error().code, ErrorCode::kDeadlineExceeded) << info.error().message;
  EXPECT_GT(seconds, 0.9 * options.timeout_seconds);
  EXPECT_LT(seconds, options.timeout_seconds + 1.0);
}

TEST(ClientVersionTest, MatchesTheHeaders) { EXPECT_STREQ(Version(), SAMP_CLIENT_VERSION); }

TEST(ErrorCodeNameTest, NamesEveryCode) {
  EXPECT_STREQ(ErrorCodeName(ErrorCode::kInvalidArgument), "INVALID_ARGUMENT");
  EXPECT_STREQ(ErrorCodeName(ErrorCode::kUnavailable), "UNAVAILABLE");
  EXPECT_STREQ(ErrorCodeName(ErrorCode::kUnauthenticated), "UNAUTHENTICATED");
  EXPECT_STREQ(ErrorCodeName(static_cast<ErrorCode>(99)), "UNKNOWN");
}

}  // namespace
}  // namespace samp::client
