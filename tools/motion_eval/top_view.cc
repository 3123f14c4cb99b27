#include "tools/motion_eval/top_view.h"

#include "client/cli/scene_spec.h"
#include "client/cli/top_view.h"

namespace samp::motion_eval {
namespace {

client::Vec3 ToClient(const geometry::Vec3& v) { return {v.x(), v.y(), v.z()}; }

client::Phase ToClient(motion::Phase phase) {
  switch (phase) {
    case motion::Phase::kIdle:
      return client::Phase::kIdle;
    case motion::Phase::kLocomoting:
      return client::Phase::kLocomoting;
    case motion::Phase::kNavigating:
      return client::Phase::kNavigating;
    case motion::Phase::kApproaching:
      return client::Phase::kApproaching;
    case motion::Phase::kSittingDown:
      return client::Phase::kSittingDown;
    case motion::Phase::kSeated:
      return client::Phase::kSeated;
    case motion::Phase::kLyingDown:
      return client::Phase::kLyingDown;
    case motion::Phase::kLying:
      return client::Phase::kLying;
    case motion::Phase::kStandingUp:
      return client::Phase::kStandingUp;
  }
  return client::Phase::kUnspecified;
}

}  // namespace

absl::Status WriteTopView(const scene::Scene& scene, const std::vector<DrawnRun>& runs,
                          const std::string& title, const std::string& path, int width,
                          int height) {
  // The objects go through the top view's own footprints (the convex hull
  // of each mesh), given as world-space triangle arrays.
  client::SceneSpec spec;
  for (const scene::SceneObject& object : scene.objects()) {
    client::ObjectSpec& o = spec.objects.emplace_back();
    o.id = object.id;
    o.category = cli::ToClientCategory(object.category);
    client::TriangleArrays triangles;
    triangles.positions.reserve(3 * object.world_mesh.vertices.size());
    for (const geometry::Vec3& v : object.world_mesh.vertices) {
      triangles.positions.insert(triangles.positions.end(), {v.x(), v.y(), v.z()});
    }
    o.mesh = std::move(triangles);
  }
  cli::TopView view;
  view.title = title;
  view.objects = cli::FootprintsOf(spec);
  bool drew_motion = false;
  for (const DrawnRun& run : runs) {
    if (!run.waypoints.empty()) {
      std::vector<client::Vec3>& path_points = view.paths.emplace_back();
      for (const geometry::Vec3& w : run.waypoints) path_points.push_back(ToClient(w));
    }
    if (run.goal.has_value()) {
      view.goals.push_back(
          {client::Goal{ToClient(run.goal->position), ToClient(run.goal->forward)}, true});
    }
    if (drew_motion || run.roots.empty()) continue;
    drew_motion = true;
    for (size_t i = 0; i < run.roots.size() && i < run.phases.size(); ++i) {
      view.trajectory.push_back({run.roots[i].x(), run.roots[i].z(), ToClient(run.phases[i])});
    }
  }
  return cli::WriteTopViewPng(view, cli::TopViewOptions{width, height}, path);
}

}  // namespace samp::motion_eval
