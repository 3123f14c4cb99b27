// The neural engine at the authors' full size (K = 12, 512 hidden, latent 64,
// 15.1 M parameters, 30.2 MFLOP per frame) with random weights, batches of
// 1, 8, 32, 128 and 512 characters, in one run:
//   BM_MotionNet_Stacked      our engine (packed kernel, caller's threads), on
//                             the kernel variant the engine picked
//                             (kernel_isa.h: the best this CPU runs, or
//                             SAMP_KERNEL)
//   BM_MotionNet_Kernel       the same at batch 1, 8 and 128 on two threads,
//                             on each kernel variant this CPU runs
//                             (kernel:2|3|4 = x86-64-v2|v3|v4, kernel:5 =
//                             bf16, v4 with AVX512_BF16's reduced
//                             precision), compared in one run
//   BM_MotionNet_CoreNnStacked  the same stacked form through core/nn's Eigen
//                             products (single-threaded: Eigen without OpenMP)
//   BM_MotionNet_Blended      per-character weight blending (nn::ApplyBlended,
//                             the authors' runtime), characters split over the
//                             same threads
//   BM_MotionNet_Torch*       libtorch on the same weights (built where
//                             libtorch is installed), both thread layouts that
//                             architecture.md allows
// and GoalNet sampling 100 goals per call.
//
//   build/<dir>/bench/motion_net_bench --benchmark_min_time=1
//
// Counters: frames_per_s (characters advanced one frame per second),
// GFLOP_per_s (30.2 MFLOP per frame, every expert counted, for every engine
// alike) and peak_fraction (of the 450 GFLOP/s fp32 peak of our two Zen 5
// cores, architecture.md; bf16 may pass 1, its dot product doing two
// multiply-adds per lane and instruction). The context and each label give
// SAMP_ARCH, the kernel variant, the SIMD instruction sets Eigen compiled in
// and the thread counts.
// SAMP_BENCH_THREADS overrides the thread count (default: the hardware's).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "Eigen/Core"
#include "core/base/seeded_random.h"
#include "core/model/goal_net.h"
#include "core/model/kernel_isa.h"
#include "core/model/latent.h"
#include "core/model/motion_net.h"
#include "core/model/task_runner.h"
#if SAMP_WITH_TORCH
#include "tests/core/model/torch_reference.h"
#endif

namespace {

using samp::model::MotionNet;
using samp::nn::Matrix;

#ifndef SAMP_ARCH_NAME
#define SAMP_ARCH_NAME "unknown"
#endif

constexpr double kPeakFlops = 450e9;  // fp32, two Zen 5 cores (architecture.md)
constexpr int kMaxBatch = 512;

int Threads() {
  if (const char* text = std::getenv("SAMP_BENCH_THREADS")) return std::max(1, std::atoi(text));
  return std::max(1u, std::thread::hardware_concurrency());
}

void Die(const char* what, const absl::Status& status) {
  std::fprintf(stderr, "%s: %s\n", what, std::string(status.message()).c_str());
  std::abort();
}

const MotionNet& Net() {
  static const MotionNet* net = [] {
    auto made = MotionNet::Random(samp::model::MotionNetArchitecture(), 1);
    if (!made.ok()) Die("MotionNet::Random", made.status());
    return made->release();
  }();
  return *net;
}

// Net() packed for `isa` (KernelIsa::kV2 + code - 2), or null where this
// CPU does not run it.
const MotionNet* NetOn(samp::model::KernelIsa isa) {
  static const MotionNet* nets[4] = {};
  const int index = static_cast<int>(isa);
  if (nets[index] == nullptr && samp::model::KernelIsaSupported(isa)) {
    auto made = Net().WithKernel(isa);
    if (!made.ok()) Die("MotionNet::WithKernel", made.status());
    nets[index] = made->release();
  }
  return nets[index];
}

std::string KernelName(const MotionNet& net) {
  return std::string(samp::model::KernelIsaName(net.kernel()));
}

struct Inputs {
  Matrix x, i, z;
};
// kMaxBatch characters; a benchmark uses the first `batch` columns.
const Inputs& AllInputs() {
  static const Inputs* inputs = [] {
    const auto& a = Net().architecture();
    auto* in = new Inputs;
    samp::base::SeededRandom random(2);
    in->x.resize(a.state_size, kMaxBatch);
    in->i.resize(a.interaction_size, kMaxBatch);
    in->z.resize(a.latent_size, kMaxBatch);
    for (int b = 0; b < kMaxBatch; ++b) {
      for (int r = 0; r < a.state_size; ++r) in->x(r, b) = random.Uniform(-2.0f, 2.0f);
      for (int r = 0; r < a.interaction_size; ++r) in->i(r, b) = random.Uniform(-2.0f, 2.0f);
      samp::model::DrawLatent(samp::model::kMotionNetLatentSigma, &random, in->z.col(b));
    }
    return in;
  }();
  return *inputs;
}

samp::model::ThreadTeam& Team() {
  static auto* team = new samp::model::ThreadTeam(Threads());
  return *team;
}

std::string Simd() { return Eigen::SimdInstructionSetsInUse(); }

// What the compiler was allowed to use (Eigen's string above does not name
// AVX2 or FMA in an x86-64-v3 build).
std::string CompilerIsa() {
  std::string isa;
#if defined(__AVX512F__)
  isa += "avx512f ";
#endif
#if defined(__AVX2__)
  isa += "avx2 ";
#endif
#if defined(__FMA__)
  isa += "fma ";
#endif
#if defined(__SSE4_2__)
  isa += "sse4.2 ";
#endif
  isa += "sse2";
  return isa;
}

void SetCounters(benchmark::State& state, int batch, int threads, const std::string& engine) {
  const double frames = static_cast<double>(state.iterations()) * batch;
  const double flops = frames * static_cast<double>(Net().architecture().FlopsPerFrame());
  state.counters["frames_per_s"] = benchmark::Counter(frames, benchmark::Counter::kIsRate);
  state.counters["GFLOP_per_s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsRate);
  state.counters["peak_fraction"] =
      benchmark::Counter(flops / kPeakFlops, benchmark::Counter::kIsRate);
  state.counters["threads"] = threads;
  state.SetLabel(engine + " SAMP_ARCH=" SAMP_ARCH_NAME);
}

void RunStacked(benchmark::State& state, const MotionNet& net, int batch, int threads) {
  const Inputs& in = AllInputs();
  samp::model::ThreadTeam team(threads);
  samp::model::MotionNetScratch scratch;
  Matrix y;
  for (auto _ : state) {
    const absl::Status status = net.Evaluate(in.x.leftCols(batch), in.i.leftCols(batch),
                                             in.z.leftCols(batch), &scratch, &y, &team);
    if (!status.ok()) Die("Evaluate", status);
    benchmark::DoNotOptimize(y.data());
  }
  SetCounters(state, batch, threads, "packed kernel " + KernelName(net));
}

void BM_MotionNet_Stacked(benchmark::State& state) {
  RunStacked(state, Net(), static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
}

// range(1): the kernel variant, 2, 3, 4 for the x86-64 level, 5 for bf16
// (KernelIsa's order).
void BM_MotionNet_Kernel(benchmark::State& state) {
  const auto isa = static_cast<samp::model::KernelIsa>(
      static_cast<int>(samp::model::KernelIsa::kV2) + state.range(1) - 2);
  const MotionNet* net = NetOn(isa);
  if (net == nullptr) {
    state.SkipWithError("this CPU does not run the kernel variant");
    return;
  }
  RunStacked(state, *net, static_cast<int>(state.range(0)), static_cast<int>(state.range(2)));
}

void BM_MotionNet_CoreNnStacked(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const Inputs& in = AllInputs();
  samp::model::MotionNetScratch scratch;
  Matrix y;
  for (auto _ : state) {
    const absl::Status status =
        Net().EvaluateReference(MotionNet::Reference::kStacked, in.x.leftCols(batch),
                                in.i.leftCols(batch), in.z.leftCols(batch), &scratch, &y);
    if (!status.ok()) Die("EvaluateReference", status);
    benchmark::DoNotOptimize(y.data());
  }
  SetCounters(state, batch, 1, "core/nn Eigen stacked");
}

// The characters split into one contiguous share per thread, each share
// evaluated by per-character blending: the authors' method, given the same
// cores as ours.
void BM_MotionNet_Blended(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int threads = std::min(batch, Threads());
  const Inputs& in = AllInputs();
  std::vector<samp::model::MotionNetScratch> scratch(threads);
  std::vector<Matrix> y(threads);
  for (auto _ : state) {
    Team().Run(threads, [&](int t) {
      const int begin = batch * t / threads;
      const int count = batch * (t + 1) / threads - begin;
      const absl::Status status =
          Net().EvaluateBlended(in.x.middleCols(begin, count), in.i.middleCols(begin, count),
                                in.z.middleCols(begin, count), &scratch[t], &y[t]);
      if (!status.ok()) Die("EvaluateBlended", status);
    });
    benchmark::DoNotOptimize(y[0].data());
  }
  SetCounters(state, batch, threads, "per-character blending");
}

#if SAMP_WITH_TORCH
samp::model::torch_reference::TorchMotionNet& TorchNet() {
  static auto* net = new samp::model::torch_reference::TorchMotionNet(Net());
  return *net;
}

// range(1) == 0: torch 1 thread + OpenBLAS `threads`; 1: the reverse.
void BM_MotionNet_Torch(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const int threads = Threads();
  const bool blas_threads = state.range(1) == 0;
  const std::string config = samp::model::torch_reference::ConfigureTorchThreads(
      blas_threads ? 1 : threads, blas_threads ? threads : 1);
  // Torch reads the inputs in place; the slices must be whole matrices.
  const Inputs& all = AllInputs();
  const Matrix x = all.x.leftCols(batch), i = all.i.leftCols(batch), z = all.z.leftCols(batch);
  Matrix y;
  for (auto _ : state) {
    TorchNet().Evaluate(x, i, z, &y);
    benchmark::DoNotOptimize(y.data());
  }
  SetCounters(state, batch, threads, "libtorch: " + config);
}
#endif

void BM_GoalNet_SampleGoals100(benchmark::State& state) {
  static const samp::model::GoalNet* net = [] {
    auto made = samp::model::GoalNet::Random(samp::model::GoalNetArchitecture(), 3);
    if (!made.ok()) Die("GoalNet::Random", made.status());
    return made->release();
  }();
  samp::base::SeededRandom random(4);
  samp::nn::Vector grid(2048);
  for (int j = 0; j < grid.size(); ++j) grid[j] = random.Uniform(-1.0f, 1.0f);
  samp::model::GoalNetScratch scratch;
  Matrix goals;
  for (auto _ : state) {
    const absl::Status status = net->SampleGoals(grid, 100, &random, &scratch, &goals);
    if (!status.ok()) Die("SampleGoals", status);
    benchmark::DoNotOptimize(goals.data());
  }
  state.counters["goals_per_s"] =
      benchmark::Counter(100.0 * state.iterations(), benchmark::Counter::kIsRate);
  state.SetLabel("1 thread, SAMP_ARCH=" SAMP_ARCH_NAME);
}

void Batches(benchmark::internal::Benchmark* b) {
  for (int batch : {1, 8, 32, 128, 512}) b->Arg(batch);
}

}  // namespace

BENCHMARK(BM_MotionNet_Stacked)
    ->ArgsProduct({{1, 8, 32, 128, 512}, {1, 2}})
    ->ArgNames({"batch", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionNet_Kernel)
    ->ArgsProduct({{1, 8, 128}, {2, 3, 4, 5}, {2}})
    ->ArgNames({"batch", "kernel", "threads"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionNet_CoreNnStacked)->Apply(Batches)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MotionNet_Blended)->Apply(Batches)->UseRealTime()->Unit(benchmark::kMillisecond);
#if SAMP_WITH_TORCH
BENCHMARK(BM_MotionNet_Torch)
    ->ArgsProduct({{1, 8, 32, 128, 512}, {0, 1}})
    ->ArgNames({"batch", "torch_intraop"})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
#endif
BENCHMARK(BM_GoalNet_SampleGoals100)->UseRealTime()->Unit(benchmark::kMicrosecond);

int main(int argc, char** argv) {
  benchmark::AddCustomContext("samp_arch", SAMP_ARCH_NAME);
  benchmark::AddCustomContext("kernel", KernelName(Net()));
  benchmark::AddCustomContext("simd", Simd());
  benchmark::AddCustomContext("compiler_isa", CompilerIsa());
  benchmark::AddCustomContext("threads", std::to_string(Threads()));
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
