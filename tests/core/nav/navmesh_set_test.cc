#include <cstddef>
#include <limits>
#include <string>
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

constexpr size_t kNoColumnBound = std::numeric_limits<size_t>::max();

size_t Columns(const NavInput& input, float radius) {
  return static_cast<size_t>(HeightfieldSizeFor(input.bounds, Agent(radius), {}).columns());
}

TEST(NavMeshSetTest, BuildsOnceForEachSizeRoundedToACentimetre) {
  NavMeshSet set(Room(), NavBuildOptions{}, 4, kNoColumnBound);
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
  NavMeshSet set(Room(), NavBuildOptions{}, 2, kNoColumnBound);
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
  NavMeshSet set(closet.Input(), NavBuildOptions{}, 1, kNoColumnBound);
  auto too_wide = set.Get(Agent(0.6f));
  EXPECT_EQ(too_wide.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(too_wide.status()), ::testing::StartsWith("input.walkable: no navigable floor"));
  EXPECT_TRUE(set.Get(Agent(0.2f)).ok());
}

// The agent sizes together may not exceed the column bound: a new size is
// refused before its build, naming the figures; the sizes built stay.
TEST(NavMeshSetTest, RefusesANewSizeWhoseColumnsExceedTheSceneBound) {
  const NavInput room = Room();
  // 0.15 m has finer cells (0.05 m) than 0.25 m (1/12 m): more columns.
  ASSERT_GT(Columns(room, 0.15f), Columns(room, 0.25f));
  NavMeshSet set(Room(), NavBuildOptions{}, 8, Columns(room, 0.25f) + Columns(room, 0.3f));
  ASSERT_TRUE(set.Get(Agent(0.25f)).ok());
  auto fine = set.Get(Agent(0.15f));
  EXPECT_EQ(fine.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_THAT(Msg(fine.status()), ::testing::HasSubstr("columns of 0.05 m"));
  EXPECT_THAT(Msg(fine.status()), ::testing::HasSubstr("the 1 agent sizes it has"));
  // Refused without using up the bound: one the same size as 0.25 m fits.
  EXPECT_TRUE(set.Get(Agent(0.3f)).ok());
  auto more = set.Get(Agent(0.35f));
  EXPECT_EQ(more.status().code(), absl::StatusCode::kResourceExhausted);
  EXPECT_TRUE(set.Get(Agent(0.25f)).ok());
}

TEST(NavMeshSetTest, AFailedBuildFreesItsColumns) {
  RoomBuilder closet(0, 0, 1.2f, 1.2f);
  closet.Walls();
  const NavInput input = closet.Input();
  NavMeshSet set(closet.Input(), NavBuildOptions{}, 8, Columns(input, 0.25f));
  // 0.6 m has the same (capped) cell size, and no floor wide enough.
  ASSERT_EQ(Columns(input, 0.6f), Columns(input, 0.25f));
  EXPECT_EQ(set.Get(Agent(0.6f)).status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(set.Get(Agent(0.25f)).ok());
}

TEST(NavMeshSetTest, RejectsAnInvalidAgentNamingTheField) {
  NavMeshSet set(Room(), NavBuildOptions{}, 2, kNoColumnBound);
  auto bad = set.Get(Agent(5.0f));
  EXPECT_EQ(bad.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_THAT(Msg(bad.status()), ::testing::StartsWith("agent.radius"));
}

TEST(NavMeshSetTest, ConcurrentRequestsForOneSizeShareOneMesh) {
  NavMeshSet set(Room(), NavBuildOptions{}, 1, kNoColumnBound);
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
  NavMeshSet set(Room(), NavBuildOptions{}, 3, kNoColumnBound);
  const size_t empty = set.MemoryBytes();
  ASSERT_TRUE(set.Get(Agent(0.2f)).ok());
  const size_t one = set.MemoryBytes();
  ASSERT_TRUE(set.Get(Agent(0.3f)).ok());
  EXPECT_GT(one, empty);
  EXPECT_GT(set.MemoryBytes(), one);
}

}  // namespace
}  // namespace samp::nav
