// samp-load-bench (issue 7): how many characters this machine keeps at 30
// frames per second, and how late their frames reach a client.
//
// For each network (the shipped MotionNet, and the authors' full-size
// architecture with random weights), a trial of N characters:
//   1. starts an in-process server on loopback with the network injected
//      (ServerModels; a fresh server per trial, so its counters are the
//      trial's), or uses --server=ADDR;
//   2. uploads the demo room and creates N sessions on its floor;
//   3. runs N real-time StepFrames streams at once, each walking in its own
//      direction (a locomote command, so every character moves every frame),
//      over --channels gRPC channels read by --client_threads completion-queue
//      threads;
//   4. after --warmup_seconds, measures for --seconds: the frames each stream
//      received per second, the server's ticks and frames, and each frame's
//      latency.
// N is sustained when every stream received at least 29.5 frames/s over the
// window, every stream ended as asked (its frame budget), and the server
// produced at least 29.5 N frames/s (its ticks kept up). The search doubles N
// from --start until a trial fails, then bisects to --resolution. A trial at
// --latency_characters (100) gives the latency target's figures.
//
// Latency of a frame: from its due time on the server's 30 Hz grid
// (server/frame_scheduler.h: frames are due at epoch + k / 30 s, epoch = the
// scheduler's creation) to the moment the client's completion queue hands it
// over. In-process, the epoch lies inside Server::Start (the scheduler is
// built before gRPC's server), and Start's own start time is used: latencies
// err high by the little time Start spends before it (at most the printed
// "epoch" bracket, Start's whole duration). The client cannot see k: within
// a run of arrivals about a period apart, k goes up by one per frame, and
// the run's first k is the one that makes its fastest frame less than a
// period late; a gap of more than 1.5 periods starts a new run (the server
// skipped a grid point for that stream). So a latency of a period or more
// is seen only where it varies within a run, which a sustained trial (every
// stream at 30 frames/s) makes rare. With --server the epoch is unknown; its
// phase is taken as the start of the band the arrivals' phases form, so
// remote latencies are relative to the fastest frame (which counts as 0). The server's own
// histogram (tick start to write completion, server/stream_stats.h) is
// printed beside.
//
// The client shares the machine with the server: its reading threads' CPU
// time is printed (client_cpu, in cores), and the whole process's (cpu).
//
//   samp-load-bench                             # both networks, search
//   samp-load-bench --models=full --fixed=100,300
//   samp-load-bench --models=full --kernels=v4,bf16   # fp32 against bf16, one run
//   samp-load-bench --server=127.0.0.1:50051 --models=remote
#include <pthread.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "absl/synchronization/mutex.h"
#include "client/cli/scene_spec.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/model/goal_net.h"
#include "core/model/kernel_isa.h"
#include "core/model/motion_net.h"
#include "grpcpp/grpcpp.h"
#include "samp/client/client.h"
#include "samp/v1/samp.grpc.pb.h"
#include "server/client_security.h"
#include "server/config.h"
#include "server/models.h"
#include "server/server.h"

ABSL_FLAG(std::string, server, "",
          "host:port of a running server; empty: a fresh in-process server per trial");
ABSL_FLAG(std::string, tls_cert_file, "",
          "in-process server: its TLS certificate chain (PEM; with --tls_key_file)");
ABSL_FLAG(std::string, tls_key_file, "", "in-process server: its TLS private key (PEM)");
ABSL_FLAG(std::string, tenants_file, "", "in-process server: its tenants file");
ABSL_FLAG(std::string, tls_ca_file, "",
          "client: connect over TLS, verifying against these PEM roots ('system': the system's)");
ABSL_FLAG(std::string, tls_server_name, "",
          "client: the name the server's certificate carries, if not the address's host");
ABSL_FLAG(std::string, token_file, "", "client: a file holding a tenant's bearer token");
ABSL_FLAG(std::string, models, "shipped,full",
          "networks to measure, in-process: 'shipped' (models/motionnet.safetensors) and 'full' "
          "(the authors' architecture, random weights); with --server, one label for the "
          "server's own network");
ABSL_FLAG(std::string, fixed, "",
          "comma-separated character counts to measure instead of searching");
ABSL_FLAG(int, start, 32, "first character count of the search");
ABSL_FLAG(int, max_characters, 2048, "largest character count tried");
ABSL_FLAG(double, resolution, 0.05, "bisect until the bracket is this fraction of N (or 4)");
ABSL_FLAG(int, latency_characters, 100, "the latency trial's character count; 0: none");
ABSL_FLAG(double, warmup_seconds, 2.0, "streaming before the measurement window");
ABSL_FLAG(double, seconds, 4.0, "the measurement window");
ABSL_FLAG(int, client_threads, 1, "completion-queue threads reading the streams");
ABSL_FLAG(int, channels, 4, "gRPC channels (connections) the streams are spread over");
ABSL_FLAG(int, motion_threads, 2, "in-process server: ServerConfig::motion_threads");
ABSL_FLAG(bool, compute_ahead, true, "in-process server: ServerConfig::compute_ahead");
ABSL_FLAG(std::string, kernels, "",
          "in-process: comma-separated MotionNet kernel variants to measure each network on "
          "(v2, v3, v4, bf16; ServerConfig::motion_kernel); empty: the engine's default");

namespace samp::bench {
namespace {

using Clock = std::chrono::steady_clock;
namespace v1 = ::samp::v1;

constexpr double kFramesPerSecond = 30.0;
constexpr double kPeriodNs = 1e9 / kFramesPerSecond;
constexpr double kSustainedFps = 29.5;

int64_t Nanos(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

// gRPC takes deadlines on the system clock only.
std::chrono::system_clock::time_point In(std::chrono::nanoseconds d) {
  return std::chrono::system_clock::now() + d;
}

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "samp-load-bench: %s\n", what.c_str());
  std::exit(1);
}

struct LoadConfig {
  std::string server;  // empty: in-process
  double warmup_seconds = 2.0;
  double seconds = 4.0;
  int client_threads = 1;
  int channels = 4;
  int motion_threads = 2;
  bool compute_ahead = true;
  // TLS and tenants: of the in-process server (empty: plaintext, none) and
  // of the client side (files to reach a server with them).
  std::string tls_cert_file, tls_key_file, tenants_file;
  server::ClientSecurity security;
};

// One StepFrames stream, driven by the completion queue it was started on:
// StartCall, then Read until the server ends the stream, then Finish. Only
// the queue's thread touches it between Start and done().
class StreamReader {
 public:
  StreamReader(v1::MotionService::Stub* stub, grpc::CompletionQueue* cq,
               v1::StepFramesRequest request, std::chrono::system_clock::time_point deadline,
               size_t expected_frames, const server::ClientSecurity& security)
      : stub_(stub), cq_(cq), request_(std::move(request)) {
    context_.set_deadline(deadline);
    security.Authorize(&context_);
    arrivals_ns_.reserve(expected_frames);
  }

  void Start() {
    reader_ = stub_->PrepareAsyncStepFrames(&context_, request_, cq_);
    stage_ = Stage::kStarting;
    reader_->StartCall(this);
  }

  // The completion of this stream's one pending operation.
  void Proceed(bool ok) {
    switch (stage_) {
      case Stage::kStarting:
      case Stage::kReading:
        if (stage_ == Stage::kReading && ok) Take();
        if (ok) {
          stage_ = Stage::kReading;
          reader_->Read(&message_, this);
        } else {
          stage_ = Stage::kFinishing;
          reader_->Finish(&status_, this);
        }
        return;
      case Stage::kFinishing:
        stage_ = Stage::kDone;
        done_.store(true, std::memory_order_release);
        return;
      case Stage::kDone:
        return;
    }
  }

  bool done() const { return done_.load(std::memory_order_acquire); }
  // After done():
  const std::vector<int64_t>& arrivals_ns() const { return arrivals_ns_; }
  const grpc::Status& status() const { return status_; }
  v1::EndReason end_reason() const { return end_reason_; }
  const std::string& end_detail() const { return end_detail_; }

 private:
  enum class Stage { kStarting, kReading, kFinishing, kDone };

  void Take() {
    if (message_.has_frame()) {
      arrivals_ns_.push_back(Nanos(Clock::now()));
    } else if (message_.has_end()) {
      end_reason_ = message_.end().reason();
      end_detail_ = message_.end().detail();
    }
  }

  v1::MotionService::Stub* stub_;
  grpc::CompletionQueue* cq_;
  v1::StepFramesRequest request_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientAsyncReader<v1::StepFramesResponse>> reader_;
  v1::StepFramesResponse message_;
  grpc::Status status_;
  Stage stage_ = Stage::kStarting;
  std::atomic<bool> done_{false};
  std::vector<int64_t> arrivals_ns_;
  v1::EndReason end_reason_ = v1::END_REASON_UNSPECIFIED;
  std::string end_detail_;
};

// Completion-queue threads, one queue each.
class ReaderThreads {
 public:
  explicit ReaderThreads(int count) {
    for (int i = 0; i < count; ++i) queues_.push_back(std::make_unique<grpc::CompletionQueue>());
    for (int i = 0; i < count; ++i) {
      threads_.emplace_back([cq = queues_[i].get()] {
        void* tag = nullptr;
        bool ok = false;
        while (cq->Next(&tag, &ok)) static_cast<StreamReader*>(tag)->Proceed(ok);
      });
    }
  }
  ~ReaderThreads() {
    for (auto& cq : queues_) cq->Shutdown();
    for (std::thread& t : threads_) t.join();
  }
  grpc::CompletionQueue* queue(size_t i) { return queues_[i % queues_.size()].get(); }
  // CPU time the reading threads have used so far. [Units: s]
  double CpuSeconds() {
    double total = 0;
    for (std::thread& t : threads_) {
      clockid_t clock;
      timespec ts;
      if (pthread_getcpuclockid(t.native_handle(), &clock) == 0 && clock_gettime(clock, &ts) == 0) {
        total += ts.tv_sec + 1e-9 * ts.tv_nsec;
      }
    }
    return total;
  }

 private:
  std::vector<std::unique_ptr<grpc::CompletionQueue>> queues_;
  std::vector<std::thread> threads_;
};

double ProcessCpuSeconds() {
  rusage usage;
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + 1e-6 * usage.ru_utime.tv_usec + usage.ru_stime.tv_sec +
         1e-6 * usage.ru_stime.tv_usec;
}

// Nearest-rank percentile of sorted values; 0 for none.
double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const size_t rank = static_cast<size_t>(std::ceil(p / 100.0 * sorted.size()));
  return sorted[std::min(sorted.size() - 1, rank == 0 ? 0 : rank - 1)];
}

struct TrialResult {
  int characters = 0;
  bool sustained = false;
  std::string why_not;  // the first failed condition
  double min_fps = 0;   // delivered frames/s of the slowest stream in the window
  double mean_fps = 0;  // over the streams
  int streams_failed = 0;
  double server_fps = 0;  // frames the server produced per second in the window (in-process)
  double mean_batch = 0;  // frames per tick in the window (in-process)
  double latency_p50_ms = 0, latency_p99_ms = 0, latency_max_ms = 0;  // client side
  double server_p50_ms = 0, server_p99_ms = 0;  // tick start -> write done (whole trial)
  double missed_frames = 0;  // per stream, mean: 30 x window - frames received in it
  double client_cpu = 0;     // reading threads, cores
  double process_cpu = 0;    // whole process, cores
  // Whole process CPU time per frame received in the window (server and
  // client, in-process). [Units: ms]
  double cpu_ms_per_frame = 0;
  double epoch_bracket_ms = 0;
};

// Where characters start: a jittered grid over the demo room's floor, away
// from the walls (some points fall on furniture; CreateSession refuses them
// and the next is tried).
std::vector<v1::Vec3> StartPoints(size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> x(-3.4f, 3.4f), z(-2.4f, 2.4f);
  std::vector<v1::Vec3> points(count);
  for (v1::Vec3& p : points) {
    p.set_x(x(rng));
    p.set_z(z(rng));
  }
  return points;
}

class LoadBench {
 public:
  LoadBench(const LoadConfig& config, std::vector<furniture::PlacedObject> room)
      : config_(config), room_(std::move(room)) {}

  // One trial of `characters` streams; `models` is ignored with --server.
  TrialResult Trial(int characters, const server::ServerModels& models) {
    TrialResult result;
    result.characters = characters;
    std::unique_ptr<server::Server> server;
    int64_t epoch_low_ns = 0;
    std::string address = config_.server;
    if (address.empty()) {
      server::ServerConfig sc;
      sc.host = "127.0.0.1";
      sc.port = 0;
      sc.motion_threads = config_.motion_threads;
      sc.compute_ahead = config_.compute_ahead;
      sc.tls_cert_file = config_.tls_cert_file;
      sc.tls_key_file = config_.tls_key_file;
      sc.tenants_file = config_.tenants_file;
      sc.limits.max_sessions = std::max<size_t>(sc.limits.max_sessions, characters + 16);
      sc.limits.max_streams = std::max<size_t>(sc.limits.max_streams, characters + 16);
      const Clock::time_point before = Clock::now();
      auto started = server::Server::Start(sc, models);
      const Clock::time_point after = Clock::now();
      if (!started.ok()) Die(absl::StrCat("Server::Start: ", started.status().ToString()));
      server = *std::move(started);
      epoch_low_ns = Nanos(before);
      result.epoch_bracket_ms = 1e-6 * (Nanos(after) - Nanos(before));
      address = absl::StrCat("127.0.0.1:", server->port());
    }

    // The scene, through the client library (as a game would upload it).
    client::ClientOptions options;
    if (config_.security.tls) {
      options.tls = client::ClientOptions::Tls{config_.security.root_certificates_pem,
                                               config_.security.server_name};
    }
    options.bearer_token = config_.security.token;
    auto client = client::Client::Connect(address, options);
    auto scene = client->SetScene(cli::ToSceneSpec(room_));
    if (!scene.ok()) Die(absl::StrCat("SetScene: ", scene.error().message));
    const std::string scene_id = scene.value().scene_id;

    std::vector<std::shared_ptr<grpc::Channel>> channels;
    std::vector<std::unique_ptr<v1::MotionService::Stub>> stubs;
    for (int c = 0; c < config_.channels; ++c) {
      grpc::ChannelArguments args;
      // A connection of its own per channel, not one shared subchannel.
      args.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
      channels.push_back(config_.security.Channel(address, args));
      if (!channels.back()->WaitForConnected(In(std::chrono::seconds(10)))) {
        Die(absl::StrCat("cannot connect to ", address));
      }
      stubs.push_back(v1::MotionService::NewStub(channels.back()));
    }

    // Sessions, one after another (setup, not measured).
    std::vector<std::string> sessions;
    const std::vector<v1::Vec3> points = StartPoints(8 * characters, 1000 + characters);
    for (size_t p = 0; p < points.size() && static_cast<int>(sessions.size()) < characters; ++p) {
      v1::CreateSessionRequest request;
      request.set_scene_id(scene_id);
      *request.mutable_start_position() = points[p];
      request.set_start_heading(static_cast<float>(p % 628) * 0.01f);
      request.set_seed(p + 1);
      v1::CreateSessionResponse response;
      grpc::ClientContext context;
      context.set_deadline(In(std::chrono::seconds(10)));
      config_.security.Authorize(&context);
      const grpc::Status status = stubs[0]->CreateSession(&context, request, &response);
      if (status.ok()) {
        sessions.push_back(response.session_id());
      } else if (status.error_code() != grpc::StatusCode::INVALID_ARGUMENT) {
        Die(absl::StrCat("CreateSession: ", status.error_message()));
      }
    }
    if (static_cast<int>(sessions.size()) < characters) {
      Die(absl::StrCat("only ", sessions.size(), " of ", characters,
                       " start points were accepted by CreateSession"));
    }

    const double stream_seconds = config_.warmup_seconds + config_.seconds + 1.0;
    const uint32_t budget = static_cast<uint32_t>(std::ceil(stream_seconds * kFramesPerSecond));
    const std::chrono::nanoseconds stream_limit =
        std::chrono::milliseconds(static_cast<int64_t>(1000 * stream_seconds)) +
        std::chrono::seconds(30);
    const Clock::time_point deadline = Clock::now() + stream_limit;
    ReaderThreads readers(config_.client_threads);
    std::vector<std::unique_ptr<StreamReader>> streams;
    std::mt19937 rng(characters);
    std::uniform_real_distribution<float> angle(0.0f, 6.2831853f);
    for (int i = 0; i < characters; ++i) {
      v1::StepFramesRequest request;
      request.set_session_id(sessions[i]);
      request.set_frame_budget(budget);
      request.set_pacing(v1::PACING_REAL_TIME);
      v1::Command::Locomote* walk = request.mutable_command()->mutable_locomote();
      const float a = angle(rng);
      walk->mutable_direction()->set_x(std::cos(a));
      walk->mutable_direction()->set_z(std::sin(a));
      walk->set_speed(1.0f);
      streams.push_back(std::make_unique<StreamReader>(
          stubs[i % stubs.size()].get(), readers.queue(i), std::move(request), In(stream_limit),
          budget + 2, config_.security));
    }
    for (auto& stream : streams) stream->Start();
    const Clock::time_point started = Clock::now();

    // The window, with the server's counters and the CPU clocks at its ends.
    const auto window_start =
        started + std::chrono::milliseconds(static_cast<int64_t>(1000 * config_.warmup_seconds));
    const auto window_end =
        window_start + std::chrono::milliseconds(static_cast<int64_t>(1000 * config_.seconds));
    std::this_thread::sleep_until(window_start);
    const server::StreamStats stats_start = server ? server->stream_stats() : server::StreamStats();
    const double client_cpu_start = readers.CpuSeconds();
    const double process_cpu_start = ProcessCpuSeconds();
    std::this_thread::sleep_until(window_end);
    const server::StreamStats stats_end = server ? server->stream_stats() : server::StreamStats();
    result.client_cpu = (readers.CpuSeconds() - client_cpu_start) / config_.seconds;
    result.process_cpu = (ProcessCpuSeconds() - process_cpu_start) / config_.seconds;

    for (const auto& stream : streams) {
      while (!stream->done() && Clock::now() < deadline + std::chrono::seconds(5)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
      if (!stream->done()) Die("a stream outlived its deadline");
    }

    if (server) {
      const double frames = static_cast<double>(stats_end.frames - stats_start.frames);
      const double ticks = static_cast<double>(stats_end.ticks - stats_start.ticks);
      result.server_fps = frames / config_.seconds;
      result.mean_batch = ticks > 0 ? frames / ticks : 0.0;
      const server::StreamStats final_stats = server->stream_stats();
      result.server_p50_ms = final_stats.latency_p50_ms;
      result.server_p99_ms = final_stats.latency_p99_ms;
    }
    Summarise(streams, Nanos(window_start), Nanos(window_end), server != nullptr, epoch_low_ns,
              &result);

    if (server) {
      server->Shutdown(0.5);
      server->Wait();
    } else {
      for (const std::string& id : sessions) {
        v1::CloseSessionRequest request;
        request.set_session_id(id);
        v1::CloseSessionResponse response;
        grpc::ClientContext context;
        context.set_deadline(In(std::chrono::seconds(10)));
        config_.security.Authorize(&context);
        stubs[0]->CloseSession(&context, request, &response);  // best effort: they also expire
      }
    }
    return result;
  }

 private:
  void Summarise(const std::vector<std::unique_ptr<StreamReader>>& streams, int64_t window_start,
                 int64_t window_end, bool epoch_known, int64_t epoch_ns,
                 TrialResult* result) const {
    const int n = static_cast<int>(streams.size());
    // The grid's phase without a known epoch: that of the earliest arrival
    // relative to its own grid point (makes the fastest frame 0 late).
    if (!epoch_known) {
      int64_t reference = std::numeric_limits<int64_t>::max();
      for (const auto& s : streams) {
        if (!s->arrivals_ns().empty()) reference = std::min(reference, s->arrivals_ns().front());
      }
      // The arrivals' phases within a period form one band (the latencies'
      // spread), which may wrap around the period's end: the band starts
      // after the widest gap between phases, taken circularly.
      std::vector<double> phases;
      for (const auto& s : streams) {
        for (int64_t a : s->arrivals_ns()) {
          phases.push_back(std::fmod(static_cast<double>(a - reference), kPeriodNs));
        }
      }
      std::sort(phases.begin(), phases.end());
      double start = 0;
      if (!phases.empty()) {
        double widest = phases.front() + kPeriodNs - phases.back();
        start = phases.front();
        for (size_t i = 1; i < phases.size(); ++i) {
          if (phases[i] - phases[i - 1] > widest) {
            widest = phases[i] - phases[i - 1];
            start = phases[i];
          }
        }
      }
      // 1 us early, so that rounding never puts the earliest frame a whole
      // period late.
      epoch_ns = reference + static_cast<int64_t>(start) - 1000;
    }

    std::vector<double> latencies;
    double fps_sum = 0;
    double missed = 0;
    result->min_fps = std::numeric_limits<double>::infinity();
    const double window_seconds = 1e-9 * (window_end - window_start);
    for (const auto& s : streams) {
      if (!s->status().ok() || s->end_reason() != v1::END_REASON_BUDGET_EXHAUSTED) {
        ++result->streams_failed;
        if (result->why_not.empty()) {
          result->why_not = s->status().ok()
                                ? absl::StrCat("a stream ended early (", s->end_detail(), ")")
                                : absl::StrCat("a stream failed: ", s->status().error_message());
        }
      }
      std::vector<int64_t> a;  // the window's arrivals
      for (int64_t t : s->arrivals_ns()) {
        if (t >= window_start && t < window_end) a.push_back(t);
      }
      const double fps = a.size() / window_seconds;
      fps_sum += fps;
      result->min_fps = std::min(result->min_fps, fps);
      missed += std::max(0.0, std::round(window_seconds * kFramesPerSecond) - a.size());
      // Runs of consecutive grid points: a gap of more than 1.5 periods
      // between arrivals is a grid point without a frame (the server skipped
      // ahead, or latency jumped by more than half a period: then the run's
      // own anchor below applies).
      size_t begin = 0;
      while (begin < a.size()) {
        size_t end = begin + 1;
        while (end < a.size() && a[end] - a[end - 1] <= 1.5 * kPeriodNs) ++end;
        // Frame begin + j is due at epoch + (k0 + j) periods; k0 makes the
        // run's fastest frame less than one period late.
        double lowest = std::numeric_limits<double>::infinity();
        for (size_t j = begin; j < end; ++j) {
          lowest = std::min(lowest, static_cast<double>(a[j] - epoch_ns) - (j - begin) * kPeriodNs);
        }
        const double k0 = std::floor(lowest / kPeriodNs);
        for (size_t j = begin; j < end; ++j) {
          const double due = static_cast<double>(epoch_ns) + (k0 + (j - begin)) * kPeriodNs;
          latencies.push_back(1e-6 * (static_cast<double>(a[j]) - due));
        }
        begin = end;
      }
    }
    result->missed_frames = n > 0 ? missed / n : 0.0;
    if (fps_sum > 0) result->cpu_ms_per_frame = 1e3 * result->process_cpu / fps_sum;
    result->mean_fps = n > 0 ? fps_sum / n : 0.0;
    std::sort(latencies.begin(), latencies.end());
    result->latency_p50_ms = Percentile(latencies, 50);
    result->latency_p99_ms = Percentile(latencies, 99);
    result->latency_max_ms = latencies.empty() ? 0.0 : latencies.back();

    if (result->why_not.empty() && result->min_fps < kSustainedFps) {
      result->why_not = absl::StrFormat("slowest stream %.1f frames/s", result->min_fps);
    }
    if (result->why_not.empty() && epoch_known &&
        result->server_fps < kSustainedFps * result->characters) {
      result->why_not = absl::StrFormat("server produced %.0f frames/s of %.0f", result->server_fps,
                                        kFramesPerSecond * result->characters);
    }
    result->sustained = result->why_not.empty();
  }

  LoadConfig config_;
  std::vector<furniture::PlacedObject> room_;
};

void PrintHeader() {
  std::printf("%-12s %6s %-9s %8s %8s %9s %7s %9s %9s %9s %9s %9s %6s %7s %6s %8s %6s  %s\n",
              "model", "chars", "sustained", "min_fps", "mean_fps", "srv_fps", "batch", "lat_p50",
              "lat_p99", "lat_max", "srv_p50", "srv_p99", "missed", "cli_cpu", "cpu", "ms_cpu/f",
              "epoch", "note");
}

void PrintRow(const std::string& model, const TrialResult& r) {
  std::printf(
      "%-12s %6d %-9s %8.2f %8.2f %9.0f %7.1f %9.2f %9.2f %9.2f %9.2f %9.2f %6.2f %7.2f %6.2f "
      "%8.3f %6.2f  %s\n",
      model.c_str(), r.characters, r.sustained ? "yes" : "no", r.min_fps, r.mean_fps, r.server_fps,
      r.mean_batch, r.latency_p50_ms, r.latency_p99_ms, r.latency_max_ms, r.server_p50_ms,
      r.server_p99_ms, r.missed_frames, r.client_cpu, r.process_cpu, r.cpu_ms_per_frame,
      r.epoch_bracket_ms, r.why_not.c_str());
  std::fflush(stdout);
}

struct ModelReport {
  std::string name;
  std::vector<TrialResult> trials;
  int largest_sustained = 0;
  bool capped = false;  // sustained at --max_characters
};

ModelReport Measure(LoadBench& bench, const std::string& name, const server::ServerModels& models,
                    const std::vector<int>& fixed, int start, int max_characters, double resolution,
                    int latency_characters) {
  ModelReport report;
  report.name = name;
  auto run = [&](int n) {
    TrialResult r = bench.Trial(n, models);
    PrintRow(name, r);
    report.trials.push_back(r);
    if (r.sustained) report.largest_sustained = std::max(report.largest_sustained, n);
    return r.sustained;
  };
  if (!fixed.empty()) {
    for (int n : fixed) run(n);
    return report;
  }
  int lo = 0;  // largest sustained so far
  int hi = 0;  // smallest not sustained so far (0: none yet)
  int n = std::min(start, max_characters);
  while (true) {
    if (run(n)) {
      lo = n;
      if (n >= max_characters) {
        report.capped = true;
        break;
      }
      n = std::min(2 * n, max_characters);
    } else {
      hi = n;
      break;
    }
  }
  while (hi > 0 && hi - lo > std::max(4.0, resolution * lo)) {
    const int mid = lo + (hi - lo) / 2;
    if (run(mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  if (latency_characters > 0) {
    const bool measured =
        std::any_of(report.trials.begin(), report.trials.end(),
                    [&](const TrialResult& r) { return r.characters == latency_characters; });
    if (!measured) run(latency_characters);
  }
  return report;
}

server::ServerModels LoadModels(const std::string& name) {
  const server::ServerConfig defaults;
  auto shipped = server::LoadServerModels(defaults);
  if (!shipped.ok()) Die(absl::StrCat("loading the shipped models: ", shipped.status().ToString()));
  if (name == "shipped") return *shipped;
  if (name == "full") {
    auto full = model::MotionNet::Random(model::MotionNetArchitecture(), 7);
    if (!full.ok()) Die(absl::StrCat("MotionNet::Random: ", full.status().ToString()));
    server::ServerModels models = *shipped;
    models.motion_net = std::shared_ptr<const model::MotionNet>(std::move(*full));
    return models;
  }
  Die(absl::StrCat("--models: unknown network '", name, "' (shipped, full)"));
}

std::string Describe(const model::MotionNet& net) {
  const model::MotionNetArchitecture& a = net.architecture();
  return absl::StrFormat("%.2f M parameters, %.1f MFLOP/frame, K=%d, kernel %s",
                         1e-6 * static_cast<double>(a.ParameterCount()),
                         1e-6 * static_cast<double>(a.FlopsPerFrame()), a.experts,
                         model::KernelIsaName(net.kernel()));
}

int Main(int argc, char** argv) {
  // As samp-server does (server/main.cc): no lock-order bookkeeping.
  absl::SetMutexDeadlockDetectionMode(absl::OnDeadlockCycle::kIgnore);
  absl::SetProgramUsageMessage(
      "Characters sustained at 30 fps and frame latency (docs/performance.md, issue 7)");
  absl::ParseCommandLine(argc, argv);
  LoadConfig config;
  config.server = absl::GetFlag(FLAGS_server);
  config.warmup_seconds = absl::GetFlag(FLAGS_warmup_seconds);
  config.seconds = absl::GetFlag(FLAGS_seconds);
  config.client_threads = absl::GetFlag(FLAGS_client_threads);
  config.channels = absl::GetFlag(FLAGS_channels);
  config.motion_threads = absl::GetFlag(FLAGS_motion_threads);
  config.compute_ahead = absl::GetFlag(FLAGS_compute_ahead);
  config.tls_cert_file = absl::GetFlag(FLAGS_tls_cert_file);
  config.tls_key_file = absl::GetFlag(FLAGS_tls_key_file);
  config.tenants_file = absl::GetFlag(FLAGS_tenants_file);
  absl::StatusOr<server::ClientSecurity> security = server::LoadClientSecurity(
      {absl::GetFlag(FLAGS_tls_ca_file), absl::GetFlag(FLAGS_tls_server_name),
       absl::GetFlag(FLAGS_token_file)});
  if (!security.ok()) Die(security.status().ToString());
  config.security = *std::move(security);
  const int start = absl::GetFlag(FLAGS_start);
  const int max_characters = absl::GetFlag(FLAGS_max_characters);
  const double resolution = absl::GetFlag(FLAGS_resolution);
  const int latency_characters = absl::GetFlag(FLAGS_latency_characters);
  if (config.seconds < 1 || config.warmup_seconds < 0) Die("--seconds >= 1, --warmup_seconds >= 0");
  if (config.client_threads < 1 || config.channels < 1) Die("--client_threads, --channels >= 1");
  if (start < 1 || max_characters < start) Die("1 <= --start <= --max_characters");
  std::vector<int> fixed;
  for (absl::string_view part :
       absl::StrSplit(absl::GetFlag(FLAGS_fixed), ',', absl::SkipWhitespace())) {
    int n = 0;
    if (!absl::SimpleAtoi(part, &n) || n < 1) Die(absl::StrCat("--fixed: bad count '", part, "'"));
    fixed.push_back(n);
  }

  auto catalog = furniture::Catalog::Open(std::string(furniture::kDefaultCc0Library));
  if (!catalog.ok()) Die(absl::StrCat("furniture library: ", catalog.status().ToString()));
  auto room = furniture::BuildDemoRoom(**catalog);
  if (!room.ok()) Die(absl::StrCat("demo room: ", room.status().ToString()));
  LoadBench bench(config, *std::move(room));

  std::printf(
      "samp-load-bench: %u hardware threads shared by server and client; %s server; "
      "motion_threads=%d compute_ahead=%s client_threads=%d channels=%d warmup=%.1fs "
      "window=%.1fs\n",
      std::thread::hardware_concurrency(),
      config.server.empty() ? "in-process" : config.server.c_str(), config.motion_threads,
      config.compute_ahead ? "true" : "false", config.client_threads, config.channels,
      config.warmup_seconds, config.seconds);
  std::vector<std::string> kernels =
      absl::StrSplit(absl::GetFlag(FLAGS_kernels), ',', absl::SkipWhitespace());
  if (!kernels.empty() && !config.server.empty()) Die("--kernels: only for an in-process server");
  if (kernels.empty()) kernels.push_back("");  // the engine's default
  std::vector<ModelReport> reports;
  for (absl::string_view part :
       absl::StrSplit(absl::GetFlag(FLAGS_models), ',', absl::SkipWhitespace())) {
    const std::string name(part);
    server::ServerModels loaded;
    if (config.server.empty()) loaded = LoadModels(name);
    for (const std::string& kernel : kernels) {
      server::ServerModels models = loaded;
      std::string label = name;
      if (!kernel.empty()) {
        absl::StatusOr<model::KernelIsa> isa = model::ParseKernelIsa(kernel);
        if (!isa.ok()) Die(absl::StrCat("--kernels: ", isa.status().message()));
        auto repacked = loaded.motion_net->WithKernel(*isa);
        if (!repacked.ok())
          Die(absl::StrCat("--kernels=", kernel, ": ", repacked.status().message()));
        models.motion_net = *std::move(repacked);
        label = absl::StrCat(name, "/", kernel);
      }
      if (config.server.empty()) {
        std::printf("%s: %s\n", label.c_str(), Describe(*models.motion_net).c_str());
      }
      PrintHeader();
      reports.push_back(Measure(bench, label, models, fixed, start, max_characters, resolution,
                                latency_characters));
    }
  }

  std::printf(
      "\nSummary (sustained = every stream >= %.1f frames/s and the server's ticks kept "
      "up; latency = frame due time -> client, ms)\n",
      kSustainedFps);
  // The machine is shared: where the process got less than every core,
  // the CPU time a frame cost at the largest sustained count says how many
  // characters all the cores would carry (an extrapolation, printed as one).
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  std::printf("%-12s %18s %30s %14s %16s\n", "model", "largest sustained",
              absl::StrCat("latency p50/p99 at ", latency_characters).c_str(), "cpu ms/frame",
              absl::StrCat("N if ", cores, " cores").c_str());
  for (const ModelReport& r : reports) {
    std::string latency = "-";
    std::string cost = "-";
    std::string extrapolated = "-";
    for (const TrialResult& t : r.trials) {
      if (t.characters == latency_characters) {
        latency = absl::StrFormat("%.2f / %.2f%s", t.latency_p50_ms, t.latency_p99_ms,
                                  t.sustained ? "" : " (not sustained)");
      }
      // With --server the process is only the client: no extrapolation.
      if (config.server.empty() && t.characters == r.largest_sustained && t.sustained &&
          t.cpu_ms_per_frame > 0) {
        cost = absl::StrFormat("%.3f", t.cpu_ms_per_frame);
        extrapolated =
            absl::StrFormat("%.0f (%.2f used)",
                            1e3 * cores / (kFramesPerSecond * t.cpu_ms_per_frame), t.process_cpu);
      }
    }
    std::printf("%-12s %18s %30s %14s %16s\n", r.name.c_str(),
                absl::StrCat(r.largest_sustained, r.capped ? "+ (cap)" : "").c_str(),
                latency.c_str(), cost.c_str(), extrapolated.c_str());
  }
  return 0;
}

}  // namespace
}  // namespace samp::bench

int main(int argc, char** argv) { return samp::bench::Main(argc, argv); }
