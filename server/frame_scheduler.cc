#include "server/frame_scheduler.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/time/clock.h"
#include "grpcpp/server_context.h"
#include "server/convert.h"

namespace samp::server {
namespace {

using Clock = FrameScheduler::Clock;

// Open streams per connection or tenant: absent keys count 0, and a key
// whose count drops to 0 is removed, so the maps hold only what is open.
size_t CountOf(const absl::flat_hash_map<std::string, size_t>& counts, const std::string& key) {
  auto it = counts.find(key);
  return it == counts.end() ? 0 : it->second;
}
void Decrement(absl::flat_hash_map<std::string, size_t>& counts, const std::string& key) {
  auto it = counts.find(key);
  if (it != counts.end() && --it->second == 0) counts.erase(it);
}

// One frame at 30 fps, in the clock's own unit (1/30 s is not a whole number
// of nanoseconds; the grid is computed from frame counts, not by adding
// this, so it does not drift).
constexpr std::chrono::nanoseconds kFramePeriod(33'333'333);

constexpr double kLatencyBaseMs = 0.01;
constexpr double kLatencyGrowth = 1.1;

Clock::duration ToClock(absl::Duration d) {
  return std::chrono::nanoseconds(absl::ToInt64Nanoseconds(d));
}

bool PlansRoute(const motion::Command& command) {
  return std::holds_alternative<motion::GoToCommand>(command.kind) ||
         std::holds_alternative<motion::InteractCommand>(command.kind);
}

}  // namespace

// One StepFrames call. gRPC owns it (OnDone deletes it); the scheduler's loop
// holds it from Start until it calls Finish or StartWriteAndFinish, and
// touches it only then; gRPC's reactions touch only the atomics.
class FrameScheduler::Stream final : public grpc::ServerWriteReactor<samp::v1::StepFramesResponse> {
 public:
  Stream(FrameScheduler* scheduler, StreamRequest request)
      : scheduler_(scheduler), request_(std::move(request)) {}

  void OnWriteDone(bool ok) override {
    // frame_write_ and tick_ were written before StartWrite, which
    // happens-before this reaction.
    if (frame_write_) scheduler_->RecordLatency(Clock::now() - tick_);
    if (!ok) cancelled_.store(true);
    write_in_flight_.store(false);
    if (!ok || wake_on_done_.load()) scheduler_->Wake();
  }
  void OnCancel() override {
    cancelled_.store(true);
    scheduler_->Wake();
  }
  void OnDone() override { delete this; }

  Session& session() { return *request_.session; }

  // Starts the write of `message_` (filled by the caller).
  void Write(bool frame, Clock::time_point tick) {
    frame_write_ = frame;
    tick_ = tick;
    write_started_ = Clock::now();
    // Before StartWrite: the completion may run on another thread at once.
    wake_on_done_.store(true);
    write_in_flight_.store(true);
    StartWrite(&message_);
  }
  void WriteQueued() {
    message_ = std::move(queued_.front());
    queued_.pop_front();
    Write(/*frame=*/false, Clock::now());
  }
  void WritePending() {
    message_.Swap(&pending_);  // both keep their allocations
    has_pending_ = false;
    Write(/*frame=*/true, pending_due_);
  }
  // A computed frame that may be written now (its due time has come).
  bool PendingDue(Clock::time_point now) const {
    return has_pending_ && (!request_.real_time || now >= pending_due_);
  }
  // Something the loop can act on only once the write in flight completes:
  // a message to send after it, or the stream's end.
  bool BlockedOnWrite(bool stopping, bool draining) {
    return cancelled_.load() || error_ || stopping || draining || !queued_.empty() || end_ ||
           session().closed();
  }

  FrameScheduler* const scheduler_;
  const StreamRequest request_;

  std::atomic<bool> write_in_flight_{false};
  // Whether the write's completion wakes the loop (it always does while the
  // loop has not said otherwise for this write).
  std::atomic<bool> wake_on_done_{true};
  std::atomic<bool> cancelled_{false};

  // The loop's own.
  enum class Stage { kWaiting, kRunning };
  Stage stage_ = Stage::kWaiting;
  Clock::time_point wait_until_;  // kWaiting: when to give up on the session
  bool driving_ = false;          // holds SessionStore::Drive
  bool watch_task_ = false;       // ends when the task is reached or fails
  uint32_t frames_sent_ = 0;
  Clock::time_point next_due_;  // real time: when the next frame to compute is due
  std::deque<samp::v1::StepFramesResponse> queued_;  // skeleton, plan
  struct End {
    samp::v1::EndReason reason;
    std::string detail;
  };
  std::optional<End> end_;             // written after the frame in flight
  std::optional<grpc::Status> error_;  // finish with this at the next tick

  samp::v1::StepFramesResponse message_;  // the one in flight
  bool frame_write_ = false;
  Clock::time_point tick_;
  Clock::time_point write_started_;  // of the write in flight
  // When the loop first saw the session closed with a write in flight.
  std::optional<Clock::time_point> closed_seen_;
  bool cancel_requested_ = false;  // TryCancel was called (a stall)
  // The frame computed and not yet written: a real-time frame until its due
  // time (and its previous write's completion), an as-fast-as-possible one
  // until the write in flight completes.
  samp::v1::StepFramesResponse pending_;
  bool has_pending_ = false;
  // Real time: the frame's due time; as fast as possible: when it was
  // computed. Its latency counts from here.
  Clock::time_point pending_due_;
};

FrameScheduler::FrameScheduler(const Options& options, SessionStore* sessions, LogSink log)
    : options_(options),
      sessions_(sessions),
      log_(std::move(log)),
      epoch_(Clock::now()),
      team_(std::make_unique<model::ThreadTeam>(options.motion_threads)) {
  loop_ = std::thread([this] { Loop(); });
}

FrameScheduler::~FrameScheduler() { Stop(); }

grpc::ServerWriteReactor<samp::v1::StepFramesResponse>* FrameScheduler::Start(
    StreamRequest request) {
  auto* stream = new Stream(this, std::move(request));
  grpc::Status refused;
  {
    absl::MutexLock lock(&mu_);
    if (stopping_ || draining_) {
      refused = grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down");
    } else if (open_streams_.load() >= options_.max_streams) {
      refused = grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("StepFrames: ", options_.max_streams,
                       " streams already running, the server's limit (--max_streams); retry "
                       "later or on another replica"));
    } else if (const size_t on_connection = CountOf(per_connection_, stream->request_.connection);
               on_connection >= options_.max_streams_per_connection) {
      refused = grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("StepFrames: ", on_connection,
                       " streams already running on this connection, the server's limit "
                       "(--max_streams_per_connection); end one first or open another "
                       "connection"));
    } else if (const std::string& tenant = stream->request_.tenant;
               !tenant.empty() && CountOf(per_tenant_, tenant) >= options_.max_streams_per_tenant) {
      refused = grpc::Status(
          grpc::StatusCode::RESOURCE_EXHAUSTED,
          absl::StrCat("StepFrames: ", CountOf(per_tenant_, tenant),
                       " streams already running for tenant '", tenant,
                       "', the server's limit per tenant (--max_streams_per_tenant); end one "
                       "first"));
    } else {
      ++per_connection_[stream->request_.connection];
      if (!tenant.empty()) ++per_tenant_[tenant];
      open_streams_.fetch_add(1);
      stream->wait_until_ = Clock::now() + ToClock(options_.takeover_wait);
      incoming_.push_back(stream);
      wake_ = true;
      return stream;
    }
  }
  stream->Finish(refused);
  return stream;
}

void FrameScheduler::Wake() {
  absl::MutexLock lock(&mu_);
  wake_ = true;
}

void FrameScheduler::Drain(absl::Duration grace) {
  const Clock::time_point at = Clock::now() + ToClock(std::max(grace, absl::ZeroDuration()));
  absl::MutexLock lock(&mu_);
  if (!draining_ || at < drain_at_) drain_at_ = at;
  draining_ = true;
  wake_ = true;
}

void FrameScheduler::Stop() {
  absl::MutexLock stop_lock(&stop_mu_);
  {
    absl::MutexLock lock(&mu_);
    stopping_ = true;
    wake_ = true;
  }
  if (loop_.joinable()) loop_.join();
}

StreamStats FrameScheduler::stats() const {
  absl::MutexLock lock(&stats_mu_);
  StreamStats stats = counts_;
  stats.streams_open = open_streams_.load();
  auto percentile = [&](double q) ABSL_EXCLUSIVE_LOCKS_REQUIRED(stats_mu_) {
    if (latency_samples_ == 0) return 0.0;
    const double wanted = q * static_cast<double>(latency_samples_);
    uint64_t seen = 0;
    for (int b = 0; b < kLatencyBuckets; ++b) {
      seen += latency_[b];
      if (static_cast<double>(seen) >= wanted) return kLatencyBaseMs * std::pow(kLatencyGrowth, b);
    }
    return latency_max_ms_;
  };
  stats.latency_p50_ms = std::min(percentile(0.5), latency_max_ms_);
  stats.latency_p99_ms = std::min(percentile(0.99), latency_max_ms_);
  stats.latency_max_ms = latency_max_ms_;
  return stats;
}

void FrameScheduler::RecordLatency(Clock::duration latency) {
  const double ms = std::chrono::duration<double, std::milli>(latency).count();
  int bucket = 0;
  if (ms > kLatencyBaseMs) {
    bucket = 1 + static_cast<int>(std::log(ms / kLatencyBaseMs) / std::log(kLatencyGrowth));
  }
  bucket = std::clamp(bucket, 0, kLatencyBuckets - 1);
  absl::MutexLock lock(&stats_mu_);
  ++latency_[bucket];
  ++latency_samples_;
  latency_max_ms_ = std::max(latency_max_ms_, ms);
}

Clock::time_point FrameScheduler::GridAtOrAfter(Clock::time_point t) const {
  if (t <= epoch_) return epoch_;
  // Frame k lies at epoch + k / 30 s, rounded to the nanosecond.
  const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(t - epoch_).count();
  int64_t k = (ns * 3 + 99'999'999) / 100'000'000;  // ceil(ns * 30 / 1e9)
  auto at = [&](int64_t frame) {
    return epoch_ + std::chrono::duration_cast<Clock::duration>(
                        std::chrono::nanoseconds(frame * 100'000'000 / 3));
  };
  while (at(k) < t) ++k;  // the integer rounding of at() may land 1 ns short
  return at(k);
}

void FrameScheduler::Loop() {
  Clock::time_point wake_at = Clock::time_point::max();
  for (;;) {
    bool stopping = false;
    std::optional<Clock::time_point> drain_at;
    {
      absl::MutexLock lock(&mu_);
      auto ready = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mu_) { return wake_ || stopping_; };
      if (wake_at == Clock::time_point::max()) {
        mu_.Await(absl::Condition(&ready));
      } else {
        const Clock::time_point now = Clock::now();
        if (wake_at > now)
          mu_.AwaitWithTimeout(absl::Condition(&ready), absl::FromChrono(wake_at - now));
      }
      wake_ = false;
      streams_.insert(streams_.end(), incoming_.begin(), incoming_.end());
      incoming_.clear();
      stopping = stopping_;
      if (draining_) drain_at = drain_at_;
    }
    wake_at = Tick(Clock::now(), stopping, drain_at);
    if (stopping && streams_.empty()) return;
  }
}

Clock::time_point FrameScheduler::Tick(Clock::time_point now, bool stopping,
                                       std::optional<Clock::time_point> drain_at) {
  Clock::time_point wake_at = Clock::time_point::max();
  if (drain_at) wake_at = *drain_at;
  const Clock::duration lead = ComputeLead();
  // Whether the stream's next frame is computed in this tick; else when
  // the loop must look again.
  auto compute_now = [&](Stream* stream) {
    if (!stream->request_.real_time) return true;
    // More than a frame behind (a slow reader, an overloaded tick): rejoin
    // the grid rather than send frames that are already late.
    if (stream->next_due_ + kFramePeriod <= now) stream->next_due_ = GridAtOrAfter(now);
    if (now >= stream->next_due_ - lead) return true;
    wake_at = std::min(wake_at, stream->next_due_ - lead);
    return false;
  };
  std::vector<Stream*> batch;
  bool released = false;  // a session became free: waiting streams may go on
  size_t kept = 0;
  for (Stream* stream : streams_) {
    const bool finished = [&]() -> bool {
      if (stream->write_in_flight_.load()) {
        // Its completion wakes the loop; until then only the second frame
        // slot may be filled, so that a stream whose reader is a little
        // behind still joins its grid point's batch instead of being stepped
        // later in a batch of its own. A write that never completes (the
        // client reads nothing) is cancelled in time.
        wake_at = std::min(wake_at, CancelIfStalled(stream, now));
        if (stream->stage_ != Stream::Stage::kRunning || stream->has_pending_ ||
            stream->BlockedOnWrite(stopping, drain_at && now >= *drain_at)) {
          return false;
        }
        if (compute_now(stream)) batch.push_back(stream);
        return false;
      }
      if (stream->cancelled_.load()) {
        released |= stream->driving_;
        FinishStream(stream, grpc::Status(grpc::StatusCode::CANCELLED,
                                          "the call was cancelled (client gone or deadline)"));
        return true;
      }
      if (stream->error_) {
        released |= stream->driving_;
        const grpc::Status error = *stream->error_;
        FinishStream(stream, error);
        return true;
      }
      if (stopping) {
        released |= stream->driving_;
        FinishStream(stream,
                     grpc::Status(grpc::StatusCode::UNAVAILABLE, "server is shutting down"));
        return true;
      }
      if (stream->stage_ == Stream::Stage::kWaiting) {
        switch (Admit(stream, now)) {
          case Admission::kWaiting:
            wake_at = std::min(wake_at, stream->wait_until_);
            return false;
          case Admission::kFinished:
            return true;
          case Admission::kRunning:
            break;
        }
      }
      if (!stream->queued_.empty()) {
        stream->WriteQueued();
        return false;
      }
      if (stream->has_pending_) {
        if (stream->PendingDue(now)) {
          stream->WritePending();
        } else {
          wake_at = std::min(wake_at, stream->pending_due_);
        }
        return false;
      }
      if (stream->end_) {
        released = true;
        WriteEnd(stream, stream->end_->reason, std::move(stream->end_->detail));
        return true;
      }
      if (stream->session().closed()) {
        released = true;
        WriteEnd(stream, samp::v1::END_REASON_SESSION_CLOSED,
                 "the session was closed (CloseSession)");
        return true;
      }
      if (drain_at && now >= *drain_at) {
        released = true;
        WriteEnd(stream, samp::v1::END_REASON_SESSION_CLOSED, "server is shutting down");
        return true;
      }
      if (compute_now(stream)) batch.push_back(stream);
      return false;
    }();
    if (!finished) streams_[kept++] = stream;
  }
  streams_.resize(kept);
  if (!batch.empty()) StepBatch(batch, now);
  const Clock::time_point later = batch.empty() ? now : Clock::now();
  bool again = released;
  for (Stream* stream : streams_) {
    if (stream->stage_ != Stream::Stage::kRunning) continue;
    // A frame goes out as soon as it may: at once for an as-fast-as-possible
    // stream (or a real-time one computed late), at its due time otherwise.
    if (!stream->write_in_flight_.load() && stream->PendingDue(later)) {
      stream->WritePending();
      // An as-fast-as-possible stream can compute its next frame while this
      // write is in flight: tick again at once.
      again |= !stream->request_.real_time && !stream->end_;
    }
    if (stream->has_pending_ && !stream->PendingDue(later)) {
      wake_at = std::min(wake_at, stream->pending_due_);
    }
    if (stream->write_in_flight_.load()) {
      wake_at = std::min(wake_at, stream->write_started_ + ToClock(options_.stall_timeout));
      // Wake on the write's completion only if something waits for it (a
      // real-time stream's next step is timed): a grid point's hundreds of
      // completions need not each run a tick.
      const bool waits = !stream->request_.real_time || stream->PendingDue(later) ||
                         stream->BlockedOnWrite(stopping, drain_at.has_value());
      stream->wake_on_done_.store(waits);
      // The completion may have come before the store and not woken us.
      if (waits && !stream->write_in_flight_.load()) again = true;
      // Its next frame may be computed while the write is in flight.
      if (!waits && !stream->has_pending_) again |= compute_now(stream);
    }
  }
  return again ? later : wake_at;
}

Clock::duration FrameScheduler::ComputeLead() const {
  // Twice the recent batch time plus a margin, at most a period: a frame is
  // ready at its due time even if this batch is slower than the last ones,
  // yet computed late enough not to compete with the previous grid point's
  // writes on a small machine.
  if (!options_.compute_ahead) return Clock::duration::zero();
  // Before the first batch: as early as possible.
  if (step_time_ == Clock::duration::zero()) return kFramePeriod;
  const auto lead = 2 * step_time_ + std::chrono::milliseconds(2);
  return std::min<Clock::duration>(lead, kFramePeriod);
}

FrameScheduler::Admission FrameScheduler::Admit(Stream* stream, Clock::time_point now) {
  Session& session = stream->session();
  const absl::Status driven = sessions_->Drive(session);
  if (!driven.ok()) {
    if (driven.code() == absl::StatusCode::kFailedPrecondition && now < stream->wait_until_) {
      return Admission::kWaiting;
    }
    FinishStream(stream, ToGrpcStatus(driven));
    return Admission::kFinished;
  }
  stream->driving_ = true;
  motion::Character& character = session.character();
  samp::v1::StepFramesResponse skeleton;
  ToProto(character.skeleton(), skeleton.mutable_skeleton());
  stream->queued_.push_back(std::move(skeleton));
  if (stream->request_.command) {
    absl::StatusOr<motion::TaskPlan> plan = character.SetCommand(*stream->request_.command);
    if (!plan.ok()) {
      FinishStream(stream, ToGrpcStatus(WithCommandPath(plan.status())));
      return Admission::kFinished;
    }
    if (PlansRoute(*stream->request_.command)) {
      samp::v1::StepFramesResponse message;
      ToProto(*plan, message.mutable_plan());
      stream->queued_.push_back(std::move(message));
    }
  }
  // A task that is still running (just given, or given by an earlier stream)
  // ends the stream when it ends; a reached or failed one was reported by
  // the stream that saw it, and the character now holds its pose.
  stream->watch_task_ = character.task().state == motion::TaskState::kRunning;
  stream->stage_ = Stream::Stage::kRunning;
  stream->next_due_ = GridAtOrAfter(now);
  {
    absl::MutexLock lock(&stats_mu_);
    ++counts_.streams_started;
  }
  return Admission::kRunning;
}

Clock::time_point FrameScheduler::CancelIfStalled(Stream* stream, Clock::time_point now) {
  if (stream->cancel_requested_) return Clock::time_point::max();
  Clock::time_point deadline = stream->write_started_ + ToClock(options_.stall_timeout);
  const bool closed = stream->session().closed();
  if (closed) {
    if (!stream->closed_seen_) stream->closed_seen_ = now;
    deadline = std::min(deadline, *stream->closed_seen_ + ToClock(options_.close_grace));
  }
  if (now < deadline) return deadline;
  stream->cancel_requested_ = true;
  log_(absl::StrCat("StepFrames: session ", stream->session().id(), ": no write completed in ",
                    absl::FormatDuration(absl::FromChrono(now - stream->write_started_)),
                    closed ? " after the session was closed" : " (the client reads no frames)",
                    "; the call is cancelled"));
  if (!closed) {
    absl::MutexLock lock(&stats_mu_);
    ++counts_.streams_stalled;
  }
  // The write in flight then completes (not ok) and the next tick
  // finishes the stream, freeing its slot and its session.
  stream->request_.context->TryCancel();
  return Clock::time_point::max();
}

void FrameScheduler::ReleaseSlot(Stream* stream) {
  open_streams_.fetch_sub(1);
  absl::MutexLock lock(&mu_);
  Decrement(per_connection_, stream->request_.connection);
  if (!stream->request_.tenant.empty()) Decrement(per_tenant_, stream->request_.tenant);
}

void FrameScheduler::FinishStream(Stream* stream, const grpc::Status& status) {
  if (stream->driving_) {
    sessions_->EndDrive(stream->session());
    stream->driving_ = false;
  }
  ReleaseSlot(stream);
  stream->Finish(status);  // gRPC may delete it from here on
}

void FrameScheduler::WriteEnd(Stream* stream, samp::v1::EndReason reason, std::string detail) {
  // The session is free before the client can read the end, so that its next
  // StepFrames never finds it still driven.
  if (stream->driving_) {
    sessions_->EndDrive(stream->session());
    stream->driving_ = false;
  }
  ReleaseSlot(stream);
  samp::v1::StreamEnd* end = stream->message_.mutable_end();
  end->set_reason(reason);
  end->set_detail(std::move(detail));
  stream->StartWriteAndFinish(&stream->message_, grpc::WriteOptions(), grpc::Status::OK);
}

void FrameScheduler::StepBatch(const std::vector<Stream*>& batch, Clock::time_point now) {
  const Clock::time_point started = Clock::now();
  characters_.clear();
  for (Stream* stream : batch) characters_.push_back(&stream->session().character());
  const absl::Status stepped = stepper_.Step(characters_, team_.get(), &frames_);
  if (!stepped.ok()) {
    // Cannot happen with one server-wide MotionNet; if it does, these
    // streams end and the others go on.
    log_(absl::StrCat("StepFrames: a batch of ", batch.size(), " failed: ", stepped.ToString()));
    for (Stream* stream : batch) {
      stream->error_ = grpc::Status(grpc::StatusCode::INTERNAL,
                                    absl::StrCat("frame computation failed: ", stepped.message()));
    }
    Wake();
    return;
  }
  {
    absl::MutexLock lock(&stats_mu_);
    ++counts_.ticks;
    counts_.frames += batch.size();
    counts_.largest_batch = std::max(counts_.largest_batch, batch.size());
  }
  for (size_t b = 0; b < batch.size(); ++b) {
    Stream* stream = batch[b];
    motion::Character& character = stream->session().character();
    // The frame waits in the stream's second slot for its due time and for
    // the write in flight (at most two frames per stream: never a queue).
    ToProto(frames_[b], stream->pending_.mutable_frame());
    stream->has_pending_ = true;
    ++stream->frames_sent_;
    if (stream->request_.real_time) {
      stream->pending_due_ = stream->next_due_;
      stream->next_due_ += kFramePeriod;
    } else {
      stream->pending_due_ = now;
    }
    const motion::TaskStatus& task = character.task();
    if (stream->watch_task_ && task.state == motion::TaskState::kReached) {
      stream->end_ = Stream::End{
          samp::v1::END_REASON_TASK_REACHED,
          absl::StrFormat("task reached at %.2f s of motion time, %.2f s after the command",
                          character.time(), character.time() - task.started_at)};
    } else if (stream->watch_task_ && task.state == motion::TaskState::kFailed) {
      stream->end_ = Stream::End{samp::v1::END_REASON_TASK_FAILED, task.detail};
    } else if (stream->frames_sent_ >= stream->request_.frame_budget) {
      stream->end_ = Stream::End{
          samp::v1::END_REASON_BUDGET_EXHAUSTED,
          absl::StrCat("frame budget of ", stream->request_.frame_budget, " frames produced")};
    }
  }
  // The lead follows batches of real-time frames (as-fast-as-possible ones
  // are not waited for).
  if (std::any_of(batch.begin(), batch.end(),
                  [](const Stream* stream) { return stream->request_.real_time; })) {
    const Clock::duration took = Clock::now() - started;
    step_time_ = step_time_ == Clock::duration::zero() ? took : (4 * step_time_ + took) / 5;
  }
}

}  // namespace samp::server
