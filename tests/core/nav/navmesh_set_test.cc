#include <thread>
#include <vector>

#include "core/nav/navmesh.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/core/nav/nav_test_support.h"

namespace samp::nav {
namespace {

using ::samp::nav::testing::RoomBuilder;

NavInput Room() {
  RoomBuilder room(0, 0, 6, 4);
  room.Walls().Box(2.5f, 1.5f, 3.5f, 2.5f, 0.8f);
  return room.Input();
}

AgentParams Agent(float radius) {
  AgentParams agent;
  agent.radius = radius;
  return agent;
}

std::string Msg(const absl::Status& status) { return std::string(status.message()); }

TEST(NavMeshSetTest, BuildsOnceForEachSizeRoundedToACentimetre) {
  NavMeshSet set(Room(), NavBuildOptions{}, 4);
  auto first = set.Get(Agent(0.25f));
  ASSERT_TRUE(first.ok()) << first.status();
  auto again = set.Get(Agent(0.25f));
  auto nearly = set.Get(Agent(0.2549f));
  auto other = set.Get(Agent(0.256f));
  ASSERT_TRUE(again.ok() && nearly.ok() && other.ok());
  EXPECT_EQ(first->get(), again->get());
  EXPECT_EQ(first->get(), nearly->get());
  EXPECT_NE(first->get(), other->get());
  EXPECT_FLOAT_EQ((*other)->agent().radius, 0.26f);
}

TEST(NavMeshSetTest, RefusesANewSizeBeyondMaxVariantsButServesKnownOnes) {
  NavMeshSet set(Room(), NavBuildOptions{}, 2);
  ASSERT_TRUE(set.Get(Agent(0.2f)).ok());
  ASSERT_TRUE(set.Get(Agent(0.3f)).ok());
  auto third = set.Get(Agent(0.4f));
  EXPECT_EQ(third.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(third.status()), ::testing::HasSubstr("limit of 2 variants"));
  EXPECT_TRUE(set.Get(Agent(0.2f)).ok());
}

TEST(NavMeshSetTest, FailedBuildDoesNotUseUpAVariant) {
  RoomBuilder closet(0, 0, 1.2f, 1.2f);
  closet.Walls();
  NavMeshSet set(closet.Input(), NavBuildOptions{}, 1);
  auto too_wide = set.Get(Agent(0.6f));
  EXPECT_EQ(too_wide.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(too_wide.status()), ::testing::StartsWith("input.walkable: no navigable floor"));
  EXPECT_TRUE(set.Get(Agent(0.2f)).ok());
}

TEST(NavMeshSetTest, RejectsAnInvalidAgentNamingTheField) {
  NavMeshSet set(Room(), NavBuildOptions{}, 2);
  auto bad = set.Get(Agent(5.0f));
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(bad.status()), ::testing::StartsWith("agent.radius"));
}

TEST(NavMeshSetTest, ConcurrentRequestsForOneSizeShareOneMesh) {
  NavMeshSet set(Room(), NavBuildOptions{}, 1);
  std::vector<const NavMesh*> got(6, nullptr);
  std::vector<std::thread> threads;
  for (int t = 0; t < 6; ++t) {
    threads.emplace_back([&, t] {
      auto mesh = set.Get(Agent(0.25f));
      if (mesh.ok()) got[t] = mesh->get();
    });
  }
  for (auto& thread : threads) thread.join();
  ASSERT_NE(got[0], nullptr);
  for (const NavMesh* mesh : got) EXPECT_EQ(mesh, got[0]);
}

TEST(NavMeshSetTest, MemoryGrowsWithEachBuiltVariant) {
  NavMeshSet set(Room(), NavBuildOptions{}, 3);
  const size_t empty = set.MemoryBytes();
  ASSERT_TRUE(set.Get(Agent(0.2f)).ok());
  const size_t one = set.MemoryBytes();
  ASSERT_TRUE(set.Get(Agent(0.3f)).ok());
  EXPECT_GT(one, empty);
  EXPECT_GT(set.MemoryBytes(), one);
}

}  // namespace
}  // namespace samp::nav
