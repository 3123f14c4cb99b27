// The StepFrames streams and the one loop that computes their frames
// (architecture.md, "Scheduling many characters"; docs/sessions.md).
//
// Each tick the loop collects every stream whose character needs a frame
// now - a real-time stream whose next frame is due within the lead (below),
// an as-fast-as-possible stream whose previous write has completed - and
// steps all of them as one motion::BatchStepper batch on the scheduler's own
// threads (a model::ThreadTeam: the loop's thread plus motion_threads - 1
// helpers). An as-fast-as-possible frame is written at once; a real-time one
// at its due time. A stream has at most one write in flight and one more
// frame computed: a real-time stream whose previous write is still in flight
// is stepped with the others (its frame waits for the write) rather than
// later in a batch of its own; one with both slots full is skipped. So a slow
// reader never makes the server hold more than two frames per stream, and a
// late real-time stream gets its frames late instead of a burst.
//
// Real-time frames are due on one 30 Hz grid shared by all streams (so that
// they fall into the same batches): a stream's first frame at the first grid
// point after its start, then one every 1/30 s; a stream that fell more than
// a frame behind skips to the next grid point. Each grid point's frames are
// computed ahead, `lead` before it: twice the recent batch time plus 2 ms, at
// most a period (a whole period before the first batch). So at a grid point
// the loop only starts writes, and a frame's latency (due time to the
// client) is its delivery's, not the batch's; and since the batch runs just
// before the next grid point rather than right after this one, it leaves the
// CPU to the writes in between. The price: a character is up to one frame
// ahead of the last frame its client read when a stream is cancelled.
//
// Thread safety: Start, Wake, Drain, stats are thread-safe; the streams'
// characters are touched only by the loop (and its team) while the stream
// drives the session (SessionStore::Drive).
#ifndef SAMP_SERVER_FRAME_SCHEDULER_H_
#define SAMP_SERVER_FRAME_SCHEDULER_H_

#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "absl/base/thread_annotations.h"
#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"
#include "core/model/task_runner.h"
#include "core/motion/batch.h"
#include "core/motion/character.h"
#include "grpcpp/support/server_callback.h"
#include "samp/v1/samp.pb.h"
#include "server/session_store.h"
#include "server/stream_stats.h"

namespace samp::server {

// A StepFrames call, decoded and validated on the RPC thread.
struct StreamRequest {
  // The call's context (non-null, gRPC's, alive until the reactor's OnDone):
  // a stalled stream is cancelled through it.
  grpc::CallbackServerContext* context = nullptr;
  // The client's connection (ServerContext::peer(), "ipv4:host:port"): the
  // streams of one connection are counted together.
  std::string connection;
  // The caller's tenant (server/tenants.h); "" without tenants, whose
  // streams count only against max_streams.
  std::string tenant;
  std::shared_ptr<Session> session;        // non-null
  std::optional<motion::Command> command;  // unset: go on with the current one
  uint32_t frame_budget = 1;               // [Limit: >= 1]
  bool real_time = true;                   // else as fast as possible
};

class FrameScheduler {
 public:
  using Clock = std::chrono::steady_clock;
  using LogSink = std::function<void(const std::string& line)>;

  struct Options {
    int motion_threads = 2;    // [Limit: 1 .. model::ThreadTeam::kMaxThreads]
    size_t max_streams = 500;  // [Limit: > 0] streams open at once
    // [Limit: > 0] streams open at once on one client connection.
    size_t max_streams_per_connection = 100;
    // [Limit: > 0] streams open at once of one named tenant.
    size_t max_streams_per_tenant = 250;
    // A stream whose write has not completed for this long (its client
    // reads no frame: gone without closing, or hostile) is cancelled, and
    // its slot and session freed; so is one whose session was closed and
    // whose write has not completed close_grace after the close.
    absl::Duration stall_timeout = absl::Seconds(5);
    absl::Duration close_grace = absl::Milliseconds(250);
    // Real-time frames `lead` before their due time (above); false: at it
    // (lead 0), each written as soon as computed.
    bool compute_ahead = true;
    // A stream for a session another stream still drives waits this long for
    // it to end before failing FAILED_PRECONDITION: a client that cancels a
    // stream and at once starts the next one would otherwise race the
    // server's notice of the cancellation.
    absl::Duration takeover_wait = absl::Milliseconds(500);
  };

  // `sessions` must outlive the scheduler. Starts the loop thread and team.
  FrameScheduler(const Options& options, SessionStore* sessions, LogSink log);
  ~FrameScheduler();  // Stop()
  FrameScheduler(const FrameScheduler&) = delete;
  FrameScheduler& operator=(const FrameScheduler&) = delete;

  // The reactor that runs one StepFrames call (gRPC owns it; it deletes
  // itself when done). Over max_streams (or max_streams_per_connection on
  // its connection, or max_streams_per_tenant of its named tenant) it
  // finishes at once with RESOURCE_EXHAUSTED naming the limit; while
  // draining with UNAVAILABLE.
  grpc::ServerWriteReactor<samp::v1::StepFramesResponse>* Start(StreamRequest request);

  // Ends the loop's wait now (e.g. a session was closed: its stream ends).
  void Wake();

  // Refuses new streams (UNAVAILABLE) and ends every open one `grace` from
  // now with END_REASON_SESSION_CLOSED ("server shutting down"). Idempotent
  // (a later call can only bring the end forward).
  void Drain(absl::Duration grace);

  // Finishes every stream still open (UNAVAILABLE, after its write in flight
  // completes) and joins the loop. Call after gRPC has stopped sending calls
  // (grpc::Server::Shutdown), which also makes every write complete.
  // Idempotent.
  void Stop();

  StreamStats stats() const;

 private:
  class Stream;
  friend class Stream;

  void Loop();
  // One pass over the open streams at `now`; returns when the loop should
  // wake next at the latest (Clock::time_point::max() for "when woken").
  Clock::time_point Tick(Clock::time_point now, bool stopping,
                         std::optional<Clock::time_point> drain_at);
  // Begins driving: Drive, SetCommand, queue the skeleton (and plan).
  // kFinished: answered with an error (the stream may be gone already).
  enum class Admission { kRunning, kWaiting, kFinished };
  Admission Admit(Stream* stream, Clock::time_point now);
  void FinishStream(Stream* stream, const grpc::Status& status);
  // The stream no longer counts against the limits (it finishes now).
  void ReleaseSlot(Stream* stream);
  // A write in flight that has waited too long (stall_timeout, or
  // close_grace after its session's close) cancels the call; else the time
  // at which it would, for the loop's wake-up.
  Clock::time_point CancelIfStalled(Stream* stream, Clock::time_point now);
  void WriteEnd(Stream* stream, samp::v1::EndReason reason, std::string detail);
  // Steps the batch; each frame goes to its stream's pending slot.
  void StepBatch(const std::vector<Stream*>& batch, Clock::time_point now);
  // How long before its due time a real-time frame is computed.
  Clock::duration ComputeLead() const;
  // The first grid point at or after `t`.
  Clock::time_point GridAtOrAfter(Clock::time_point t) const;

  // Called by streams (any gRPC thread).
  void RecordLatency(Clock::duration latency);

  const Options options_;
  SessionStore* const sessions_;
  const LogSink log_;
  const Clock::time_point epoch_;  // grid origin

  // Streams counted against max_streams, from Start to their finish.
  std::atomic<size_t> open_streams_{0};

  mutable absl::Mutex mu_;
  bool wake_ ABSL_GUARDED_BY(mu_) = false;
  bool stopping_ ABSL_GUARDED_BY(mu_) = false;
  bool draining_ ABSL_GUARDED_BY(mu_) = false;
  Clock::time_point drain_at_ ABSL_GUARDED_BY(mu_);
  std::vector<Stream*> incoming_ ABSL_GUARDED_BY(mu_);
  // Open streams per client connection (StreamRequest::connection).
  absl::flat_hash_map<std::string, size_t> per_connection_ ABSL_GUARDED_BY(mu_);
  // Open streams per named tenant (StreamRequest::tenant).
  absl::flat_hash_map<std::string, size_t> per_tenant_ ABSL_GUARDED_BY(mu_);

  // The loop's own (only the loop thread touches them).
  std::vector<Stream*> streams_;
  motion::BatchStepper stepper_;
  std::unique_ptr<model::ThreadTeam> team_;
  std::vector<motion::Character*> characters_;
  std::vector<motion::CharacterFrame> frames_;
  // Recent batches of real-time frames: how long one took (a moving
  // average; zero before the first).
  Clock::duration step_time_ = Clock::duration::zero();

  // Counters and the latency histogram: bucket b holds latencies in
  // [kBase * kGrowth^(b-1), kBase * kGrowth^b).
  static constexpr int kLatencyBuckets = 160;
  mutable absl::Mutex stats_mu_;
  StreamStats counts_ ABSL_GUARDED_BY(stats_mu_);
  std::array<uint64_t, kLatencyBuckets> latency_ ABSL_GUARDED_BY(stats_mu_) = {};
  uint64_t latency_samples_ ABSL_GUARDED_BY(stats_mu_) = 0;
  double latency_max_ms_ ABSL_GUARDED_BY(stats_mu_) = 0;

  absl::Mutex stop_mu_;  // serialises Stop
  std::thread loop_;
};

}  // namespace samp::server

#endif  // SAMP_SERVER_FRAME_SCHEDULER_H_
