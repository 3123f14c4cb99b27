// samp-motion-eval: the motion controller measured in-process with the
// shipped models, on the demo room (issue 7's acceptance figures: sitting on
// the sofa and lying on the bed from fixed starts and seeds) or on any room
// file (issue 15: every seat and bed, starts drawn from the seed).
//
// A run is an episode as a user runs it: the character starts idle, gets an
// Interact command at once, holds the pose for --hold seconds after the
// controller reports it reached and, with --stand_up, stands up until that
// task ends. Per task it prints the reached count, times to reach, the share
// of frames penetrating the furniture (studio/penetration.h, the measure
// docs/quality.md uses for the data) and the goal precision at the end; then
// markdown tables of the stricter measures of metrics.h (docs/quality.md,
// "Measuring on any room"), the walking pelvis height by speed next to the
// training data's (pelvis_reference.h) among them.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/clip/clip.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/motion/character.h"
#include "core/motion/goals.h"
#include "core/motion/world.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"
#include "studio/penetration.h"
#include "studio/room_file.h"
#include "studio/rooms.h"
#include "tools/motion_eval/metrics.h"
#include "tools/motion_eval/pelvis_reference.h"
#include "tools/motion_eval/starts.h"
#include "tools/motion_eval/top_view.h"

ABSL_FLAG(std::string, models, "models",
          "folder holding motionnet.safetensors and goalnet.safetensors");
ABSL_FLAG(std::string, furniture, std::string(samp::furniture::kDefaultCc0Library),
          "the CC0 furniture library the rooms' catalog pieces come from");
ABSL_FLAG(std::string, room, "",
          "a room file (studio/room_file.h; e.g. rooms/held_out_home.room) to run in; empty: "
          "the demo room (core/furniture/demo_room.h)");
ABSL_FLAG(std::string, write_room, "", "write the demo room as a room file to this path and exit");
ABSL_FLAG(std::string, tasks, "sofa:sit,bed:lie",
          "comma-separated object:action pairs (action sit or lie), all (every seat and bed "
          "of the room with each action it affords), go:x:z for a go-to, loco:dx:dz for a "
          "locomote command, idle (a budget of idling)");
ABSL_FLAG(int, runs, 10, "runs per task: run r uses start r and seed seed+r");
ABSL_FLAG(uint64_t, seed, 1, "seed of run 0 (and of the random starts)");
ABSL_FLAG(double, budget, 30.0, "motion seconds a task (and the stand-up) may take");
ABSL_FLAG(double, hold, 1.0, "seconds stepped on after reaching (counted for penetration)");
ABSL_FLAG(std::string, starts, "",
          "semicolon-separated x,z,heading_deg starts (run r uses start r mod their count), "
          "or 'random': per task, points drawn from --seed on the navigable floor at least "
          "1.5 m from the target, with random headings; empty: the demo room's ten fixed "
          "starts, random ones with --room");
ABSL_FLAG(float, agent_radius, 0.3f, "navmesh agent radius (m)");
ABSL_FLAG(bool, stand_up, false,
          "after each reached task and its hold, command StandUp and report how long standing "
          "takes");
ABSL_FLAG(int, bench, 0,
          "instead of the tasks: step this many characters (mixed commands) as one batch for "
          "10 s of motion and print the controller's and the network's time per character "
          "and frame (demo room)");
ABSL_FLAG(bool, list, false, "print the room's objects and exit");
ABSL_FLAG(bool, feed_back_contacts, false,
          "feed the contact stage's corrected pose back to the network "
          "(CharacterOptions::feed_back_contacts) instead of the network's own");
ABSL_FLAG(bool, verbose, false, "print every run and each task's starts");
ABSL_FLAG(int, trace, -1, "print the root and phase every 0.5 s for this run index");
ABSL_FLAG(std::string, pelvis_reference, "",
          "the training data's walking pelvis height by speed: empty, a fixed set of studio "
          "locomotion clips recorded in-process (pelvis_reference.h); or a folder of .sampclip "
          "files (e.g. samp-studio generate --write_clips's clips/), their frames that neither "
          "sit nor lie");
ABSL_FLAG(std::string, top_view, "",
          "write a PNG of the room from above to this path: every run's planned path and goal, "
          "and the root trajectory of run --trace of the first task (run 0 without --trace)");

namespace {

using samp::geometry::Vec3;
namespace motion = samp::motion;
namespace eval = samp::motion_eval;
using eval::Start;

// Ten starts on the free floor of the demo room, each at least 1.5 m from
// the sofa, spread over its open areas (docs/quality.md lists them).
const std::vector<Start> kDefaultStarts = {
    {0.0f, 0.0f, 0.0f},   {1.0f, 0.6f, 90.0f},   {-0.8f, 0.5f, 180.0f},  {2.0f, -0.3f, -90.0f},
    {-2.0f, 0.2f, 45.0f}, {0.4f, -1.2f, 135.0f}, {-1.2f, -0.6f, -45.0f}, {0.3f, 2.0f, 200.0f},
    {3.0f, 0.3f, 270.0f}, {-2.6f, 0.5f, 10.0f},
};

bool ParseStarts(const std::string& text, std::vector<Start>* out) {
  out->clear();
  for (absl::string_view item : absl::StrSplit(text, ';', absl::SkipEmpty())) {
    std::vector<std::string> parts = absl::StrSplit(item, ',');
    Start s;
    if (parts.size() != 3 || !absl::SimpleAtof(parts[0], &s.x) ||
        !absl::SimpleAtof(parts[1], &s.z) || !absl::SimpleAtof(parts[2], &s.heading_deg)) {
      return false;
    }
    out->push_back(s);
  }
  return !out->empty();
}

enum class TaskKind { kInteract, kGoTo, kLocomote, kIdle };

struct Task {
  std::string name;  // as given ("sofa:sit", "go:1:2"), or made by "all"
  TaskKind kind = TaskKind::kIdle;
  std::string object;  // kInteract
  samp::clip::Action action = samp::clip::Action::kSit;
  float x = 0.0f, z = 0.0f;  // kGoTo: the target; kLocomote: the direction
};

// --tasks, with "all" expanded over the scene's seats and beds in scene
// order (sit before lie on an object that affords both).
bool ParseTasks(const std::string& text, const samp::scene::Scene& scene, std::vector<Task>* out) {
  for (absl::string_view item : absl::StrSplit(text, ',', absl::SkipEmpty())) {
    if (item == "all") {
      for (const samp::scene::SceneObject& o : scene.objects()) {
        if (!o.grid.has_value()) continue;
        for (auto [action, word] : {std::pair{samp::clip::Action::kSit, "sit"},
                                    std::pair{samp::clip::Action::kLieDown, "lie"}}) {
          if (!motion::Affords(o.category, action)) continue;
          out->push_back({absl::StrCat(o.id, ":", word), TaskKind::kInteract, o.id, action});
        }
      }
      continue;
    }
    std::vector<std::string> parts = absl::StrSplit(item, ':');
    Task task;
    task.name = std::string(item);
    if (parts.size() == 3 && (parts[0] == "go" || parts[0] == "loco") &&
        absl::SimpleAtof(parts[1], &task.x) && absl::SimpleAtof(parts[2], &task.z)) {
      task.kind = parts[0] == "go" ? TaskKind::kGoTo : TaskKind::kLocomote;
    } else if (parts.size() == 1 && parts[0] == "idle") {
      task.kind = TaskKind::kIdle;
    } else if (parts.size() == 2 && (parts[1] == "sit" || parts[1] == "lie")) {
      task.kind = TaskKind::kInteract;
      task.object = parts[0];
      task.action = parts[1] == "lie" ? samp::clip::Action::kLieDown : samp::clip::Action::kSit;
    } else {
      std::fprintf(stderr, "--tasks: expected object:sit or object:lie, got %s\n",
                   std::string(item).c_str());
      return false;
    }
    out->push_back(task);
  }
  return true;
}

// A failure the controller reported, for the failures table.
struct Failure {
  std::string command;                         // "interact" or "stand up"
  std::string reason;                          // eval::FailureReason of the detail
  motion::Phase phase = motion::Phase::kIdle;  // the frame's when it was reported
  double after = 0.0;                          // [Units: s] since the command
};

struct RunResult {
  bool reached = false;
  double time = 0.0;
  float pelvis_error = 0.0f;  // m, at the end
  float facing_error = 0.0f;  // degrees, at the end
  size_t frames = 0;
  size_t penetrating = 0;
  std::string detail;
  double stand_seconds = -1.0;  // --stand_up: how long standing took, -1 if it did not
  bool stand_asked = false;
  bool partial = false;                     // the planned path ends short of the goal
  std::optional<eval::StrictReach> strict;  // interactions the controller reached
  eval::EpisodeCounts counts;
  std::vector<Failure> failures;
};

float AngleDeg(const Vec3& a, const Vec3& b) { return eval::HorizontalAngleDeg(a, b); }

// The batch the server steps: characters' halves one after another around
// one network evaluation, timed apart.
int Bench(const std::shared_ptr<const motion::World>& world, int count) {
  std::vector<std::unique_ptr<motion::Character>> characters;
  for (int b = 0; b < count; ++b) {
    const Start& st = kDefaultStarts[static_cast<size_t>(b) % kDefaultStarts.size()];
    motion::CharacterOptions options;
    options.start_position = Vec3(st.x + 0.01f * (b / 10), 0.0f, st.z);
    options.start_heading = st.heading_deg * 3.14159265f / 180.0f;
    options.seed = static_cast<uint64_t>(b);
    auto c = motion::Character::Create(world, options);
    if (!c.ok()) {
      std::fprintf(stderr, "%s\n", std::string(c.status().message()).c_str());
      return 1;
    }
    motion::Command command;
    switch (b % 4) {
      case 0:
        command.kind = motion::InteractCommand{"sofa", samp::clip::Action::kSit, std::nullopt, {}};
        break;
      case 1:
        command.kind =
            motion::InteractCommand{"bed", samp::clip::Action::kLieDown, std::nullopt, {}};
        break;
      case 2:
        command.kind = motion::GoToCommand{Vec3(-st.x, 0.0f, -st.z), false};
        break;
      default:
        command.kind = motion::IdleCommand{};
    }
    if (auto plan = (*c)->SetCommand(command); !plan.ok()) {
      std::fprintf(stderr, "%s\n", std::string(plan.status().message()).c_str());
      return 1;
    }
    characters.push_back(*std::move(c));
  }
  const auto& arch = world->motion_net->architecture();
  samp::nn::Matrix x(arch.state_size, count), in(arch.interaction_size, count),
      z(arch.latent_size, count), y;
  samp::model::MotionNetScratch scratch;
  double prepare = 0, evaluate = 0, finish = 0;
  constexpr int kFrames = 300;
  for (int f = 0; f < kFrames; ++f) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int b = 0; b < count; ++b) {
      characters[b]->PrepareFrame(absl::MakeSpan(x.col(b).data(), x.rows()),
                                  absl::MakeSpan(in.col(b).data(), in.rows()),
                                  absl::MakeSpan(z.col(b).data(), z.rows()));
    }
    const auto t1 = std::chrono::steady_clock::now();
    if (auto st = world->motion_net->Evaluate(x, in, z, &scratch, &y); !st.ok()) {
      std::fprintf(stderr, "%s\n", std::string(st.message()).c_str());
      return 1;
    }
    const auto t2 = std::chrono::steady_clock::now();
    for (int b = 0; b < count; ++b) {
      characters[b]->FinishFrame(absl::MakeConstSpan(y.col(b).data(), y.rows()));
    }
    const auto t3 = std::chrono::steady_clock::now();
    prepare += std::chrono::duration<double>(t1 - t0).count();
    evaluate += std::chrono::duration<double>(t2 - t1).count();
    finish += std::chrono::duration<double>(t3 - t2).count();
  }
  const double per = 1e6 / (static_cast<double>(count) * kFrames);
  std::printf(
      "%d characters x %d frames, one thread: per character and frame PrepareFrame "
      "%.1f us, FinishFrame %.1f us, network %.1f us; a tick of all %d: %.2f ms\n",
      count, kFrames, prepare * per, finish * per, evaluate * per, count,
      1e3 * (prepare + evaluate + finish) / kFrames);
  return 0;
}

// The yaw about +Y of a pose made by geometry::YawTranslation, as the float
// that gives back exactly its rotation (so that the demo room read back from
// its room file is the same scene, bit for bit).
float YawOf(const samp::geometry::Rigid& pose) {
  const Eigen::Matrix3f r = pose.linear();
  const double yaw = std::atan2(static_cast<double>(r(0, 2)), static_cast<double>(r(0, 0)));
  // atan2 may land an ulp or two beside the float the pose was made from,
  // or a turn away from it (a half turn made as +pi reads back as -pi).
  for (double turn : {0.0, 2.0 * M_PI, -2.0 * M_PI}) {
    float up = static_cast<float>(yaw + turn), down = up;
    for (int step = 0; step < 4; ++step) {
      if (samp::geometry::YawTranslation(up, Vec3::Zero()).linear() == r) return up;
      if (samp::geometry::YawTranslation(down, Vec3::Zero()).linear() == r) return down;
      up = std::nextafter(up, 10.0f);
      down = std::nextafter(down, -10.0f);
    }
  }
  return static_cast<float>(yaw);
}

// The demo room as a room file: floor and walls as boxes, the catalog pieces
// by their short ids and poses.
int WriteDemoRoom(const std::vector<samp::furniture::PlacedObject>& objects,
                  const std::string& path) {
  samp::studio::Room room;
  room.width = samp::furniture::kDemoRoomWidth;
  room.depth = samp::furniture::kDemoRoomDepth;
  room.inputs = samp::furniture::ToObjectInputs(objects);
  for (const samp::furniture::PlacedObject& o : objects) {
    if (o.catalog_id.empty()) continue;
    samp::studio::RoomPiece piece;
    piece.id = o.id;
    piece.short_id = o.catalog_id;
    piece.category = o.category;
    piece.pose = o.pose;
    piece.yaw = YawOf(o.pose);
    room.clutter.push_back(piece);
  }
  auto text = samp::studio::FormatRoomFile(room);
  if (!text.ok()) {
    std::fprintf(stderr, "%s\n", std::string(text.status().message()).c_str());
    return 1;
  }
  // FormatRoomFile notes a generated room's seed; say what this one is.
  const std::string seed_line = "# room seed 0\n";
  const size_t at = text->find(seed_line);
  const std::string note =
      "# The demo room (core/furniture/demo_room.cc) of Debian's CC0 furniture library,\n"
      "# written by samp-motion-eval --write_room.\n";
  if (at != std::string::npos) text->replace(at, seed_line.size(), note);
  FILE* out = std::fopen(path.c_str(), "wb");
  if (out == nullptr || std::fwrite(text->data(), 1, text->size(), out) != text->size() ||
      std::fclose(out) != 0) {
    std::fprintf(stderr, "--write_room: cannot write %s\n", path.c_str());
    return 1;
  }
  std::printf("wrote %s (%zu objects)\n", path.c_str(), objects.size());
  return 0;
}

// Everything the runs of one task share.
struct EpisodeSetup {
  std::shared_ptr<const motion::World> world;
  double budget = 30.0;
  double hold = 1.0;
  bool stand_up = false;
  int trace = -1;
  bool keep_roots = false;  // for the top view
};

// Scratch of the network's evaluation, and the time spent in each half.
struct Stepper {
  samp::model::MotionNetScratch scratch;
  samp::nn::Matrix x, in, z, y;
  double controller_seconds = 0.0, network_seconds = 0.0;
  size_t total_frames = 0;
};

// Runs one episode; false (after printing why) on an error that ends the
// tool.
bool RunEpisode(const EpisodeSetup& setup, const Task& task, int r, const Start& st, uint64_t seed,
                Stepper* stepper, RunResult* out, eval::DrawnRun* drawn) {
  const std::shared_ptr<const motion::World>& world = setup.world;
  const bool lie = task.kind == TaskKind::kInteract && task.action == samp::clip::Action::kLieDown;
  const double budget = setup.budget;
  const int trace = setup.trace;
  motion::CharacterOptions options;
  options.start_position = Vec3(st.x, 0.0f, st.z);
  options.start_heading = st.heading_deg * 3.14159265f / 180.0f;
  options.seed = seed;
  options.feed_back_contacts = absl::GetFlag(FLAGS_feed_back_contacts);
  auto character = motion::Character::Create(world, options);
  if (!character.ok()) {
    std::fprintf(stderr, "run %d: %s\n", r, std::string(character.status().message()).c_str());
    return false;
  }
  motion::Command command;
  switch (task.kind) {
    case TaskKind::kIdle:
      command.kind = motion::IdleCommand{};
      break;
    case TaskKind::kLocomote:
      command.kind = motion::LocomoteCommand{Vec3(task.x, 0.0f, task.z), 0.0f, false};
      break;
    case TaskKind::kGoTo:
      command.kind = motion::GoToCommand{Vec3(task.x, 0.0f, task.z), false};
      break;
    case TaskKind::kInteract:
      command.kind = motion::InteractCommand{task.object, task.action, std::nullopt, {}};
      break;
  }
  command.time_budget_s = budget;
  auto plan = (*character)->SetCommand(command);
  if (!plan.ok()) {
    std::fprintf(stderr, "run %d: %s\n", r, std::string(plan.status().message()).c_str());
    return false;
  }
  RunResult& result = *out;
  result.partial = plan->partial;
  motion::InteractionGoal goal;
  if (plan->goal.has_value()) {
    goal = *plan->goal;
  } else if (!plan->waypoints.empty()) {
    goal.position = plan->waypoints.back() + Vec3(0.0f, 0.9f, 0.0f);
    goal.forward = Vec3::UnitZ();
  } else {
    // Idle or locomote: the start's pelvis (an idle run's pelvis error
    // is how far it drifted).
    goal.position = (*character)->current().global_positions[0];
    goal.forward = (*character)->current().root.linear() * Vec3::UnitZ();
  }
  drawn->waypoints = plan->waypoints;
  drawn->goal = plan->goal;
  if (trace == r) {
    std::printf("  goal (%.2f, %.2f, %.2f) facing (%.2f, %.2f), %zu waypoints%s\n",
                goal.position.x(), goal.position.y(), goal.position.z(), goal.forward.x(),
                goal.forward.z(), plan->waypoints.size(), plan->partial ? " (partial)" : "");
  }
  samp::clip::Clip clip;
  // The body's proportions: the pelvis heights are shares of its rest
  // pelvis height.
  clip.proportions = (*character)->skeleton().proportions();
  std::vector<motion::Phase> phases;
  double reached_at = -1.0;
  size_t reached_frame = 0;
  double standing_from = -1.0;
  // Goal precision of a seated or lying frame: pelvis distance, and the
  // facing (sitting: the root's forward; lying: pelvis to neck, which
  // the goal's forward points along).
  auto measure_goal = [&](const motion::CharacterFrame& f) {
    result.pelvis_error = (f.global_positions[0] - goal.position).norm();
    if (lie) {
      const Vec3 head = f.global_positions[samp::skeleton::Index(samp::skeleton::Joint::kNeck)] -
                        f.global_positions[0];
      result.facing_error = AngleDeg(head, goal.forward);
    } else {
      result.facing_error = AngleDeg(f.root.linear() * Vec3::UnitZ(), goal.forward);
    }
  };
  samp::nn::Matrix& x = stepper->x;
  samp::nn::Matrix& in = stepper->in;
  samp::nn::Matrix& z = stepper->z;
  samp::nn::Matrix& y = stepper->y;
  while (true) {
    // The two halves timed apart from the network (the controller's
    // own cost per character and frame).
    const auto t0 = std::chrono::steady_clock::now();
    (*character)
        ->PrepareFrame(absl::MakeSpan(x.data(), x.size()), absl::MakeSpan(in.data(), in.size()),
                       absl::MakeSpan(z.data(), z.size()));
    const auto t1 = std::chrono::steady_clock::now();
    if (auto s = world->motion_net->Evaluate(x, in, z, &stepper->scratch, &y); !s.ok()) {
      std::fprintf(stderr, "run %d: %s\n", r, std::string(s.message()).c_str());
      return false;
    }
    const auto t2 = std::chrono::steady_clock::now();
    const motion::CharacterFrame frame_value =
        (*character)->FinishFrame(absl::MakeConstSpan(y.data(), y.size()));
    const auto t3 = std::chrono::steady_clock::now();
    stepper->controller_seconds += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
    stepper->network_seconds += std::chrono::duration<double>(t2 - t1).count();
    const motion::CharacterFrame* frame = &frame_value;
    samp::clip::Frame f;
    f.joints.positions = frame->global_positions;
    f.joints.rotations =
        samp::skeleton::ForwardKinematics(
            (*character)->skeleton(),
            samp::skeleton::Pose{frame->global_positions[0], frame->local_rotations})
            .rotations;
    f.root = frame->root;
    f.actions = frame->actions;
    f.contacts = frame->contacts;
    clip.frames.push_back(f);
    phases.push_back(frame->phase);
    if (setup.keep_roots) {
      drawn->roots.push_back(frame->root.translation());
      drawn->phases.push_back(frame->phase);
    }
    const motion::TaskStatus& ts = (*character)->task();
    if (trace == r && clip.frames.size() % 15 == 0) {
      const Vec3 p = frame->root.translation();
      const Vec3 fw = frame->root.linear() * Vec3::UnitZ();
      std::printf(
          "  t %5.1f root (%5.2f, %5.2f) fwd (%5.2f, %5.2f) pelvis y %.2f d %.2f "
          "a [%.2f %.2f %.2f %.2f %.2f] %s\n",
          frame->time, p.x(), p.z(), fw.x(), fw.z(), frame->global_positions[0].y(),
          (frame->global_positions[0] - goal.position).norm(), frame->actions[0], frame->actions[1],
          frame->actions[2], frame->actions[3], frame->actions[4], motion::PhaseName(frame->phase));
    }
    if (standing_from >= 0) {
      // Standing up: until it is reached or fails.
      if (ts.state == motion::TaskState::kReached) {
        result.stand_seconds = frame->time - standing_from;
        break;
      }
      if (ts.state == motion::TaskState::kFailed) {
        result.failures.push_back({"stand up", eval::FailureReason(ts.detail), frame->phase,
                                   frame->time - ts.started_at});
        break;
      }
      continue;
    }
    if (ts.state == motion::TaskState::kNone && frame->time >= budget) {
      // Idle and locomote have no end: "reached" when the budget ends.
      reached_at = frame->time;
      measure_goal(*frame);
      break;
    }
    if (ts.state == motion::TaskState::kReached && reached_at < 0) {
      reached_at = frame->time;
      reached_frame = clip.frames.size() - 1;
    }
    if (ts.state == motion::TaskState::kFailed) {
      result.detail = ts.detail;
      result.failures.push_back(
          {"interact", eval::FailureReason(ts.detail), frame->phase, frame->time - ts.started_at});
      break;
    }
    if (reached_at >= 0 && frame->time >= reached_at + setup.hold) {
      measure_goal(*frame);
      if (!setup.stand_up) break;
      motion::Command stand;
      stand.kind = motion::StandUpCommand{};
      stand.time_budget_s = budget;
      if (auto s = (*character)->SetCommand(stand); !s.ok()) {
        std::fprintf(stderr, "run %d: %s\n", r, std::string(s.status().message()).c_str());
        return false;
      }
      standing_from = frame->time;
      result.stand_asked = true;
    }
  }
  result.reached = reached_at >= 0;
  result.time = result.reached ? reached_at : (*character)->time();
  if (!result.reached) measure_goal((*character)->current());
  clip.frame_rate = 30.0f;
  const samp::scene::Scene& scene = *world->scene;
  auto pen = samp::studio::MeasurePenetration(clip, scene);
  if (!pen.ok()) {
    std::fprintf(stderr, "run %d: %s\n", r, std::string(pen.status().message()).c_str());
    return false;
  }
  if (trace == r) {
    for (int c = 0; c < samp::studio::kBodyCapsuleCount; ++c) {
      if (pen->frames_per_capsule[c] > 0) {
        std::printf("  %s: %zu frames\n", samp::studio::CapsuleName(c).c_str(),
                    pen->frames_per_capsule[c]);
      }
    }
    std::printf(
        "  worst %.3f m (%s) at frame %zu\n", pen->worst.depth,
        pen->worst.capsule >= 0 ? samp::studio::CapsuleName(pen->worst.capsule).c_str() : "-",
        pen->worst.frame);
  }
  result.frames = pen->frames;
  result.penetrating = pen->penetrating_frames;
  stepper->total_frames += clip.frames.size();

  eval::EpisodeScene where;
  where.scene = &scene;
  where.navmesh = world->navmesh.get();
  where.floor = world->floor.get();
  where.target = task.kind == TaskKind::kInteract ? scene.FindObject(task.object) : nullptr;
  auto counts = eval::MeasureEpisode(clip, phases, where);
  if (!counts.ok()) {
    std::fprintf(stderr, "run %d: %s\n", r, std::string(counts.status().message()).c_str());
    return false;
  }
  result.counts = *counts;
  size_t by_stage = 0;
  for (size_t p : counts->penetrating) by_stage += p;
  if (by_stage != result.penetrating) {
    // Penetration is per frame, so the stages must add up to the clip's.
    std::fprintf(stderr, "run %d: penetrating frames by stage add to %zu, the clip has %zu\n", r,
                 by_stage, result.penetrating);
    return false;
  }
  if (task.kind == TaskKind::kInteract && result.reached) {
    auto strict = eval::JudgeReach(clip.frames[reached_frame], goal, task.action, where);
    if (!strict.ok()) {
      std::fprintf(stderr, "run %d: %s\n", r, std::string(strict.status().message()).c_str());
      return false;
    }
    result.strict = *strict;
  }
  return true;
}

std::string StrictText(const eval::StrictReach& s) {
  return absl::StrFormat(
      "strict %s (pelvis %.1f cm, rest %+.1f cm, facing %.1f deg, joint %.1f cm)",
      s.Passes() ? "ok" : "MISSED", 100.0f * s.horizontal_error_m, 100.0f * s.rest_offset_m,
      s.facing_error_deg, 100.0f * s.deepest_joint_m);
}

// One task's (or all tasks') figures for the tables.
struct Summary {
  std::string name;
  bool interact = false;
  int runs = 0, reached = 0, strict = 0, partial = 0;
  int miss_horizontal = 0, miss_resting = 0, miss_facing = 0, miss_clear = 0;
  double sum_time = 0, max_time = 0, sum_pe = 0, sum_fe = 0;
  int stand_asked = 0, stood = 0;
  double sum_stand = 0, max_stand = 0;
  eval::EpisodeCounts counts;

  void AddRun(const RunResult& r) {
    ++runs;
    partial += r.partial;
    counts.Add(r.counts);
    if (r.stand_asked) {
      ++stand_asked;
      if (r.stand_seconds >= 0) {
        ++stood;
        sum_stand += r.stand_seconds;
        max_stand = std::max(max_stand, r.stand_seconds);
      }
    }
    if (!r.reached) return;
    ++reached;
    sum_time += r.time;
    max_time = std::max(max_time, r.time);
    sum_pe += r.pelvis_error;
    sum_fe += r.facing_error;
    if (!r.strict.has_value()) return;
    strict += r.strict->Passes();
    miss_horizontal += !r.strict->horizontal;
    miss_resting += !r.strict->resting;
    miss_facing += !r.strict->facing;
    miss_clear += !r.strict->clear;
  }
  void Add(const Summary& o) {
    interact = interact || o.interact;
    runs += o.runs, reached += o.reached, strict += o.strict, partial += o.partial;
    miss_horizontal += o.miss_horizontal, miss_resting += o.miss_resting;
    miss_facing += o.miss_facing, miss_clear += o.miss_clear;
    sum_time += o.sum_time, max_time = std::max(max_time, o.max_time);
    sum_pe += o.sum_pe, sum_fe += o.sum_fe;
    stand_asked += o.stand_asked, stood += o.stood;
    sum_stand += o.sum_stand, max_stand = std::max(max_stand, o.max_stand);
    counts.Add(o.counts);
  }
};

std::string Share(size_t part, size_t whole) {
  if (whole == 0) return "-";
  return absl::StrFormat("%.1f %%", 100.0 * static_cast<double>(part) / static_cast<double>(whole));
}

// A share whose target is zero: the frame count too, so that a few frames
// do not read as "0.0 %".
std::string Frames(size_t part, size_t whole) {
  if (whole == 0) return "-";
  return part == 0 ? "0" : absl::StrCat(part, " (", Share(part, whole), ")");
}

std::string TaskLabel(const Task& task) {
  if (task.kind != TaskKind::kInteract) return absl::StrCat("`", task.name, "`");
  return absl::StrCat(task.action == samp::clip::Action::kLieDown ? "lie on `" : "sit on `",
                      task.object, "`");
}

// Failures by task index, command and "reason (phase)", in task order.
using FailureMap = std::map<std::tuple<size_t, std::string, std::string>, std::vector<Failure>>;

// A pelvis height in cm, "-" without frames.
std::string HeightCm(const eval::PelvisHeights& h, int bin) {
  if (h.frames[bin] == 0) return "-";
  return absl::StrFormat("%.1f", 100.0 * h.MeanHeight(bin));
}

// The walking pelvis height by speed bin, the data's first, then each
// row's with its difference from the data where both have enough frames.
void PrintPelvisTable(const std::vector<const Summary*>& rows,
                      const eval::PelvisReference& reference) {
  const eval::MetricOptions options;
  std::string header = "\n| walking pelvis height, cm (minus the data; frames) |";
  std::string rule = "|---|";
  for (int b = 0; b < eval::kSpeedBinCount; ++b) {
    absl::StrAppend(&header, " ", eval::SpeedBinName(b), " m/s |");
    absl::StrAppend(&rule, "---|");
  }
  absl::StrAppend(&header,
                  absl::StrFormat(" largest difference (bins of %zu frames or more) |\n",
                                  options.pelvis_min_frames),
                  rule, "---|\n");
  std::printf("%s", header.c_str());
  std::string data_row = absl::StrCat("| data: ", reference.source, " |");
  for (int b = 0; b < eval::kSpeedBinCount; ++b) {
    absl::StrAppend(&data_row, " ", HeightCm(reference.heights, b), " (",
                    reference.heights.frames[b], ") |");
  }
  std::printf("%s - |\n", data_row.c_str());
  for (const Summary* s : rows) {
    const eval::PelvisHeights& h = s->counts.walking_pelvis;
    const eval::PelvisComparison c = eval::ComparePelvisHeights(h, reference.heights, options);
    std::string row = absl::StrCat("| ", s->name, " |");
    for (int b = 0; b < eval::kSpeedBinCount; ++b) {
      if (h.frames[b] == 0) {
        absl::StrAppend(&row, " - |");
        continue;
      }
      absl::StrAppend(&row, " ", HeightCm(h, b), " (",
                      std::isnan(c.difference_m[b])
                          ? std::string("")
                          : absl::StrFormat("%+.1f; ", 100.0 * c.difference_m[b]),
                      h.frames[b], ") |");
    }
    if (c.compared_bins == 0) {
      absl::StrAppend(&row, " - |");
    } else {
      absl::StrAppend(
          &row,
          absl::StrFormat(
              " %.1f cm at %s m/s%s |", 100.0 * c.largest_abs_m, eval::SpeedBinName(c.largest_bin),
              c.within_bar ? ""
                           : absl::StrFormat(" (over %.0f cm)", 100.0 * options.pelvis_bar_m)));
    }
    std::printf("%s\n", row.c_str());
  }
}

void PrintTables(const std::vector<Summary>& summaries, const FailureMap& failures,
                 const eval::PelvisReference& pelvis_reference) {
  Summary all;
  all.name = "all";
  for (const Summary& s : summaries) all.Add(s);
  std::vector<const Summary*> rows;
  for (const Summary& s : summaries) rows.push_back(&s);
  if (summaries.size() > 1) rows.push_back(&all);

  std::printf(
      "\n| task | reached | strict | time to reach, mean / max | pelvis / facing error at the end "
      "| penetrating frames: walking / getting down / resting / standing up | feet below surface "
      "| mid-stance foot speed | root off the navigable floor (off the navmesh at the target) "
      "| joint outside walls | stood up |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Summary* s : rows) {
    const double n = std::max(1, s->reached);
    const eval::EpisodeCounts& c = s->counts;
    std::string pen;
    for (int st = 0; st < eval::kStageCount; ++st) {
      absl::StrAppend(&pen, st > 0 ? " / " : "", Share(c.penetrating[st], c.stage_frames[st]));
    }
    absl::StrAppend(&pen, absl::StrFormat(" (of %zu)", c.frames));
    std::printf(
        "| %s | %d / %d | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", s->name.c_str(),
        s->reached, s->runs,
        s->interact ? absl::StrFormat("%d / %d", s->strict, s->runs).c_str() : "-",
        s->reached > 0 ? absl::StrFormat("%.1f / %.1f s", s->sum_time / n, s->max_time).c_str()
                       : "-",
        s->reached > 0
            ? absl::StrFormat("%.1f cm / %.1f deg", 100.0 * s->sum_pe / n, s->sum_fe / n).c_str()
            : "-",
        pen.c_str(), Frames(c.feet_below_surface, c.frames).c_str(),
        c.stance_samples > 0 ? absl::StrFormat("%.3f m/s", c.MeanStanceSpeed()).c_str() : "-",
        absl::StrCat(Frames(c.off_navmesh, c.frames), " (",
                     Share(c.off_navmesh_at_target, c.frames), ")")
            .c_str(),
        Frames(c.outside_walls, c.frames).c_str(),
        s->stand_asked > 0 ? absl::StrFormat("%d / %d, %.1f / %.1f s", s->stood, s->stand_asked,
                                             s->sum_stand / std::max(1, s->stood), s->max_stand)
                                 .c_str()
                           : "-");
  }

  std::printf(
      "\n| task | reached | strict | pelvis > 8 cm from the goal | not resting on the surface | "
      "facing > 15 deg off | a joint > 3 cm inside | partial paths |\n"
      "|---|---|---|---|---|---|---|---|\n");
  for (const Summary* s : rows) {
    if (!s->interact) continue;
    std::printf("| %s | %d / %d | %d / %d | %d | %d | %d | %d | %d |\n", s->name.c_str(),
                s->reached, s->runs, s->strict, s->runs, s->miss_horizontal, s->miss_resting,
                s->miss_facing, s->miss_clear, s->partial);
  }

  PrintPelvisTable(rows, pelvis_reference);

  if (failures.empty()) {
    std::printf("\nNo failures.\n");
    return;
  }
  std::printf(
      "\n| task | command | reason (phase) | runs | reported after the command, mean / max |\n"
      "|---|---|---|---|---|\n");
  for (const auto& [key, list] : failures) {
    double sum = 0, max = 0;
    for (const Failure& f : list) sum += f.after, max = std::max(max, f.after);
    std::printf("| %s | %s | %s | %zu | %.1f / %.1f s |\n",
                summaries[std::get<0>(key)].name.c_str(), std::get<1>(key).c_str(),
                std::get<2>(key).c_str(), list.size(), sum / static_cast<double>(list.size()), max);
  }
}

int Main() {
  const std::string starts_flag = absl::GetFlag(FLAGS_starts);
  const std::string room_path = absl::GetFlag(FLAGS_room);
  const bool random_starts = starts_flag == "random" || (starts_flag.empty() && !room_path.empty());
  std::vector<Start> fixed_starts = kDefaultStarts;
  if (!starts_flag.empty() && !random_starts && !ParseStarts(starts_flag, &fixed_starts)) {
    std::fprintf(stderr, "--starts: expected x,z,heading_deg;... or random\n");
    return 2;
  }
  if (!absl::GetFlag(FLAGS_write_room).empty() && !room_path.empty()) {
    std::fprintf(stderr, "--write_room writes the demo room; leave out --room\n");
    return 2;
  }
  auto catalog = samp::furniture::Catalog::Open(absl::GetFlag(FLAGS_furniture));
  if (!catalog.ok()) {
    std::fprintf(stderr, "%s\n", std::string(catalog.status().message()).c_str());
    return 1;
  }
  std::shared_ptr<const samp::scene::Scene> shared_scene;
  if (room_path.empty()) {
    auto room = samp::furniture::BuildDemoRoom(**catalog);
    if (!room.ok()) {
      std::fprintf(stderr, "%s\n", std::string(room.status().message()).c_str());
      return 1;
    }
    if (!absl::GetFlag(FLAGS_write_room).empty()) {
      return WriteDemoRoom(*room, absl::GetFlag(FLAGS_write_room));
    }
    auto scene = samp::scene::Scene::Build(samp::furniture::ToObjectInputs(*room),
                                           samp::scene::SceneBuildOptions{});
    if (!scene.ok()) {
      std::fprintf(stderr, "%s\n", std::string(scene.status().message()).c_str());
      return 1;
    }
    shared_scene = *std::move(scene);
  } else {
    auto scene = samp::studio::LoadRoomScene(room_path, **catalog);
    if (!scene.ok()) {
      std::fprintf(stderr, "%s\n", std::string(scene.status().message()).c_str());
      return 1;
    }
    shared_scene = *std::move(scene);
  }
  if (absl::GetFlag(FLAGS_list)) {
    for (const auto& o : shared_scene->objects()) {
      std::printf("%-14s %-14s x [%6.2f, %6.2f] y [%5.2f, %5.2f] z [%6.2f, %6.2f]\n", o.id.c_str(),
                  std::string(samp::scene::CategoryName(o.category)).c_str(),
                  o.world_bounds.min.x(), o.world_bounds.max.x(), o.world_bounds.min.y(),
                  o.world_bounds.max.y(), o.world_bounds.min.z(), o.world_bounds.max.z());
    }
    return 0;
  }
  std::vector<Task> tasks;
  if (!ParseTasks(absl::GetFlag(FLAGS_tasks), *shared_scene, &tasks)) return 2;
  const std::string models = absl::GetFlag(FLAGS_models) + "/";
  auto motion_net = samp::model::MotionNet::Load(models + "motionnet.safetensors");
  if (!motion_net.ok()) {
    std::fprintf(stderr, "%s\n", std::string(motion_net.status().message()).c_str());
    return 1;
  }
  auto goal_net = samp::model::GoalNet::Load(models + "goalnet.safetensors");
  if (!goal_net.ok()) {
    std::fprintf(stderr, "%s\n", std::string(goal_net.status().message()).c_str());
    return 1;
  }
  samp::nav::AgentParams agent;
  agent.radius = absl::GetFlag(FLAGS_agent_radius);
  auto world = motion::BuildWorld(
      shared_scene, agent, std::shared_ptr<const samp::model::MotionNet>(*std::move(motion_net)),
      std::shared_ptr<const samp::model::GoalNet>(*std::move(goal_net)));
  if (!world.ok()) {
    std::fprintf(stderr, "%s\n", std::string(world.status().message()).c_str());
    return 1;
  }

  if (absl::GetFlag(FLAGS_bench) > 0) return Bench(*world, absl::GetFlag(FLAGS_bench));
  const auto reference_start = std::chrono::steady_clock::now();
  const std::string reference_folder = absl::GetFlag(FLAGS_pelvis_reference);
  absl::StatusOr<eval::PelvisReference> pelvis_reference =
      reference_folder.empty() ? eval::StudioPelvisReference()
                               : eval::ClipsPelvisReference(reference_folder);
  if (!pelvis_reference.ok()) {
    std::fprintf(stderr, "--pelvis_reference: %s\n",
                 std::string(pelvis_reference.status().message()).c_str());
    return 1;
  }
  std::printf(
      "pelvis reference: %s, %zu frames in %.2f s\n", pelvis_reference->source.c_str(),
      pelvis_reference->heights.TotalFrames(),
      std::chrono::duration<double>(std::chrono::steady_clock::now() - reference_start).count());
  const int runs = absl::GetFlag(FLAGS_runs);
  const uint64_t seed = absl::GetFlag(FLAGS_seed);
  const bool verbose = absl::GetFlag(FLAGS_verbose);
  const std::string top_view = absl::GetFlag(FLAGS_top_view);
  EpisodeSetup setup;
  setup.world = *world;
  setup.budget = absl::GetFlag(FLAGS_budget);
  setup.hold = absl::GetFlag(FLAGS_hold);
  setup.stand_up = absl::GetFlag(FLAGS_stand_up);
  setup.trace = absl::GetFlag(FLAGS_trace);
  Stepper stepper;
  const auto& arch = (*world)->motion_net->architecture();
  stepper.x = samp::nn::Matrix(arch.state_size, 1);
  stepper.in = samp::nn::Matrix(arch.interaction_size, 1);
  stepper.z = samp::nn::Matrix(arch.latent_size, 1);
  auto wall_start = std::chrono::steady_clock::now();
  std::vector<Summary> summaries;
  FailureMap failures;
  std::vector<eval::DrawnRun> drawn_runs;
  for (size_t t = 0; t < tasks.size(); ++t) {
    const Task& task = tasks[t];
    std::vector<Start> starts = fixed_starts;
    if (random_starts) {
      const samp::scene::SceneObject* target =
          task.kind == TaskKind::kInteract ? shared_scene->FindObject(task.object) : nullptr;
      if (task.kind == TaskKind::kInteract && target == nullptr) {
        std::fprintf(stderr, "--tasks: no object '%s' in the room\n", task.object.c_str());
        return 2;
      }
      auto drawn = eval::DrawStarts(*shared_scene, *(*world)->navmesh, *(*world)->floor,
                                    eval::FloorArea(*shared_scene), target, seed, runs);
      if (!drawn.ok()) {
        std::fprintf(stderr, "%s: %s\n", task.name.c_str(),
                     std::string(drawn.status().message()).c_str());
        return 1;
      }
      starts = *std::move(drawn);
    }
    if (verbose) {
      std::string list;
      for (const Start& s : starts) {
        absl::StrAppend(&list, list.empty() ? "" : "; ",
                        absl::StrFormat("%.2f,%.2f,%.0f", s.x, s.z, s.heading_deg));
      }
      std::printf("%s starts%s: %s\n", task.name.c_str(),
                  random_starts ? absl::StrFormat(" (random, seed %llu)",
                                                  static_cast<unsigned long long>(seed))
                                      .c_str()
                                : "",
                  list.c_str());
    }
    Summary summary;
    summary.name = TaskLabel(task);
    summary.interact = task.kind == TaskKind::kInteract;
    std::vector<RunResult> results;
    for (int r = 0; r < runs; ++r) {
      const Start& st = starts[static_cast<size_t>(r) % starts.size()];
      const uint64_t run_seed = seed + static_cast<uint64_t>(r);
      setup.keep_roots = !top_view.empty() && t == 0 && r == std::max(0, setup.trace);
      RunResult result;
      eval::DrawnRun drawn;
      if (!RunEpisode(setup, task, r, st, run_seed, &stepper, &result, &drawn)) return 1;
      if (verbose) {
        std::printf(
            "%s run %d start (%.1f, %.1f, %.0f) seed %llu: %s at %.1f s, pelvis %.3f m, "
            "facing %.1f deg, penetrating %.1f%%%s%s%s%s%s\n",
            task.name.c_str(), r, st.x, st.z, st.heading_deg,
            static_cast<unsigned long long>(run_seed), result.reached ? "reached" : "FAILED",
            result.time, result.pelvis_error, result.facing_error,
            100.0 * static_cast<double>(result.penetrating) / std::max<size_t>(1, result.frames),
            result.stand_seconds >= 0
                ? absl::StrFormat(", stood up in %.1f s", result.stand_seconds).c_str()
                : (result.stand_asked ? ", did NOT stand up" : ""),
            result.partial ? ", partial path" : "",
            result.strict.has_value() ? absl::StrCat(", ", StrictText(*result.strict)).c_str() : "",
            result.detail.empty() ? "" : ": ", result.detail.c_str());
      }
      for (const Failure& f : result.failures) {
        failures[{t, f.command, absl::StrCat(f.reason, " (", motion::PhaseName(f.phase), ")")}]
            .push_back(f);
      }
      summary.AddRun(result);
      drawn_runs.push_back(std::move(drawn));
      results.push_back(std::move(result));
    }
    // The line of issue 7's figures, unchanged.
    int reached = 0;
    double sum_time = 0, max_time = 0, sum_pe = 0, sum_fe = 0;
    size_t frames = 0, penetrating = 0;
    for (const RunResult& r : results) {
      frames += r.frames;
      penetrating += r.penetrating;
      if (!r.reached) continue;
      ++reached;
      sum_time += r.time;
      max_time = std::max(max_time, r.time);
      sum_pe += r.pelvis_error;
      sum_fe += r.facing_error;
    }
    const double n = std::max(1, reached);
    std::printf(
        "%-12s reached %d/%zu  time mean %.1f s max %.1f s  penetrating %.1f%% of %zu "
        "frames  pelvis error %.1f cm  facing error %.1f deg (means over reached runs)\n",
        task.name.c_str(), reached, results.size(), sum_time / n, max_time,
        100.0 * static_cast<double>(penetrating) / std::max<size_t>(1, frames), frames,
        100.0 * sum_pe / n, sum_fe / n);
    if (setup.stand_up) {
      std::printf("%-12s stood up %d/%d  time mean %.1f s max %.1f s\n", task.name.c_str(),
                  summary.stood, summary.stand_asked,
                  summary.sum_stand / std::max(1, summary.stood), summary.max_stand);
    }
    summaries.push_back(std::move(summary));
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "%zu frames in %.1f s wall; per frame: controller (PrepareFrame + FinishFrame) "
      "%.1f us, network %.1f us\n",
      stepper.total_frames, wall,
      1e6 * stepper.controller_seconds / std::max<size_t>(1, stepper.total_frames),
      1e6 * stepper.network_seconds / std::max<size_t>(1, stepper.total_frames));
  PrintTables(summaries, failures, *pelvis_reference);
  if (!top_view.empty()) {
    const std::string title =
        absl::StrCat(room_path.empty() ? "demo room" : room_path, ": ", absl::GetFlag(FLAGS_tasks),
                     ", ", runs, " runs, seed ", seed);
    if (auto s = eval::WriteTopView(*shared_scene, drawn_runs, title, top_view); !s.ok()) {
      std::fprintf(stderr, "--top_view: %s\n", std::string(s.message()).c_str());
      return 1;
    }
    std::printf("wrote %s\n", top_view.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "samp-motion-eval [--room=FILE] [--runs=10] [--tasks=sofa:sit,bed:lie|all] [--budget=30] "
      "[--hold=1] [--stand_up]: the motion controller's figures on the demo room or a room file "
      "(docs/quality.md)");
  absl::ParseCommandLine(argc, argv);
  return Main();
}
