#include "client/cli/demo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "client/cli/args.h"
#include "client/cli/motion.h"
#include "client/cli/motion_bvh.h"
#include "client/cli/print.h"
#include "client/cli/scene_spec.h"
#include "client/cli/top_view.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"

namespace samp::cli {
namespace {

// Goal heights above the floor for interactions: roughly where a seated
// pelvis or a lying body rests. The server reaches such goals at the nearest
// navigable point next to the object.
constexpr float kSeatHeight = 0.45f;  // metres
constexpr float kBedHeight = 0.55f;   // metres
// Corner-to-corner endpoints lie at least this far inside the floor's edges
// (past the walls) and this far from any furniture: the default agent
// radius (0.25 m) plus a margin.
constexpr float kCornerInset = 0.6f;    // metres
constexpr float kFreeClearance = 0.4f;  // metres
// How far outside the room the deliberately bad goal lies.
constexpr float kOutsideMargin = 5.0f;  // metres
// GoalNet draws shown on the sofa; the first is used.
constexpr uint32_t kSampledGoals = 8;
// Each motion step's task budget (the paper's) and frame budget: one second
// more, so that a step ends by reaching or failing its task (with the
// server's reason), not by running out of frames.
constexpr float kTaskSeconds = 180.0f;
constexpr uint32_t kStepFrames = (180 + 1) * 30;

client::Vec3 ToClient(const geometry::Vec3& v) { return {v.x(), v.y(), v.z()}; }

geometry::Aabb WorldBounds(const furniture::PlacedObject& object) {
  geometry::Aabb bounds;
  for (const geometry::Vec3& v : object.local_mesh.vertices) bounds.Extend(object.pose * v);
  return bounds;
}

struct Placed {
  const furniture::PlacedObject* object = nullptr;
  geometry::Aabb bounds;
};

std::optional<Placed> FindFirst(const std::vector<furniture::PlacedObject>& objects,
                                scene::ObjectCategory category) {
  for (const furniture::PlacedObject& object : objects) {
    if (object.category == category) return Placed{&object, WorldBounds(object)};
  }
  return std::nullopt;
}

float FootprintArea(const geometry::Aabb& b) {
  return (b.max.x() - b.min.x()) * (b.max.z() - b.min.z());
}

// The point of the floor (inset by kCornerInset from its edges, on a 5 cm
// grid) nearest to `corner` horizontally whose distance to every non-floor
// object's footprint is at least kFreeClearance. nullopt if none is.
std::optional<geometry::Vec3> NearestFreePoint(
    const geometry::Aabb& floor, float floor_y, const geometry::Vec3& corner,
    const std::vector<furniture::PlacedObject>& objects) {
  std::vector<geometry::Aabb> footprints;
  for (const furniture::PlacedObject& object : objects) {
    if (object.category != scene::ObjectCategory::kFloor) {
      footprints.push_back(WorldBounds(object).Padded(kFreeClearance));
    }
  }
  std::optional<geometry::Vec3> best;
  float best_distance = 0;
  constexpr float kStep = 0.05f;
  for (float x = floor.min.x() + kCornerInset; x <= floor.max.x() - kCornerInset; x += kStep) {
    for (float z = floor.min.z() + kCornerInset; z <= floor.max.z() - kCornerInset; z += kStep) {
      const float distance = std::hypot(x - corner.x(), z - corner.z());
      if (best && distance >= best_distance) continue;
      const bool free = std::none_of(footprints.begin(), footprints.end(), [&](const auto& b) {
        return x > b.min.x() && x < b.max.x() && z > b.min.z() && z < b.max.z();
      });
      if (free) {
        best = geometry::Vec3(x, floor_y, z);
        best_distance = distance;
      }
    }
  }
  return best;
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

class Demo {
 public:
  Demo(client::Client& client, std::ostream& out, std::ostream& err)
      : client_(client), out_(out), err_(err) {}

  int Run(const DemoArgs& args) {
    const std::string& library_path = args.library;
    absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
        furniture::Catalog::Open(library_path);
    if (!catalog.ok()) {
      err_ << "samp demo: cannot open the furniture library: " << catalog.status().message()
           << "\n";
      return 1;
    }
    auto start = std::chrono::steady_clock::now();
    absl::StatusOr<std::vector<furniture::PlacedObject>> room = furniture::BuildDemoRoom(**catalog);
    if (!room.ok()) {
      err_ << "samp demo: cannot build the demo room: " << room.status().message() << "\n";
      return 1;
    }
    objects_ = *std::move(room);
    const client::SceneSpec scene = ToSceneSpec(objects_);
    size_t triangles = 0;
    for (const furniture::PlacedObject& object : objects_) {
      triangles += object.local_mesh.triangles.size();
    }
    out_ << absl::StrFormat("demo room: %d objects, %d triangles, built in %.3f s from %s\n",
                            objects_.size(), triangles, SecondsSince(start), library_path);
    for (const furniture::PlacedObject& object : objects_) {
      const geometry::Aabb b = WorldBounds(object);
      out_ << absl::StrFormat("  %-14s %-13s %s .. %s\n", object.id,
                              CategoryName(ToClientCategory(object.category)),
                              FormatVec3(ToClient(b.min)), FormatVec3(ToClient(b.max)));
    }

    out_ << "\n== upload\n";
    std::optional<client::SceneInfo> first = Upload(scene);
    if (!first) return 1;
    out_ << "\n== upload again (same content, same id)\n";
    std::optional<client::SceneInfo> second = Upload(scene);
    if (!second) return 1;
    out_ << "same scene_id: " << (second->scene_id == first->scene_id ? "true" : "false") << "\n";
    if (second->scene_id != first->scene_id) {
      err_ << "samp demo: the second upload got a different id\n";
      return 1;
    }
    scene_id_ = first->scene_id;
    const bool paths_ok = PlanAll(*first);
    const bool motion_ok = RunMotion(scene, args);
    return paths_ok && motion_ok ? 0 : 1;
  }

 private:
  std::optional<client::SceneInfo> Upload(const client::SceneSpec& scene) {
    const auto start = std::chrono::steady_clock::now();
    client::Result<client::SceneInfo> info = client_.SetScene(scene);
    const double seconds = SecondsSince(start);
    if (!info.ok()) {
      PrintError(info.error(), err_);
      return std::nullopt;
    }
    const client::SceneInfo& i = info.value();
    uint32_t merged = 0, degenerate = 0, duplicate = 0, flipped = 0;
    std::vector<std::string> unoriented;
    for (const client::RepairReport& r : i.repairs) {
      merged += r.merged_vertices;
      degenerate += r.degenerate_faces;
      duplicate += r.duplicate_faces;
      flipped += r.flipped_faces;
      if (!r.consistently_oriented) unoriented.push_back(r.object_id);
    }
    out_ << "scene_id: " << i.scene_id << "\n"
         << "already_present: " << (i.already_present ? "true" : "false") << "\n"
         << "triangle_count: " << i.triangle_count << "\n"
         << "bounds: " << FormatVec3(i.bounds_min) << " .. " << FormatVec3(i.bounds_max) << "\n"
         << "interactable_objects: " << i.interactable_objects << "\n"
         << absl::StrFormat(
                "repairs: %d objects; merged_vertices %u, degenerate_faces %u, "
                "duplicate_faces %u, flipped_faces %u; not consistently oriented: %s\n",
                i.repairs.size(), merged, degenerate, duplicate, flipped,
                unoriented.empty() ? "none" : absl::StrJoin(unoriented, ", "))
         << absl::StrFormat("build_seconds: %.3f (server), round trip %.3f s\n", i.build_seconds,
                            seconds);
    return i;
  }

  // Plans one path; prints it. An unexpected error makes the demo fail.
  bool Plan(const std::string& label, const geometry::Vec3& from, const geometry::Vec3& to) {
    out_ << "\n== path: " << label << "\n"
         << "from " << FormatVec3(ToClient(from)) << " to " << FormatVec3(ToClient(to)) << "\n";
    const auto start = std::chrono::steady_clock::now();
    client::Result<client::Path> path = client_.PlanPath(scene_id_, ToClient(from), ToClient(to));
    const double seconds = SecondsSince(start);
    if (!path.ok()) {
      PrintError(path.error(), out_);
      return false;
    }
    const client::Path& p = path.value();
    out_ << absl::StrFormat(
        "waypoints: %d, length: %.3f m, partial: %s, goal_distance: %.3f m, round trip: %.2f "
        "ms\n",
        p.waypoints.size(), p.length, p.partial ? "true" : "false", p.goal_distance, 1e3 * seconds);
    for (const client::Vec3& w : p.waypoints) out_ << "  " << FormatVec3(w) << "\n";
    return true;
  }

  bool PlanAll(const client::SceneInfo& info) {
    const std::optional<Placed> floor = FindFirst(objects_, scene::ObjectCategory::kFloor);
    if (!floor) {
      err_ << "samp demo: the demo room has no floor\n";
      return false;
    }
    const float floor_y = floor->bounds.max.y();
    const geometry::Vec3 centre(floor->bounds.Centre().x(), floor_y, floor->bounds.Centre().z());
    bool ok = true;

    struct Target {
      scene::ObjectCategory category;
      const char* what;
      float height;
    };
    for (const Target& target :
         {Target{scene::ObjectCategory::kSofa, "sofa", kSeatHeight},
          Target{scene::ObjectCategory::kBed, "bed", kBedHeight},
          Target{scene::ObjectCategory::kLShapedSofa, "corner sofa", kSeatHeight}}) {
      const std::optional<Placed> placed = FindFirst(objects_, target.category);
      if (!placed) {
        out_ << "\n== path: room centre -> " << target.what << ": the room has none, skipped\n";
        continue;
      }
      const geometry::Vec3 c = placed->bounds.Centre();
      const float y = std::min(floor_y + target.height, placed->bounds.max.y());
      ok &= Plan(
          absl::StrFormat("room centre -> the %s '%s' (seat)", target.what, placed->object->id),
          centre, geometry::Vec3(c.x(), y, c.z()));
    }

    // The corners themselves may hold furniture (the corner sofa does): walk
    // between the free floor points nearest two opposite corners.
    const std::optional<geometry::Vec3> low =
        NearestFreePoint(floor->bounds, floor_y, floor->bounds.min, objects_);
    const std::optional<geometry::Vec3> high =
        NearestFreePoint(floor->bounds, floor_y, floor->bounds.max, objects_);
    if (low && high) {
      ok &=
          Plan("corner to opposite corner (nearest free floor), around the furniture", *low, *high);
    }

    // The table with the largest footprint: its centre is inside furniture,
    // so the path ends next to it.
    std::optional<Placed> table;
    for (const furniture::PlacedObject& object : objects_) {
      if (object.category != scene::ObjectCategory::kTable) continue;
      const Placed candidate{&object, WorldBounds(object)};
      if (!table || FootprintArea(candidate.bounds) > FootprintArea(table->bounds)) {
        table = candidate;
      }
    }
    if (table) {
      const geometry::Vec3 c = table->bounds.Centre();
      ok &= Plan(absl::StrFormat("room centre -> inside the table '%s' (reached next to it)",
                                 table->object->id),
                 centre, geometry::Vec3(c.x(), floor_y, c.z()));
    }

    // A bad request on purpose: the server must refuse it, naming the goal.
    const geometry::Vec3 outside(info.bounds_max.x + kOutsideMargin, floor_y, centre.z());
    out_ << "\n== bad request: goal outside the room\n"
         << "from " << FormatVec3(ToClient(centre)) << " to " << FormatVec3(ToClient(outside))
         << "\n";
    client::Result<client::Path> bad =
        client_.PlanPath(scene_id_, ToClient(centre), ToClient(outside));
    if (bad.ok()) {
      out_ << "unexpected: the server planned a path to a goal outside the scene\n";
      ok = false;
    } else {
      out_ << "refused as expected: ";
      PrintError(bad.error(), out_);
      if (bad.error().code != client::ErrorCode::kInvalidArgument) ok = false;
    }
    return ok;
  }

  // The character's part (see RunDemo). False when a call fails
  // unexpectedly or an output cannot be written.
  bool RunMotion(const client::SceneSpec& scene, const DemoArgs& args) {
    out_ << "\n== motion: a character walks to the sofa, sits, stands up, walks to the bed and "
            "lies down\n";
    const std::optional<Placed> floor = FindFirst(objects_, scene::ObjectCategory::kFloor);
    const std::optional<Placed> sofa = FindFirst(objects_, scene::ObjectCategory::kSofa);
    const std::optional<Placed> bed = FindFirst(objects_, scene::ObjectCategory::kBed);
    if (!floor || !sofa || !bed) {
      err_ << "samp demo: the demo room lacks a floor, a sofa or a bed\n";
      return false;
    }
    // Start at the free floor near a corner from which the path to the sofa
    // turns most, so that the walk goes around furniture; face its first leg.
    const float floor_y = floor->bounds.max.y();
    const geometry::Vec3 seat(sofa->bounds.Centre().x(),
                              std::min(floor_y + kSeatHeight, sofa->bounds.max.y()),
                              sofa->bounds.Centre().z());
    const geometry::Aabb& f = floor->bounds;
    std::optional<client::Path> best;
    for (const geometry::Vec3& corner : {f.min, geometry::Vec3(f.max.x(), f.min.y(), f.min.z()),
                                         geometry::Vec3(f.min.x(), f.min.y(), f.max.z()), f.max}) {
      const std::optional<geometry::Vec3> free = NearestFreePoint(f, floor_y, corner, objects_);
      if (!free) continue;
      client::Result<client::Path> path =
          client_.PlanPath(scene_id_, ToClient(*free), ToClient(seat));
      if (!path.ok()) {
        PrintError(path.error(), err_);
        return false;
      }
      const client::Path& p = path.value();
      if (p.partial || p.waypoints.size() < 2) continue;
      if (!best || p.waypoints.size() > best->waypoints.size() ||
          (p.waypoints.size() == best->waypoints.size() && p.length > best->length)) {
        best = p;
      }
    }
    if (!best) {
      err_ << "samp demo: no free corner of the room reaches the sofa\n";
      return false;
    }
    client::SessionOptions session;
    session.start_position = best->waypoints[0];
    const client::Vec3& next = best->waypoints[1];
    session.start_heading =
        std::atan2(next.x - session.start_position.x, next.z - session.start_position.z);
    session.seed = args.seed;
    const client::Result<client::SessionInfo> created = client_.CreateSession(scene_id_, session);
    if (!created.ok()) {
      PrintError(created.error(), err_);
      return false;
    }
    const std::string& session_id = created.value().session_id;
    out_ << "session_id: " << session_id << "\n"
         << "start: " << FormatVec3(session.start_position)
         << absl::StrFormat(", heading %.1f deg, seed %u", session.start_heading * 180 / M_PI,
                            args.seed)
         << absl::StrFormat(
                " (the free corner whose path to the sofa turns most: %d waypoints, "
                "%.2f m)\n",
                best->waypoints.size(), best->length);

    const auto start_goals = std::chrono::steady_clock::now();
    const client::Result<std::vector<client::Goal>> goals = client_.SampleGoals(
        scene_id_, sofa->object->id, client::Action::kSit, kSampledGoals, args.seed);
    if (!goals.ok() || goals.value().empty()) {
      if (goals.ok()) {
        err_ << "samp demo: SampleGoals returned no goals\n";
      } else {
        PrintError(goals.error(), err_);
      }
      client_.CloseSession(session_id);
      return false;
    }
    out_ << absl::StrFormat("\nGoalNet: %d sit goals on '%s' in %.1f ms\n", goals.value().size(),
                            sofa->object->id, 1e3 * SecondsSince(start_goals));
    for (size_t i = 0; i < goals.value().size(); ++i) {
      const client::Goal& g = goals.value()[i];
      out_ << absl::StrFormat("  goal %d: %s facing %s%s\n", i + 1, FormatVec3(g.position),
                              FormatVec3(g.forward), i == 0 ? "  <- used" : "");
    }

    struct Step {
      std::string label;
      client::Command command;
    };
    std::vector<Step> steps;
    client::Interact sit;
    sit.object_id = sofa->object->id;
    sit.action = client::Action::kSit;
    sit.goal = goals.value().front();
    steps.push_back(
        {absl::StrCat("sit on '", sit.object_id, "' (GoalNet goal 1)"), {sit, kTaskSeconds}});
    steps.push_back({"stand up", {client::StandUp{}, kTaskSeconds}});
    client::Interact lie;
    lie.object_id = bed->object->id;
    lie.action = client::Action::kLieDown;
    steps.push_back(
        {absl::StrCat("lie down on '", lie.object_id, "' (goal sampled by the server)"), {lie}});

    Recording recording;
    bool ok = true;
    const auto start_motion = std::chrono::steady_clock::now();
    for (size_t i = 0; i < steps.size(); ++i) {
      out_ << absl::StrFormat("\n-- step %d: %s\n", i + 1, steps[i].label);
      const auto start_step = std::chrono::steady_clock::now();
      const client::Result<std::monostate> ran =
          RunCommand(client_, session_id, steps[i].label, steps[i].command, kStepFrames,
                     client::Pacing::kAsFastAsPossible, &recording);
      const CommandRun& run = recording.runs.back();
      if (run.plan) PrintPlan(*run.plan, "  ", out_);
      if (!ran.ok()) {
        out_ << absl::StrFormat("  motion: %u frames before the error\n", run.frames);
        PrintError(ran.error(), err_);
        ok = false;
        break;
      }
      PrintRun(run, "  ", out_);
      out_ << absl::StrFormat("  streamed in %.2f s (%.0f frames/s)\n", SecondsSince(start_step),
                              run.frames / std::max(1e-9, SecondsSince(start_step)));
    }
    const double stream_seconds = SecondsSince(start_motion);
    if (const client::Result<std::monostate> closed = client_.CloseSession(session_id);
        !closed.ok()) {
      PrintError(closed.error(), err_);
      ok = false;
    }

    out_ << "\n== motion summary\n";
    int reached = 0;
    for (const CommandRun& run : recording.runs) {
      const bool is_reached =
          !run.summary.cancelled && run.summary.end.reason == client::EndReason::kTaskReached;
      reached += is_reached ? 1 : 0;
      out_ << absl::StrFormat("  %-52s %-16s %7.2f s", run.label, OutcomeName(run.summary),
                              run.Seconds());
      if (!run.summary.end.detail.empty()) out_ << "  (" << run.summary.end.detail << ")";
      out_ << "\n";
    }
    out_ << absl::StrFormat(
        "  tasks reached: %d of %d; motion %.2f s (%d frames) streamed in %.2f s\n", reached,
        steps.size(), recording.frames.size() / 30.0, recording.frames.size(), stream_seconds);

    if (!recording.skeleton || recording.frames.empty()) {
      err_ << "samp demo: no frames were streamed\n";
      return false;
    }
    std::error_code error;
    std::filesystem::create_directories(args.out_dir, error);
    if (error) {
      err_ << "samp demo: cannot create '" << args.out_dir << "': " << error.message() << "\n";
      return false;
    }
    const std::string bvh_path = (std::filesystem::path(args.out_dir) / "demo.bvh").string();
    const std::string png_path = (std::filesystem::path(args.out_dir) / "top_view.png").string();
    if (absl::Status written = WriteMotionBvh(*recording.skeleton, recording.frames, bvh_path);
        !written.ok()) {
      err_ << "samp demo: " << written.message() << "\n";
      return false;
    }
    TopView view;
    view.title = absl::StrFormat("samp demo: sofa, stand up, bed (seed %u)", args.seed);
    view.objects = FootprintsOf(scene);
    for (size_t i = 0; i < goals.value().size(); ++i) {
      // The used goal comes again with the plan, drawn bold.
      if (i > 0) view.goals.push_back({goals.value()[i], false});
    }
    AddRecording(recording, &view);
    if (absl::Status drawn = WriteTopViewPng(view, {}, png_path); !drawn.ok()) {
      err_ << "samp demo: " << drawn.message() << "\n";
      return false;
    }
    out_ << "\nbvh: " << bvh_path
         << absl::StrFormat(" (%d frames at 30 fps)\n", recording.frames.size())
         << "top_view: " << png_path << "\n";
    return ok;
  }

  client::Client& client_;
  std::ostream& out_;
  std::ostream& err_;
  std::vector<furniture::PlacedObject> objects_;
  std::string scene_id_;
};

}  // namespace

int RunDemo(client::Client& client, const DemoArgs& args, std::ostream& out, std::ostream& err) {
  return Demo(client, out, err).Run(args);
}

}  // namespace samp::cli
