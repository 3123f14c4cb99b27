#include "core/model/task_runner.h"

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace samp::model {
namespace {

TEST(ThreadTeamTest, RunsEveryTaskExactlyOncePerRegion) {
  ThreadTeam team(3);
  EXPECT_EQ(team.parallelism(), 3);
  for (int region = 0; region < 2000; ++region) {
    const int tasks = 1 + region % 7;
    std::vector<std::atomic<int>> calls(tasks);
    team.Run(tasks, [&](int t) { calls[t].fetch_add(1); });
    for (int t = 0; t < tasks; ++t) ASSERT_EQ(calls[t].load(), 1) << region << " " << t;
  }
}

TEST(ThreadTeamTest, UsesMoreThanOneThread) {
  ThreadTeam team(2);
  std::set<std::thread::id> seen;
  for (int attempt = 0; attempt < 200 && seen.size() < 2; ++attempt) {
    std::atomic<int> arrived{0};
    std::thread::id ids[2];
    // Each task waits (boundedly) for the other, so both run at once when
    // the team really has two threads.
    team.Run(2, [&](int t) {
      ids[t] = std::this_thread::get_id();
      arrived.fetch_add(1);
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(20);
      while (arrived.load() < 2 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::yield();
      }
    });
    seen.insert(ids[0]);
    seen.insert(ids[1]);
  }
  EXPECT_EQ(seen.size(), 2u);
}

TEST(ThreadTeamTest, OneThreadRunsTasksInOrderOnTheCaller) {
  ThreadTeam team(1);
  std::vector<int> order;
  const std::thread::id caller = std::this_thread::get_id();
  team.Run(4, [&](int t) {
    EXPECT_EQ(std::this_thread::get_id(), caller);
    order.push_back(t);
  });
  EXPECT_EQ(order, (std::vector<int>{0, 1, 2, 3}));
  team.Run(0, [&](int) { ADD_FAILURE() << "no task expected"; });
}

TEST(ThreadTeamTest, WorkersSleepingBetweenRegionsWakeUp) {
  ThreadTeam team(2);
  std::atomic<int> sum{0};
  for (int region = 0; region < 3; ++region) {
    // Long enough for the workers to give up spinning and block.
    std::this_thread::sleep_for(std::chrono::milliseconds(30));
    team.Run(8, [&](int t) { sum.fetch_add(t); });
  }
  EXPECT_EQ(sum.load(), 3 * 28);
}

}  // namespace
}  // namespace samp::model
