// A picture of samp-motion-eval's room from above, drawn by the `samp`
// tool's top view (client/cli/top_view.h), so that a person can check a room
// file and see where the runs started and went: the objects' footprints,
// each run's planned path and goal, and one run's root trajectory coloured
// by phase.
//
// Thread safety: pure function of its inputs (writes one file).
#ifndef SAMP_TOOLS_MOTION_EVAL_TOP_VIEW_H_
#define SAMP_TOOLS_MOTION_EVAL_TOP_VIEW_H_

#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "core/motion/character.h"
#include "core/scene/scene.h"

namespace samp::motion_eval {

struct DrawnRun {
  std::vector<geometry::Vec3> waypoints;  // world, the run's planned path
  std::optional<motion::InteractionGoal> goal;
  // Root positions (world) and phases, in time order; empty for runs whose
  // motion is not drawn.
  std::vector<geometry::Vec3> roots;
  std::vector<motion::Phase> phases;
};

// Writes the PNG (width x height pixels) of `scene` and `runs` to `path`.
// Every run's path and goal are drawn; the roots of the first run that has
// any (the picture holds one trajectory). Errors: those of
// cli::WriteTopViewPng (InvalidArgument for a size outside [64, 8192],
// Internal when the file cannot be written).
absl::Status WriteTopView(const scene::Scene& scene, const std::vector<DrawnRun>& runs,
                          const std::string& title, const std::string& path, int width = 1400,
                          int height = 1100);

}  // namespace samp::motion_eval

#endif  // SAMP_TOOLS_MOTION_EVAL_TOP_VIEW_H_
