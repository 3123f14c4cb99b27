// A soak: many rounds, each uploading a scene no round uploaded before,
// opening sessions on it, streaming frames as fast as possible and closing
// them, against a real in-process server with a small scene store. The
// process's resident set after a warm-up and at the end is printed, and the
// test fails if it grew by more than a loose bound: scenes must be evicted
// and counted (floor map included), sessions and streams freed. Bounded to
// well under a minute on 2 cores.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "gtest/gtest.h"
#include "tests/server/server_fixture.h"
#include "tests/server/test_scenes.h"

namespace samp::server::testing {
namespace {

constexpr size_t kStoreMiB = 8;

// Resident set now (/proc/self/statm), MiB.
double ResidentMiB() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1 << 20);
}

// A 20 x 20 m floor (a 400 x 400 cell floor map, 240 x 240 navmesh columns)
// with a crate that `round` moves, so every round's scene is new.
samp::v1::SetSceneRequest RoundScene(int round) {
  samp::v1::SetSceneRequest request;
  *request.add_objects() =
      BoxObject("floor", samp::v1::OBJECT_CATEGORY_FLOOR, -10, -0.1f, -10, 10, 0, 10);
  const float x = -8.0f + 0.01f * static_cast<float>(round % 1000);
  *request.add_objects() =
      BoxObject("crate", samp::v1::OBJECT_CATEGORY_OBSTACLE, x, 0, 2, x + 1, 1, 3);
  return request;
}

class SoakTest : public ServerTest {
 protected:
  void SetUp() override {
    ServerConfig config = TestConfig();
    // 0.76 MB a scene (its floor map 0.64 MB): the store holds about ten
    // and evicts the rest.
    config.scene_store_bytes = kStoreMiB << 20;
    StartServer(config);
  }

  // One round: a new scene, two sessions each streaming `frames` frames as
  // fast as possible at once, both closed.
  void Round(int round, uint32_t frames) {
    samp::v1::SetSceneResponse scene;
    const grpc::Status uploaded = SetScene(RoundScene(round), &scene);
    ASSERT_TRUE(uploaded.ok()) << Describe(uploaded);
    ASSERT_FALSE(scene.already_present());
    const std::string a = NewSession(scene.scene_id(), V(-5, 0, -5), 2 * round + 1);
    const std::string b = NewSession(scene.scene_id(), V(5, 0, 5), 2 * round + 2);
    ASSERT_FALSE(a.empty() || b.empty());
    StreamResult first;
    std::thread other([&] { first = RunStepFrames(stub_.get(), Steps(a, frames)); });
    const StreamResult second = StepFrames(Steps(b, frames));
    other.join();
    ASSERT_TRUE(first.status.ok()) << Describe(first.status);
    ASSERT_TRUE(second.status.ok()) << Describe(second.status);
    ASSERT_EQ(first.frames().size(), frames);
    ASSERT_EQ(second.frames().size(), frames);
    ASSERT_TRUE(CloseSession(a).ok());
    ASSERT_TRUE(CloseSession(b).ok());
  }
};

TEST_F(SoakTest, ResidentMemoryStaysFlatOverManyScenesAndSessions) {
  constexpr int kWarmUp = 50;  // the store fills, allocator arenas settle
  constexpr int kRounds = 600;
  constexpr uint32_t kFrames = 30;
  const auto start = std::chrono::steady_clock::now();
  for (int round = 0; round < kWarmUp; ++round) {
    ASSERT_NO_FATAL_FAILURE(Round(round, kFrames));
  }
  const double warm = ResidentMiB();
  for (int round = kWarmUp; round < kWarmUp + kRounds; ++round) {
    ASSERT_NO_FATAL_FAILURE(Round(round, kFrames));
  }
  const double end = ResidentMiB();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "Soak: %d rounds (a new scene, 2 sessions x %u frames, closed) in %.1f s, store %zu MiB; "
      "resident after %d warm-up rounds %.1f MiB, at the end %.1f MiB (%+.1f MiB)\n",
      kWarmUp + kRounds, kFrames, seconds, kStoreMiB, kWarmUp, warm, end, end - warm);
  EXPECT_EQ(server_->open_sessions(), 0u);
  // Loose: the scenes uploaded after the warm-up are 600 x 0.76 MB = 456 MB;
  // kept (a 4 GiB store), the process grew by 470 MiB.
  EXPECT_LT(end - warm, 48.0) << "resident memory grew by " << end - warm << " MiB";
}

}  // namespace
}  // namespace samp::server::testing
