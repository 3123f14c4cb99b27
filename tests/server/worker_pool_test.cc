#include "server/worker_pool.h"

#include <atomic>
#include <thread>
#include <vector>

#include "absl/synchronization/notification.h"
#include "gtest/gtest.h"

namespace samp::server {
namespace {

TEST(WorkerPoolTest, RunsEveryTask) {
  std::atomic<int> ran{0};
  {
    WorkerPool pool(2, 100);
    for (int i = 0; i < 50; ++i) ASSERT_TRUE(pool.Submit([&ran] { ++ran; }).ok());
  }  // the destructor drains
  EXPECT_EQ(ran.load(), 50);
}

TEST(WorkerPoolTest, FullQueueIsResourceExhausted) {
  WorkerPool pool(1, 2);
  absl::Notification started, release;
  ASSERT_TRUE(pool.Submit([&] {
                    started.Notify();
                    release.WaitForNotification();
                  })
                  .ok());
  started.WaitForNotification();  // the only worker is busy; the queue is empty
  EXPECT_TRUE(pool.Submit([] {}).ok());
  EXPECT_TRUE(pool.Submit([] {}).ok());
  EXPECT_EQ(pool.queued(), 2u);
  const absl::Status full = pool.Submit([] {});
  EXPECT_EQ(full.code(), absl::StatusCode::kResourceExhausted) << full;
  release.Notify();
}

TEST(WorkerPoolTest, ShutdownRunsQueuedTasksThenRefusesNewOnes) {
  WorkerPool pool(1, 10);
  absl::Notification started, release;
  std::atomic<int> ran{0};
  ASSERT_TRUE(pool.Submit([&] {
                    started.Notify();
                    release.WaitForNotification();
                  })
                  .ok());
  started.WaitForNotification();
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(pool.Submit([&ran] { ++ran; }).ok());
  std::thread stopper([&pool] { pool.Shutdown(); });
  // Once Shutdown has begun (it then waits for the blocked task), new work
  // is refused. Until then a submission is accepted (a no-op that runs too)
  // or finds the queue full.
  absl::Status status;
  do {
    status = pool.Submit([] {});
    ASSERT_TRUE(status.ok() || absl::IsResourceExhausted(status) || absl::IsUnavailable(status))
        << status;
  } while (!absl::IsUnavailable(status));
  release.Notify();
  stopper.join();
  EXPECT_EQ(ran.load(), 5);
  EXPECT_EQ(pool.queued(), 0u);
  pool.Shutdown();  // idempotent
}

}  // namespace
}  // namespace samp::server
