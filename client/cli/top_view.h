// A top view of a scene and the motion in it, as a PNG drawn with cairo:
// the objects' footprints, planned paths, interaction goals with facing
// arrows and the root trajectory coloured by phase.
//
// The picture looks down -Y: world +X to the right, world +Z down the image
// (so it is the scene seen from above, not mirrored), one uniform scale
// fitted to everything drawn.
#ifndef SAMP_CLIENT_CLI_TOP_VIEW_H_
#define SAMP_CLIENT_CLI_TOP_VIEW_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "client/cli/motion.h"
#include "samp/client/client.h"

namespace samp::cli {

// An object's footprint on the floor: the convex hull of its vertices'
// (x, z), counter-clockwise in the x-z plane, metres.
struct Footprint {
  std::string id;
  client::ObjectCategory category = client::ObjectCategory::kObstacle;
  std::vector<client::Vec3> outline;  // y ignored
};

struct TopViewGoal {
  client::Goal goal;
  bool chosen = false;  // drawn bold: the goal a command used
};

struct TrajectoryPoint {
  float x = 0, z = 0;  // the root on the floor, metres
  client::Phase phase = client::Phase::kUnspecified;
};

struct TopView {
  std::string title;
  std::vector<Footprint> objects;                // floors first look best
  std::vector<std::vector<client::Vec3>> paths;  // planned waypoints
  std::vector<TopViewGoal> goals;
  std::vector<TrajectoryPoint> trajectory;  // in time order
};

struct TopViewOptions {
  int width = 1200;  // [Units: px] [Limit: 64 .. 8192]
  int height = 900;  // [Units: px] [Limit: 64 .. 8192]
};

// Footprints of the objects of `scene` given as TriangleArrays (placed by
// unit_scale, up_axis, scale, rotation and translation as the server places
// them); objects given as mesh files are skipped (they would need the
// server's importers).
std::vector<Footprint> FootprintsOf(const client::SceneSpec& scene);

// Adds a recording's root trajectory (phase per frame), its plans' paths
// and their goals (marked chosen) to `view`.
void AddRecording(const Recording& recording, TopView* view);

// Draws `view` and writes it as a PNG of options.width x options.height.
// Errors: InvalidArgument naming the option for a size outside its limits;
// Internal (with cairo's message) when drawing or writing `path` fails.
// An empty view is drawn as an empty frame with the legend.
absl::Status WriteTopViewPng(const TopView& view, const TopViewOptions& options,
                             const std::string& path);

}  // namespace samp::cli

#endif  // SAMP_CLIENT_CLI_TOP_VIEW_H_
