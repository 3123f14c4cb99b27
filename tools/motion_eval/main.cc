// samp-motion-eval: the motion controller's acceptance figures on the demo
// room (issue 7): runs of sitting on the sofa and lying on the bed from
// fixed starts and seeds, in-process with the shipped models, and per task
// the reached count, times to reach, the share of frames penetrating the
// furniture (studio/penetration.h, the measure docs/quality.md uses for the
// data) and the goal precision at the end.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/flags/parse.h"
#include "absl/flags/usage.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_split.h"
#include "core/clip/clip.h"
#include "core/furniture/catalog.h"
#include "core/furniture/demo_room.h"
#include "core/model/goal_net.h"
#include "core/model/motion_net.h"
#include "core/motion/character.h"
#include "core/motion/world.h"
#include "core/scene/scene.h"
#include "core/skeleton/skeleton.h"
#include "studio/penetration.h"

ABSL_FLAG(std::string, models, "models",
          "folder holding motionnet.safetensors and goalnet.safetensors");
ABSL_FLAG(std::string, furniture, std::string(samp::furniture::kDefaultCc0Library),
          "the CC0 furniture library the demo room is built from");
ABSL_FLAG(std::string, tasks, "sofa:sit,bed:lie",
          "comma-separated object:action pairs (action sit or lie), go:x:z for a go-to, "
          "loco:dx:dz for a locomote command, idle (a budget of idling)");
ABSL_FLAG(int, runs, 10, "runs per task: run r uses start r mod the start count and seed seed+r");
ABSL_FLAG(uint64_t, seed, 1, "seed of run 0");
ABSL_FLAG(double, budget, 30.0, "motion seconds a task may take");
ABSL_FLAG(double, hold, 1.0, "seconds stepped on after reaching (counted for penetration)");
ABSL_FLAG(std::string, starts, "",
          "semicolon-separated x,z,heading_deg starts; empty: the default ten");
ABSL_FLAG(float, agent_radius, 0.3f, "navmesh agent radius (m)");
ABSL_FLAG(bool, stand_up, false,
          "after each reached task, command StandUp and report how long standing takes");
ABSL_FLAG(int, bench, 0,
          "instead of the tasks: step this many characters (mixed commands) as one batch for "
          "10 s of motion and print the controller's and the network's time per character "
          "and frame");
ABSL_FLAG(bool, list, false, "print the room's objects and exit");
ABSL_FLAG(bool, verbose, false, "print every run");
ABSL_FLAG(int, trace, -1, "print the root and phase every 0.5 s for this run index");

namespace {

using samp::geometry::Vec3;
namespace motion = samp::motion;

struct Start {
  float x, z, heading_deg;
};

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

struct RunResult {
  bool reached = false;
  double time = 0.0;
  float pelvis_error = 0.0f;  // m, at the end
  float facing_error = 0.0f;  // degrees, at the end
  size_t frames = 0;
  size_t penetrating = 0;
  std::string detail;
  double stand_seconds = -1.0;  // --stand_up: how long standing took, -1 if it did not
};

float AngleDeg(const Vec3& a, const Vec3& b) {
  const Vec3 ha(a.x(), 0, a.z());
  const Vec3 hb(b.x(), 0, b.z());
  if (ha.norm() < 1e-6f || hb.norm() < 1e-6f) return 180.0f;
  const float c = std::clamp(ha.normalized().dot(hb.normalized()), -1.0f, 1.0f);
  return std::acos(c) * 180.0f / 3.14159265f;
}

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
        command.kind = motion::InteractCommand{"sofa", samp::clip::Action::kSit, std::nullopt};
        break;
      case 1:
        command.kind = motion::InteractCommand{"bed", samp::clip::Action::kLieDown, std::nullopt};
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

int Main() {
  std::vector<Start> starts = kDefaultStarts;
  if (!absl::GetFlag(FLAGS_starts).empty() && !ParseStarts(absl::GetFlag(FLAGS_starts), &starts)) {
    std::fprintf(stderr, "--starts: expected x,z,heading_deg;...\n");
    return 2;
  }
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
  auto catalog = samp::furniture::Catalog::Open(absl::GetFlag(FLAGS_furniture));
  if (!catalog.ok()) {
    std::fprintf(stderr, "%s\n", std::string(catalog.status().message()).c_str());
    return 1;
  }
  auto room = samp::furniture::BuildDemoRoom(**catalog);
  if (!room.ok()) {
    std::fprintf(stderr, "%s\n", std::string(room.status().message()).c_str());
    return 1;
  }
  auto scene = samp::scene::Scene::Build(samp::furniture::ToObjectInputs(*room),
                                         samp::scene::SceneBuildOptions{});
  if (!scene.ok()) {
    std::fprintf(stderr, "%s\n", std::string(scene.status().message()).c_str());
    return 1;
  }
  std::shared_ptr<const samp::scene::Scene> shared_scene(*std::move(scene));
  if (absl::GetFlag(FLAGS_list)) {
    for (const auto& o : shared_scene->objects()) {
      std::printf("%-14s %-14s x [%6.2f, %6.2f] y [%5.2f, %5.2f] z [%6.2f, %6.2f]\n", o.id.c_str(),
                  std::string(samp::scene::CategoryName(o.category)).c_str(),
                  o.world_bounds.min.x(), o.world_bounds.max.x(), o.world_bounds.min.y(),
                  o.world_bounds.max.y(), o.world_bounds.min.z(), o.world_bounds.max.z());
    }
    return 0;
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
  const int runs = absl::GetFlag(FLAGS_runs);
  const double budget = absl::GetFlag(FLAGS_budget);
  const double hold = absl::GetFlag(FLAGS_hold);
  samp::model::MotionNetScratch scratch;
  const auto& arch = (*world)->motion_net->architecture();
  samp::nn::Matrix x(arch.state_size, 1), in(arch.interaction_size, 1), z(arch.latent_size, 1), y;
  double controller_seconds = 0.0, network_seconds = 0.0;
  auto wall_start = std::chrono::steady_clock::now();
  size_t total_frames = 0;
  for (absl::string_view task :
       absl::StrSplit(absl::GetFlag(FLAGS_tasks), ',', absl::SkipEmpty())) {
    std::vector<std::string> parts = absl::StrSplit(task, ':');
    float go_x = 0, go_z = 0;
    const bool go = parts.size() == 3 && (parts[0] == "go" || parts[0] == "loco") &&
                    absl::SimpleAtof(parts[1], &go_x) && absl::SimpleAtof(parts[2], &go_z);
    const bool loco = go && parts[0] == "loco";
    const bool idle = parts.size() == 1 && parts[0] == "idle";
    if (!go && !idle && (parts.size() != 2 || (parts[1] != "sit" && parts[1] != "lie"))) {
      std::fprintf(stderr, "--tasks: expected object:sit or object:lie, got %s\n",
                   std::string(task).c_str());
      return 2;
    }
    const bool lie = !go && !idle && parts[1] == "lie";
    std::vector<RunResult> results;
    for (int r = 0; r < runs; ++r) {
      const Start& st = starts[static_cast<size_t>(r) % starts.size()];
      motion::CharacterOptions options;
      options.start_position = Vec3(st.x, 0.0f, st.z);
      options.start_heading = st.heading_deg * 3.14159265f / 180.0f;
      options.seed = absl::GetFlag(FLAGS_seed) + static_cast<uint64_t>(r);
      auto character = motion::Character::Create(*world, options);
      if (!character.ok()) {
        std::fprintf(stderr, "run %d: %s\n", r, std::string(character.status().message()).c_str());
        return 1;
      }
      motion::Command command;
      if (idle) {
        command.kind = motion::IdleCommand{};
      } else if (loco) {
        command.kind = motion::LocomoteCommand{Vec3(go_x, 0.0f, go_z), 0.0f, false};
      } else if (go) {
        command.kind = motion::GoToCommand{Vec3(go_x, 0.0f, go_z), false};
      } else {
        command.kind = motion::InteractCommand{
            parts[0], lie ? samp::clip::Action::kLieDown : samp::clip::Action::kSit, std::nullopt};
      }
      command.time_budget_s = budget;
      auto plan = (*character)->SetCommand(command);
      if (!plan.ok()) {
        std::fprintf(stderr, "run %d: %s\n", r, std::string(plan.status().message()).c_str());
        return 1;
      }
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
      if (absl::GetFlag(FLAGS_trace) == r) {
        std::printf("  goal (%.2f, %.2f, %.2f) facing (%.2f, %.2f), %zu waypoints%s\n",
                    goal.position.x(), goal.position.y(), goal.position.z(), goal.forward.x(),
                    goal.forward.z(), plan->waypoints.size(), plan->partial ? " (partial)" : "");
      }
      samp::clip::Clip clip;
      RunResult result;
      double reached_at = -1.0;
      double standing_from = -1.0;
      const int trace = absl::GetFlag(FLAGS_trace);
      // Goal precision of a seated or lying frame: pelvis distance, and the
      // facing (sitting: the root's forward; lying: pelvis to neck, which
      // the goal's forward points along).
      auto measure_goal = [&](const motion::CharacterFrame& f) {
        result.pelvis_error = (f.global_positions[0] - goal.position).norm();
        if (lie) {
          const Vec3 head =
              f.global_positions[samp::skeleton::Index(samp::skeleton::Joint::kNeck)] -
              f.global_positions[0];
          result.facing_error = AngleDeg(head, goal.forward);
        } else {
          result.facing_error = AngleDeg(f.root.linear() * Vec3::UnitZ(), goal.forward);
        }
      };
      while (true) {
        // The two halves timed apart from the network (the controller's
        // own cost per character and frame).
        const auto t0 = std::chrono::steady_clock::now();
        (*character)
            ->PrepareFrame(absl::MakeSpan(x.data(), x.size()), absl::MakeSpan(in.data(), in.size()),
                           absl::MakeSpan(z.data(), z.size()));
        const auto t1 = std::chrono::steady_clock::now();
        if (auto st = (*world)->motion_net->Evaluate(x, in, z, &scratch, &y); !st.ok()) {
          std::fprintf(stderr, "run %d: %s\n", r, std::string(st.message()).c_str());
          return 1;
        }
        const auto t2 = std::chrono::steady_clock::now();
        const motion::CharacterFrame frame_value =
            (*character)->FinishFrame(absl::MakeConstSpan(y.data(), y.size()));
        const auto t3 = std::chrono::steady_clock::now();
        controller_seconds += std::chrono::duration<double>((t1 - t0) + (t3 - t2)).count();
        network_seconds += std::chrono::duration<double>(t2 - t1).count();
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
        const motion::TaskStatus& ts = (*character)->task();
        if (trace == r && clip.frames.size() % 15 == 0) {
          const Vec3 p = frame->root.translation();
          const Vec3 fw = frame->root.linear() * Vec3::UnitZ();
          std::printf(
              "  t %5.1f root (%5.2f, %5.2f) fwd (%5.2f, %5.2f) pelvis y %.2f d %.2f "
              "a [%.2f %.2f %.2f %.2f %.2f] %s\n",
              frame->time, p.x(), p.z(), fw.x(), fw.z(), frame->global_positions[0].y(),
              (frame->global_positions[0] - goal.position).norm(), frame->actions[0],
              frame->actions[1], frame->actions[2], frame->actions[3], frame->actions[4],
              motion::PhaseName(frame->phase));
        }
        if (standing_from >= 0) {
          // Standing up: until it is reached or fails.
          if (ts.state == motion::TaskState::kReached) {
            result.stand_seconds = frame->time - standing_from;
            break;
          }
          if (ts.state == motion::TaskState::kFailed) break;
          continue;
        }
        if (ts.state == motion::TaskState::kNone && frame->time >= budget) {
          // Idle and locomote have no end: "reached" when the budget ends.
          reached_at = frame->time;
          measure_goal(*frame);
          break;
        }
        if (ts.state == motion::TaskState::kReached && reached_at < 0) reached_at = frame->time;
        if (ts.state == motion::TaskState::kFailed) {
          result.detail = ts.detail;
          break;
        }
        if (reached_at >= 0 && frame->time >= reached_at + hold) {
          measure_goal(*frame);
          if (!absl::GetFlag(FLAGS_stand_up)) break;
          motion::Command stand;
          stand.kind = motion::StandUpCommand{};
          stand.time_budget_s = budget;
          if (auto st = (*character)->SetCommand(stand); !st.ok()) {
            std::fprintf(stderr, "run %d: %s\n", r, std::string(st.status().message()).c_str());
            return 1;
          }
          standing_from = frame->time;
        }
      }
      result.reached = reached_at >= 0;
      result.time = result.reached ? reached_at : (*character)->time();
      if (!result.reached) measure_goal((*character)->current());
      clip.frame_rate = 30.0f;
      auto pen = samp::studio::MeasurePenetration(clip, *shared_scene);
      if (!pen.ok()) {
        std::fprintf(stderr, "run %d: %s\n", r, std::string(pen.status().message()).c_str());
        return 1;
      }
      if (absl::GetFlag(FLAGS_trace) == r) {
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
      total_frames += clip.frames.size();
      if (absl::GetFlag(FLAGS_verbose)) {
        std::printf(
            "%s run %d start (%.1f, %.1f, %.0f) seed %llu: %s at %.1f s, pelvis %.3f m, "
            "facing %.1f deg, penetrating %.1f%% %s\n",
            std::string(task).c_str(), r, st.x, st.z, st.heading_deg,
            static_cast<unsigned long long>(options.seed), result.reached ? "reached" : "FAILED",
            result.time, result.pelvis_error, result.facing_error,
            100.0 * static_cast<double>(result.penetrating) / std::max<size_t>(1, result.frames),
            result.stand_seconds >= 0
                ? absl::StrFormat(", stood up in %.1f s", result.stand_seconds).c_str()
                : (standing_from >= 0 ? ", did NOT stand up" : ""),
            result.detail.c_str());
      }
      results.push_back(result);
    }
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
    int stood = 0, asked = 0;
    double sum_stand = 0, max_stand = 0;
    for (const RunResult& r : results) {
      if (!r.reached || !absl::GetFlag(FLAGS_stand_up)) continue;
      ++asked;
      if (r.stand_seconds < 0) continue;
      ++stood;
      sum_stand += r.stand_seconds;
      max_stand = std::max(max_stand, r.stand_seconds);
    }
    const double n = std::max(1, reached);
    std::printf(
        "%-12s reached %d/%zu  time mean %.1f s max %.1f s  penetrating %.1f%% of %zu "
        "frames  pelvis error %.1f cm  facing error %.1f deg (means over reached runs)\n",
        std::string(task).c_str(), reached, results.size(), sum_time / n, max_time,
        100.0 * static_cast<double>(penetrating) / std::max<size_t>(1, frames), frames,
        100.0 * sum_pe / n, sum_fe / n);
    if (absl::GetFlag(FLAGS_stand_up)) {
      std::printf("%-12s stood up %d/%d  time mean %.1f s max %.1f s\n", std::string(task).c_str(),
                  stood, asked, sum_stand / std::max(1, stood), max_stand);
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "%zu frames in %.1f s wall; per frame: controller (PrepareFrame + FinishFrame) "
      "%.1f us, network %.1f us\n",
      total_frames, wall, 1e6 * controller_seconds / std::max<size_t>(1, total_frames),
      1e6 * network_seconds / std::max<size_t>(1, total_frames));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  absl::SetProgramUsageMessage(
      "samp-motion-eval [--runs=10] [--tasks=sofa:sit,bed:lie] [--budget=30]: the motion "
      "controller's acceptance figures on the demo room");
  absl::ParseCommandLine(argc, argv);
  return Main();
}
