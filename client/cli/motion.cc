#include "client/cli/motion.h"

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/cli/print.h"

namespace samp::cli {
namespace {

// More spans than this are summed per phase in PrintRun.
constexpr size_t kMaxListedSpans = 8;

bool SameVec3(const client::Vec3& a, const client::Vec3& b) {
  return a.x == b.x && a.y == b.y && a.z == b.z;
}

bool SameSkeleton(const client::Skeleton& a, const client::Skeleton& b) {
  if (a.joint_names != b.joint_names || a.parents != b.parents ||
      a.rest_offsets.size() != b.rest_offsets.size()) {
    return false;
  }
  for (size_t i = 0; i < a.rest_offsets.size(); ++i) {
    if (!SameVec3(a.rest_offsets[i], b.rest_offsets[i])) return false;
  }
  return true;
}

}  // namespace

client::Result<std::monostate> RunCommand(client::Client& client, const std::string& session_id,
                                          const std::string& label, const client::Command& command,
                                          uint32_t frame_budget, client::Pacing pacing,
                                          Recording* recording) {
  CommandRun run;
  run.label = label;
  run.first_frame = recording->frames.size();
  std::optional<client::Error> bad_stream;
  // The first stream fixes the skeleton every later frame is checked
  // against: a BVH needs one body throughout.
  const auto on_event = [&](const client::StreamEvent& event) {
    if (const auto* skeleton = std::get_if<client::Skeleton>(&event)) {
      if (!recording->skeleton) {
        recording->skeleton = *skeleton;
      } else if (!SameSkeleton(*recording->skeleton, *skeleton)) {
        bad_stream = client::Error{client::ErrorCode::kInternal,
                                   "the stream's skeleton differs from the session's first one"};
        return false;
      }
    } else if (const auto* plan = std::get_if<client::TaskPlan>(&event)) {
      run.plan = *plan;
    } else if (const auto* frame = std::get_if<client::Frame>(&event)) {
      const size_t joints = recording->skeleton ? recording->skeleton->joint_names.size() : 0;
      if (!recording->skeleton || frame->local_rotations.size() != joints ||
          (!frame->global_positions.empty() && frame->global_positions.size() != joints)) {
        bad_stream = client::Error{
            client::ErrorCode::kInternal,
            absl::StrCat("frame ", run.frames, " of '", label, "' has ",
                         frame->local_rotations.size(), " rotations and ",
                         frame->global_positions.size(), " positions for ", joints, " joints")};
        return false;
      }
      recording->frames.push_back(*frame);
      ++run.frames;
    }
    return true;
  };
  client::Result<client::StreamSummary> summary =
      client.StepFrames(session_id, command, frame_budget, pacing, on_event);
  run.phases = GroupPhases(recording->frames, run.first_frame, run.frames);
  if (summary.ok()) run.summary = summary.value();
  recording->runs.push_back(std::move(run));
  if (bad_stream) return *bad_stream;
  if (!summary.ok()) return summary.error();
  return std::monostate{};
}

std::vector<PhaseSpan> GroupPhases(const std::vector<client::Frame>& frames, size_t first,
                                   size_t count) {
  std::vector<PhaseSpan> spans;
  for (size_t i = first; i < first + count && i < frames.size(); ++i) {
    const client::Frame& frame = frames[i];
    if (spans.empty() || spans.back().phase != frame.phase) {
      spans.push_back(PhaseSpan{frame.phase, 0, frame.time, frame.time});
    }
    ++spans.back().frames;
    spans.back().end_time = frame.time;
  }
  return spans;
}

std::string OutcomeName(const client::StreamSummary& summary) {
  if (summary.cancelled) return "cancelled";
  switch (summary.end.reason) {
    case client::EndReason::kTaskReached:
      return "reached";
    case client::EndReason::kTaskFailed:
      return "failed";
    case client::EndReason::kBudgetExhausted:
      return "budget exhausted";
    case client::EndReason::kSessionClosed:
      return "session closed";
    case client::EndReason::kUnspecified:
      break;
  }
  return "unspecified";
}

void PrintPlan(const client::TaskPlan& plan, const std::string& indent, std::ostream& out) {
  float length = 0;
  for (size_t i = 1; i < plan.waypoints.size(); ++i) {
    const client::Vec3& a = plan.waypoints[i - 1];
    const client::Vec3& b = plan.waypoints[i];
    length += std::hypot(b.x - a.x, b.z - a.z);
  }
  out << indent
      << absl::StrFormat("plan: %d waypoints, %.2f m%s", plan.waypoints.size(), length,
                         plan.partial ? ", partial (the goal's floor is not reachable)" : "");
  if (plan.goal) {
    out << absl::StrFormat(", %s goal %s facing %s", client::ActionName(plan.action),
                           FormatVec3(plan.goal->position), FormatVec3(plan.goal->forward));
  }
  out << "\n";
}

void PrintRun(const CommandRun& run, const std::string& indent, std::ostream& out) {
  std::vector<std::string> phases;
  if (run.phases.size() <= kMaxListedSpans) {
    for (const PhaseSpan& span : run.phases) {
      phases.push_back(absl::StrFormat("%s %.2f s", client::PhaseName(span.phase), span.Seconds()));
    }
    out << indent << "phases: " << (phases.empty() ? "none" : absl::StrJoin(phases, ", "));
  } else {
    // A phase that flickers would make a line of hundreds of spans: sum them
    // per phase, in order of first appearance.
    std::vector<std::pair<client::Phase, uint32_t>> totals;
    for (const PhaseSpan& span : run.phases) {
      auto it = std::find_if(totals.begin(), totals.end(),
                             [&](const auto& total) { return total.first == span.phase; });
      if (it == totals.end()) {
        totals.emplace_back(span.phase, span.frames);
      } else {
        it->second += span.frames;
      }
    }
    for (const auto& [phase, frames] : totals) {
      phases.push_back(absl::StrFormat("%s %.2f s", client::PhaseName(phase), frames / 30.0));
    }
    out << indent << "phases: " << run.phases.size() << " changes, in all "
        << absl::StrJoin(phases, ", ");
  }
  out << "\n"
      << indent << absl::StrFormat("motion: %u frames, %.2f s", run.frames, run.Seconds()) << "\n"
      << indent << "outcome: " << OutcomeName(run.summary);
  if (!run.summary.end.detail.empty()) out << ": " << run.summary.end.detail;
  out << "\n";
}

}  // namespace samp::cli
