// Running commands on a session and keeping what they streamed, for
// `samp step` and `samp demo`: the skeleton, every frame in order, and per
// command its plan, phases and end.
#ifndef SAMP_CLIENT_CLI_MOTION_H_
#define SAMP_CLIENT_CLI_MOTION_H_

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "samp/client/client.h"

namespace samp::cli {

// A run of consecutive frames in one phase.
struct PhaseSpan {
  client::Phase phase = client::Phase::kUnspecified;
  uint32_t frames = 0;
  double start_time = 0;  // [Units: s] session time of its first frame
  double end_time = 0;    // [Units: s] of its last frame
  // Motion time the span covers: one frame is 1/30 s.
  double Seconds() const { return frames / 30.0; }
};

// One command's stream.
struct CommandRun {
  std::string label;                     // for the report, e.g. "sit:sofa"
  std::optional<client::TaskPlan> plan;  // when the command planned a route
  size_t first_frame = 0;                // index into Recording::frames
  uint32_t frames = 0;
  std::vector<PhaseSpan> phases;  // in order
  client::StreamSummary summary;
  double Seconds() const { return frames / 30.0; }  // [Units: s] motion time
};

// Everything a session streamed, over several commands.
struct Recording {
  std::optional<client::Skeleton> skeleton;  // from the first stream
  std::vector<client::Frame> frames;         // all commands', in order
  std::vector<CommandRun> runs;
};

// Runs `command` for up to `frame_budget` frames and appends the stream to
// `recording` (a new CommandRun labelled `label`). Errors: the call's, and
// kInternal when a stream's skeleton differs from the first one's or a
// frame's arrays do not match the skeleton's joint count (the recording then
// holds what came before).
client::Result<std::monostate> RunCommand(client::Client& client, const std::string& session_id,
                                          const std::string& label, const client::Command& command,
                                          uint32_t frame_budget, client::Pacing pacing,
                                          Recording* recording);

// Phases grouped from frames in order (consecutive frames of one phase form
// one span).
std::vector<PhaseSpan> GroupPhases(const std::vector<client::Frame>& frames, size_t first,
                                   size_t count);

// Three lines for a run, indented by `indent`: "phases: navigating 4.20 s,
// approaching 0.93 s, ..." (motion time of each span in order; beyond 8
// spans, "phases: N changes, in all ..." with the time summed per phase),
// "motion: F frames, S s" and "outcome: reached|failed|budget
// exhausted|...[: DETAIL]".
void PrintRun(const CommandRun& run, const std::string& indent, std::ostream& out);

// One line: the plan's waypoint count, horizontal length, whether it is
// partial, and an interaction's goal.
void PrintPlan(const client::TaskPlan& plan, const std::string& indent, std::ostream& out);

// "reached", "failed", "budget exhausted", "session closed", "cancelled".
std::string OutcomeName(const client::StreamSummary& summary);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_MOTION_H_
