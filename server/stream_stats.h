// What the frame scheduler has done, for the load benchmark and operators:
// counters since the server started and the frame latency distribution.
#ifndef SAMP_SERVER_STREAM_STATS_H_
#define SAMP_SERVER_STREAM_STATS_H_

#include <cstddef>
#include <cstdint>

namespace samp::server {

struct StreamStats {
  uint64_t streams_started = 0;  // StepFrames calls that began driving a session
  size_t streams_open = 0;       // StepFrames calls not finished yet (waiting ones included)
  uint64_t ticks = 0;            // batches evaluated
  uint64_t frames = 0;           // frames produced (all streams)
  size_t largest_batch = 0;
  uint64_t streams_stalled = 0;  // cancelled: no write completed in the stall timeout
  // Per frame: from its due time (real time) or the start of the tick that
  // computed it (as fast as possible) to the completion of its write (gRPC
  // took the message for the transport). [Units: ms]
  // Percentiles are the upper edges of log-spaced buckets (about 10 %
  // apart), 0 before the first frame.
  double latency_p50_ms = 0;
  double latency_p99_ms = 0;
  double latency_max_ms = 0;
  double MeanBatch() const { return ticks == 0 ? 0.0 : static_cast<double>(frames) / ticks; }
};

}  // namespace samp::server

#endif  // SAMP_SERVER_STREAM_STATS_H_
