// The training data's walking pelvis height by speed: what samp-motion-eval
// compares the runtime's walking pelvis with (issue 15: within 3 cm of the
// training data's height at that speed; docs/quality.md, "Measuring on any
// room").
//
// MotionNet learns walking, running, starting, stopping and turning from the
// studio's procedural locomotion (studio/locomotion.h): `samp-studio
// generate` performs it along navmesh routes in its rooms, by styles drawn
// from seeds (body height 1.55-1.95 m, limb ratios, speeds, cadence,
// posture). The pelvis height at a speed depends on the body and the gait
// far more than on the room, so a fixed set of open-floor scenario clips
// (studio/scenarios.h), recorded in-process in under a second, stands in
// for the dataset: StudioPelvisReference. ClipsPelvisReference reads clips
// written by samp-studio instead (`generate --write_clips`: the training
// clips themselves), which is how the set was checked against the data.
//
// Heights are PelvisHeights (tools/motion_eval/metrics.h): shares of each
// clip's rest pelvis height, read back in metres of the default body.
// Every studio recording stands on a level floor at y = 0 (scripts'
// floor_height, rooms' floor tops), which is the floor both functions use.
// Thread safety: pure functions (ClipsPelvisReference reads files).
#ifndef SAMP_TOOLS_MOTION_EVAL_PELVIS_REFERENCE_H_
#define SAMP_TOOLS_MOTION_EVAL_PELVIS_REFERENCE_H_

#include <cstddef>
#include <cstdint>
#include <string>

#include "absl/status/statusor.h"
#include "tools/motion_eval/metrics.h"

namespace samp::motion_eval {

struct PelvisReference {
  PelvisHeights heights;
  size_t clips = 0;
  std::string source;  // for the tables: "studio locomotion, 126 clips"
};

// The fixed studio set: walk_clips of the walk scenario, run_clips of run
// and turn_clips of turn. Clip i of scenario s (walk 0, run 1, turn 2) is
// `samp-studio record --scenario=<s> --route_seed=<first_seed + i>
// --seed=<first_seed + 1000 (s + 1) + i>`, so every clip has its own
// performer and route. Every frame counts: these scenarios only stand,
// walk, run and turn on the spot.
//
// Why this mix: the generated dataset is mostly walking (0.3-1.6 m/s),
// standing and turning, with few and short runs (1.6 % of its frames). The
// walk and turn scenarios give its walking bins within about 0.5 cm (the
// default set against `samp-studio generate --write_clips` at the default
// seed: -0.1 to -0.5 cm up to 1.7 m/s). The scenarios' runs speed up into
// whole legs of 3-6 m: a few of them fill the running bins, where they run
// about 1-2.5 cm lower than the rooms' short runs do, and more of them would
// pull the walking bins down with their run-ups (the mixed scenario's
// even more). Compare running with ClipsPelvisReference.
struct StudioReferenceOptions {
  uint64_t first_seed = 1;
  int walk_clips = 60;  // [Limit: 0 .. 1000] each, 1 in all at least
  int run_clips = 6;
  int turn_clips = 60;
};
// Errors: InvalidArgument naming the count out of range (or "options" when
// all three are 0); those of studio::BuildScenario, studio::Locomote and
// AddPelvisHeights.
absl::StatusOr<PelvisReference> StudioPelvisReference(const StudioReferenceOptions& options = {},
                                                      const MetricOptions& metric = {});

// Every *.sampclip file directly in `folder`, in name order, counting the
// frames whose sit and lie_down weights are both 0 (below 1e-3): standing,
// walking, running, turning, the approach to a seat up to the frames where
// the soft sit label begins, 0.25 s before sitting down. Errors: NotFound
// for a folder that does not exist or holds no clip; those of
// clip::ReadClipFile (naming the file) and AddPelvisHeights.
absl::StatusOr<PelvisReference> ClipsPelvisReference(const std::string& folder,
                                                     const MetricOptions& metric = {});

}  // namespace samp::motion_eval

#endif  // SAMP_TOOLS_MOTION_EVAL_PELVIS_REFERENCE_H_
