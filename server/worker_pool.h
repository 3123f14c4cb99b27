// The service's own threads for heavy work (mesh import, scene builds,
// navmesh builds), so that gRPC's callback threads only decode, validate and
// encode.
#ifndef SAMP_SERVER_WORKER_POOL_H_
#define SAMP_SERVER_WORKER_POOL_H_

#include <cstddef>
#include <deque>
#include <functional>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/status/status.h"
#include "absl/synchronization/mutex.h"

namespace samp::server {

// A fixed set of threads running tasks in submission order from a bounded
// queue. Thread-safe.
class WorkerPool {
 public:
  // Starts `threads` (> 0) threads; at most `max_queued` (> 0) tasks wait.
  WorkerPool(int threads, size_t max_queued);
  ~WorkerPool();  // Shutdown()

  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues `task`. Errors: ResourceExhausted when `max_queued` tasks are
  // already waiting (the task is not run), Unavailable after Shutdown().
  absl::Status Submit(std::function<void()> task);

  // Stops accepting tasks, runs every task already queued, joins the threads.
  // Idempotent; must not be called from a pool thread.
  void Shutdown();

  // Tasks waiting (not counting those running).
  size_t queued() const;

 private:
  void Run();

  const size_t max_queued_;
  mutable absl::Mutex mu_;
  std::deque<std::function<void()>> tasks_ ABSL_GUARDED_BY(mu_);
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  std::vector<std::thread> threads_;  // written only by the constructor and Shutdown
  absl::Mutex join_mu_;               // serialises concurrent Shutdown calls
};

}  // namespace samp::server

#endif  // SAMP_SERVER_WORKER_POOL_H_
