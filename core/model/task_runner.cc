#include "core/model/task_runner.h"

#include <cstdio>
#include <cstdlib>

namespace samp::model {
namespace {

// Spinning covers the gap between two layers of one evaluation (tens of
// microseconds); beyond it a waiting thread sleeps or yields so that a
// machine shared with other work is not burnt on busy-waiting.
constexpr int kSpinIterations = 20000;

inline void CpuRelax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

constexpr uint64_t Ticket(uint32_t generation, int tasks, int next) {
  return (uint64_t{generation} << 32) | (static_cast<uint64_t>(tasks) << 16) |
         static_cast<uint64_t>(next);
}
constexpr uint32_t GenerationOf(uint64_t ticket) { return static_cast<uint32_t>(ticket >> 32); }
constexpr int TasksOf(uint64_t ticket) { return static_cast<int>((ticket >> 16) & 0xFFFF); }
constexpr int NextOf(uint64_t ticket) { return static_cast<int>(ticket & 0xFFFF); }

}  // namespace

ThreadTeam::ThreadTeam(int threads) : threads_(threads) {
  if (threads < 1 || threads > kMaxThreads) {
    std::fprintf(stderr, "samp::model::ThreadTeam: threads is %d, must be in [1, %d]\n", threads,
                 kMaxThreads);
    std::abort();
  }
  workers_.reserve(threads - 1);
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void ThreadTeam::Run(int tasks, absl::FunctionRef<void(int task)> task) {
  if (tasks < 0 || tasks > kMaxTasks) {
    std::fprintf(stderr, "samp::model::ThreadTeam::Run: tasks is %d, must be in [0, %d]\n", tasks,
                 kMaxTasks);
    std::abort();
  }
  if (tasks == 0) return;
  if (workers_.empty() || tasks == 1) {
    for (int t = 0; t < tasks; ++t) task(t);
    return;
  }
  const uint32_t generation = GenerationOf(ticket_.load(std::memory_order_relaxed)) + 1;
  region_ = &task;
  unfinished_.store(tasks, std::memory_order_relaxed);
  {
    // Under the mutex, so that a worker that has just found no new region
    // and is about to sleep cannot miss this one.
    std::lock_guard<std::mutex> lock(mutex_);
    ticket_.store(Ticket(generation, tasks, 0), std::memory_order_release);
  }
  wake_.notify_all();
  Drain(generation);
  for (int spin = 0; unfinished_.load(std::memory_order_acquire) != 0; ++spin) {
    if (spin < kSpinIterations) {
      CpuRelax();
    } else {
      std::this_thread::yield();
    }
  }
  region_ = nullptr;
}

void ThreadTeam::Drain(uint32_t generation) {
  uint64_t ticket = ticket_.load(std::memory_order_acquire);
  while (GenerationOf(ticket) == generation && NextOf(ticket) < TasksOf(ticket)) {
    if (!ticket_.compare_exchange_weak(ticket, ticket + 1, std::memory_order_acq_rel,
                                       std::memory_order_acquire)) {
      continue;  // `ticket` now holds the current value
    }
    (*region_)(NextOf(ticket));
    unfinished_.fetch_sub(1, std::memory_order_acq_rel);
    ticket = ticket_.load(std::memory_order_acquire);
  }
}

void ThreadTeam::WorkerLoop() {
  uint32_t seen = GenerationOf(ticket_.load(std::memory_order_acquire));
  for (;;) {
    uint32_t generation = GenerationOf(ticket_.load(std::memory_order_acquire));
    for (int spin = 0; generation == seen && spin < kSpinIterations; ++spin) {
      CpuRelax();
      generation = GenerationOf(ticket_.load(std::memory_order_acquire));
    }
    if (generation == seen) {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] {
        return stopping_ || GenerationOf(ticket_.load(std::memory_order_acquire)) != seen;
      });
      if (stopping_) return;
      generation = GenerationOf(ticket_.load(std::memory_order_acquire));
    }
    seen = generation;
    Drain(generation);
  }
}

}  // namespace samp::model
