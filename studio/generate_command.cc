#include "studio/generate_command.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/numbers.h"
#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "core/scene/object_category.h"
#include "studio/generate.h"
#include "studio/report_print.h"

namespace samp::studio {
namespace {

constexpr int kExitDone = 0;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitTargetMissed = 3;

const char* const kActionNames[] = {"idle", "walk", "run", "sit", "lie_down"};

int Usage(const std::string& message) {
  std::fprintf(stderr, "samp-studio generate: %s\n%s", message.c_str(), kGenerateUsage);
  return kExitUsage;
}

// "--name=value" -> value when `arg` starts with "--name=".
bool Flag(const std::string& arg, const char* name, std::string* value) {
  const std::string prefix = std::string("--") + name + "=";
  if (arg.rfind(prefix, 0) != 0) return false;
  *value = arg.substr(prefix.size());
  return true;
}

void PrintReport(const GenerateReport& r) {
  std::printf("generated %llu rooms, %llu clips (twins of both kinds included) in %.1f s\n",
              static_cast<unsigned long long>(r.rooms), static_cast<unsigned long long>(r.clips),
              r.seconds);
  std::printf("MotionNet dataset %s: %llu frames (train %llu, test %llu)\n", r.motion_path.c_str(),
              static_cast<unsigned long long>(r.frames),
              static_cast<unsigned long long>(r.train_frames),
              static_cast<unsigned long long>(r.test_frames));
  auto share = [&](uint64_t frames) {
    return r.frames > 0 ? 100.0 * static_cast<double>(frames) / static_cast<double>(r.frames) : 0.0;
  };
  std::printf("  augmented twins (scaled objects): %llu clips, %llu frames (%.1f %%)\n",
              static_cast<unsigned long long>(r.augmented_clips),
              static_cast<unsigned long long>(r.augmented_frames), share(r.augmented_frames));
  std::printf(
      "  switched twins (other objects): %llu clips, %llu frames (%.1f %%); %llu drawn had no "
      "object that fits\n",
      static_cast<unsigned long long>(r.switched_clips),
      static_cast<unsigned long long>(r.switched_frames), share(r.switched_frames),
      static_cast<unsigned long long>(r.switch_skipped));
  std::printf("  frames by strongest action:");
  for (int a = 0; a < clip::kActionCount; ++a) {
    std::printf(" %s %llu (%.1f %%)", kActionNames[a],
                static_cast<unsigned long long>(r.frames_per_action[a]),
                r.frames > 0 ? 100.0 * static_cast<double>(r.frames_per_action[a]) /
                                   static_cast<double>(r.frames)
                             : 0.0);
  }
  std::printf("\n");
  std::printf("GoalNet dataset %s: %llu samples (train %llu, test %llu) of %d objects\n",
              r.goal_path.c_str(), static_cast<unsigned long long>(r.goal_samples),
              static_cast<unsigned long long>(r.goal_train_samples),
              static_cast<unsigned long long>(r.goal_test_samples), r.goal_objects);
  std::printf("objects sat or lain on, by category (train / test), and GoalNet samples:\n");
  for (const GenerateReport::CategoryCount& c : r.categories) {
    std::printf("  %-14s %3d / %3d   goal samples %llu\n",
                std::string(scene::CategoryName(c.category)).c_str(), c.train_objects,
                c.test_objects, static_cast<unsigned long long>(c.goal_samples));
  }
  std::printf("takes: %llu clips performed again (%llu performances for %llu clips)\n",
              static_cast<unsigned long long>(r.retaken_clips),
              static_cast<unsigned long long>(r.takes), static_cast<unsigned long long>(r.clips));
  std::printf("quality over all clips:\n");
  std::fflush(stdout);
  PrintClipReport(stdout, r.quality, CheckOptions());
  PrintSceneReport(stdout, r.penetration, r.contacts);
  std::printf(
      "  contacts as synthesised %.3f %% on geometry; %zu of %zu labels dropped by "
      "ConfirmContacts\n",
      100.0 * r.claimed_contacts.Share(), r.claimed_contacts.labels - r.contacts.labels,
      r.claimed_contacts.labels);
}

}  // namespace

const char kGenerateUsage[] =
    "       samp-studio generate --out=DIR [--mini] [--seed=N] [--frames=N]\n"
    "                            [--clips_per_room=N] [--test_room_every=N]\n"
    "                            [--goal_samples=N] [--threads=N] [--library=PATH]\n"
    "                            [--augment_share=F] [--switch_share=F]\n"
    "                            [--write_clips] [--quiet]\n"
    "  generates the MotionNet and GoalNet datasets (docs/datasets.md) in DIR from\n"
    "  clips in procedurally furnished rooms (default 150000 frames, 400 GoalNet\n"
    "  samples per object, 2 threads; --mini: 2500 frames, 10 samples per object,\n"
    "  for CI), then prints their composition and quality. A share F (default 0.5)\n"
    "  of the clips that sit or lie also get an augmented twin on the object scaled,\n"
    "  and a share (default 0.25) a switched twin on another object of the same\n"
    "  category and split put in its place.\n"
    "  exit: 0 done and all targets met, 3 a target missed, 2 usage error, 1 failure\n";

int RunGenerate(const std::vector<std::string>& args) {
  GenerateOptions options;
  std::string library_path(furniture::kDefaultCc0Library);
  bool quiet = false;
  bool mini = false;
  for (const std::string& arg : args) {
    if (arg == "--mini") mini = true;
  }
  if (mini) {
    options.target_frames = 2500;
    options.clips_per_room = 2;
    options.test_room_every = 2;
    options.goal_samples_per_object = 10;
  }
  for (const std::string& arg : args) {
    std::string v;
    if (arg == "--mini") continue;
    if (arg == "--quiet") {
      quiet = true;
    } else if (arg == "--write_clips") {
      options.write_clips = true;
    } else if (Flag(arg, "out", &v)) {
      options.out_dir = v;
    } else if (Flag(arg, "library", &v)) {
      library_path = v;
    } else if (Flag(arg, "seed", &v)) {
      if (!absl::SimpleAtoi(v, &options.seed)) return Usage("--seed: not a number: " + v);
    } else if (Flag(arg, "frames", &v)) {
      if (!absl::SimpleAtoi(v, &options.target_frames))
        return Usage("--frames: not a number: " + v);
    } else if (Flag(arg, "clips_per_room", &v)) {
      if (!absl::SimpleAtoi(v, &options.clips_per_room)) {
        return Usage("--clips_per_room: not a number: " + v);
      }
    } else if (Flag(arg, "test_room_every", &v)) {
      if (!absl::SimpleAtoi(v, &options.test_room_every)) {
        return Usage("--test_room_every: not a number: " + v);
      }
    } else if (Flag(arg, "goal_samples", &v)) {
      if (!absl::SimpleAtoi(v, &options.goal_samples_per_object)) {
        return Usage("--goal_samples: not a number: " + v);
      }
    } else if (Flag(arg, "augment_share", &v)) {
      if (!absl::SimpleAtof(v, &options.augment_share)) {
        return Usage("--augment_share: not a number: " + v);
      }
    } else if (Flag(arg, "switch_share", &v)) {
      if (!absl::SimpleAtof(v, &options.switch_share)) {
        return Usage("--switch_share: not a number: " + v);
      }
    } else if (Flag(arg, "threads", &v)) {
      if (!absl::SimpleAtoi(v, &options.threads)) return Usage("--threads: not a number: " + v);
    } else {
      return Usage("unknown argument " + arg);
    }
  }
  if (options.out_dir.empty()) return Usage("--out is required");
  if (absl::Status s = ValidateGenerateOptions(options); !s.ok()) {
    return Usage(std::string(s.message()));
  }
  absl::StatusOr<std::unique_ptr<furniture::Catalog>> catalog =
      furniture::Catalog::Open(library_path);
  if (!catalog.ok()) {
    std::fprintf(stderr, "samp-studio generate: %s\n",
                 std::string(catalog.status().message()).c_str());
    return kExitFailure;
  }
  if (!quiet)
    std::fprintf(stderr, "building the furniture library from %s ...\n", library_path.c_str());
  absl::StatusOr<furniture::FurnitureLibrary> library = furniture::BuildFurnitureLibrary(**catalog);
  if (!library.ok()) {
    std::fprintf(stderr, "samp-studio generate: %s\n",
                 std::string(library.status().message()).c_str());
    return kExitFailure;
  }
  absl::StatusOr<GenerateReport> report =
      GenerateDatasets(*library, options, quiet ? nullptr : stderr);
  if (!report.ok()) {
    std::fprintf(stderr, "samp-studio generate: %s\n",
                 std::string(report.status().message()).c_str());
    return kExitFailure;
  }
  PrintReport(*report);
  return report->quality.Passes() && report->contacts.Passes() && report->penetration.Passes()
             ? kExitDone
             : kExitTargetMissed;
}

}  // namespace samp::studio
