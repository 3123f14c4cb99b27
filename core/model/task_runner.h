// How the neural engine uses more than one core: the caller lends it threads.
//
// A batched evaluation is split into a few parallel regions (one per network
// layer); each region is `tasks` independent pieces of work that must all
// finish before the next region starts. `TaskRunner` is that fork-join
// primitive. The engine never creates threads itself: the service passes its
// worker pool (wrapped in a TaskRunner), tests and benchmarks pass a
// `ThreadTeam`, and a null runner means "run everything on the calling
// thread".
//
// Why not Eigen's OpenMP threads: Eigen picks its cache blocking from the
// thread count and the product size, so a character's result would depend on
// the batch it happens to be in, and its threads would fight libtorch's and
// OpenBLAS's for the same two cores (architecture.md).
#ifndef SAMP_CORE_MODEL_TASK_RUNNER_H_
#define SAMP_CORE_MODEL_TASK_RUNNER_H_

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>
#include <vector>

#include "absl/functional/function_ref.h"

namespace samp::model {

class TaskRunner {
 public:
  virtual ~TaskRunner() = default;

  // How many tasks can run at once (>= 1); the engine splits a region into
  // this many tasks.
  virtual int parallelism() const = 0;

  // Calls task(t) once for every t in [0, tasks), possibly concurrently, and
  // returns when all calls have returned. `task` must not call Run on the
  // same runner. Not reentrant: one Run at a time per runner.
  // [Limit: 0 <= tasks <= 65535]
  virtual void Run(int tasks, absl::FunctionRef<void(int task)> task) = 0;
};

// A fixed team of `threads` threads: the caller of Run plus threads - 1
// workers that live as long as the team. Between regions the workers spin
// briefly (a region boundary is microseconds away in a batched evaluation)
// and then sleep on a condition variable, so an idle team costs no CPU.
// Thread safety: Run from one thread at a time.
class ThreadTeam final : public TaskRunner {
 public:
  static constexpr int kMaxThreads = 256;
  static constexpr int kMaxTasks = 0xFFFF;  // per Run

  // Precondition: 1 <= threads <= kMaxThreads.
  explicit ThreadTeam(int threads);
  ~ThreadTeam() override;
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int parallelism() const override { return threads_; }
  void Run(int tasks, absl::FunctionRef<void(int task)> task) override;

 private:
  void WorkerLoop();
  // Runs tasks of region `generation` until none is left (or a newer region
  // has started, which means this one is done).
  void Drain(uint32_t generation);

  const int threads_;
  std::vector<std::thread> workers_;

  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;  // guarded by mutex_
  // The current region: generation (bits 63..32), task count (31..16) and
  // the next task to hand out (15..0), in one word so that a worker can never
  // take a task of one region while reading the bounds of another.
  std::atomic<uint64_t> ticket_{0};
  // Valid while a task of the current region is unfinished: Run returns only
  // after every task has finished, so a worker that took a task may read it.
  const absl::FunctionRef<void(int)>* region_ = nullptr;
  std::atomic<int> unfinished_{0};
};

}  // namespace samp::model

#endif  // SAMP_CORE_MODEL_TASK_RUNNER_H_
