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
#include "studio/parametric/library.h"
#include "studio/penetration.h"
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

// The dataset's own penetration targets (issue 18): overall and per
// category of furniture, with every goal reached.
bool CategoryPasses(const GenerateReport::CategoryCount& c) {
  return c.goals.Passes() && c.penetration.PenetratingShare() <= kMaxCategoryPenetratingShare;
}
bool DatasetPasses(const GenerateReport& r) {
  if (r.penetration.PenetratingShare() > kMaxDatasetPenetratingShare) return false;
  return std::all_of(r.categories.begin(), r.categories.end(), CategoryPasses);
}

void PrintReport(std::FILE* out, const GenerateReport& r) {
  std::fprintf(out, "generated %llu rooms, %llu clips (twins of both kinds included) in %.1f s\n",
               static_cast<unsigned long long>(r.rooms), static_cast<unsigned long long>(r.clips),
               r.seconds);
  std::fprintf(out, "MotionNet dataset %s: %llu frames (train %llu, test %llu)\n",
               r.motion_path.c_str(), static_cast<unsigned long long>(r.frames),
               static_cast<unsigned long long>(r.train_frames),
               static_cast<unsigned long long>(r.test_frames));
  auto share = [&](uint64_t frames) {
    return r.frames > 0 ? 100.0 * static_cast<double>(frames) / static_cast<double>(r.frames) : 0.0;
  };
  std::fprintf(out, "  augmented twins (scaled objects): %llu clips, %llu frames (%.1f %%)\n",
               static_cast<unsigned long long>(r.augmented_clips),
               static_cast<unsigned long long>(r.augmented_frames), share(r.augmented_frames));
  std::fprintf(
      out,
      "  switched twins (other objects): %llu clips, %llu frames (%.1f %%); %llu drawn had no "
      "object that fits\n",
      static_cast<unsigned long long>(r.switched_clips),
      static_cast<unsigned long long>(r.switched_frames), share(r.switched_frames),
      static_cast<unsigned long long>(r.switch_skipped));
  std::fprintf(out, "  frames by strongest action:");
  for (int a = 0; a < clip::kActionCount; ++a) {
    std::fprintf(out, " %s %llu (%.1f %%)", kActionNames[a],
                 static_cast<unsigned long long>(r.frames_per_action[a]),
                 r.frames > 0 ? 100.0 * static_cast<double>(r.frames_per_action[a]) /
                                    static_cast<double>(r.frames)
                              : 0.0);
  }
  std::fprintf(out, "\n");
  std::fprintf(out, "GoalNet dataset %s: %llu samples (train %llu, test %llu) of %d objects\n",
               r.goal_path.c_str(), static_cast<unsigned long long>(r.goal_samples),
               static_cast<unsigned long long>(r.goal_train_samples),
               static_cast<unsigned long long>(r.goal_test_samples), r.goal_objects);
  std::fprintf(
      out,
      "objects sat or lain on by category (train / test), GoalNet samples, and the clips on "
      "them:\n");
  std::fprintf(out, "  %-14s %11s %8s %6s %9s %13s %14s\n", "category", "objects", "goalnet",
               "clips", "frames", "goals reached", "penetrating");
  for (const GenerateReport::CategoryCount& c : r.categories) {
    std::fprintf(
        out, "  %-14s %5d / %3d %8llu %6llu %9llu %6llu / %4llu %11.2f %%   %s\n",
        std::string(scene::CategoryName(c.category)).c_str(), c.train_objects, c.test_objects,
        static_cast<unsigned long long>(c.goal_samples), static_cast<unsigned long long>(c.clips),
        static_cast<unsigned long long>(c.frames), static_cast<unsigned long long>(c.goals.reached),
        static_cast<unsigned long long>(c.goals.interactions),
        100.0 * c.penetration.PenetratingShare(), Verdict(CategoryPasses(c)));
  }
  std::fprintf(
      out,
      "  targets: every goal reached; penetrating frames <= %.0f %% per category, <= %.0f %% "
      "overall (%.2f %%)   %s\n",
      100.0 * kMaxCategoryPenetratingShare, 100.0 * kMaxDatasetPenetratingShare,
      100.0 * r.penetration.PenetratingShare(), Verdict(DatasetPasses(r)));
  std::fprintf(out, "takes: %llu clips performed again (%llu performances for %llu clips)\n",
               static_cast<unsigned long long>(r.retaken_clips),
               static_cast<unsigned long long>(r.takes), static_cast<unsigned long long>(r.clips));
  std::fprintf(out, "quality over all clips:\n");
  std::fflush(out);
  PrintClipReport(out, r.quality, CheckOptions());
  PrintSceneReport(out, r.penetration, r.contacts);
  std::fprintf(out,
               "  contacts as synthesised %.3f %% on geometry; %zu of %zu labels dropped by "
               "ConfirmContacts\n",
               100.0 * r.claimed_contacts.Share(), r.claimed_contacts.labels - r.contacts.labels,
               r.claimed_contacts.labels);
}

// The data report's coverage: approaches, and the heights and depths of
// the furniture used, per category.
void PrintCoverage(std::FILE* out, const GenerateReport& r) {
  std::fprintf(out,
               "interaction clips by final approach (0 = straight in from the front, 180 = from "
               "behind):\n  0-45 deg %llu, 45-90 deg %llu, 90-135 deg %llu, 135-180 deg %llu\n",
               static_cast<unsigned long long>(r.approaches[0]),
               static_cast<unsigned long long>(r.approaches[1]),
               static_cast<unsigned long long>(r.approaches[2]),
               static_cast<unsigned long long>(r.approaches[3]));
  std::fprintf(out, "seat and mattress heights, and seat depths ahead of the pelvis, used:\n");
  for (const GenerateReport::CategoryCount& c : r.categories) {
    if (c.clips == 0) continue;
    std::fprintf(out, "  %-14s height %.2f-%.2f m, depth %.2f-%.2f m\n",
                 std::string(scene::CategoryName(c.category)).c_str(), c.min_surface, c.max_surface,
                 c.min_front, c.max_front);
  }
}

// The data report's per-object table: every object sat or lain on.
void PrintObjects(std::FILE* out, const GenerateReport& r) {
  std::fprintf(out, "objects sat or lain on (%zu):\n", r.objects.size());
  std::fprintf(out, "  %-28s %-14s %-5s %6s %6s %5s %8s %7s %7s %7s %12s\n", "object", "category",
               "split", "seat", "depth", "clips", "frames", "sit", "lie", "goals", "penetrating");
  for (const GenerateReport::ObjectCount& o : r.objects) {
    std::fprintf(
        out, "  %-28s %-14s %-5s %6.2f %6.2f %5llu %8llu %7llu %7llu %3llu/%-3llu %10.2f %%\n",
        o.object_id.c_str(), std::string(scene::CategoryName(o.category)).c_str(),
        o.test ? "test" : "train", o.surface_height, o.seat_front,
        static_cast<unsigned long long>(o.clips), static_cast<unsigned long long>(o.frames),
        static_cast<unsigned long long>(o.frames_per_action[3]),
        static_cast<unsigned long long>(o.frames_per_action[4]),
        static_cast<unsigned long long>(o.goals.reached),
        static_cast<unsigned long long>(o.goals.interactions),
        100.0 * o.penetration.PenetratingShare());
  }
}

}  // namespace

const char kGenerateUsage[] =
    "       samp-studio generate --out=DIR [--mini] [--seed=N] [--frames=N]\n"
    "                            [--clips_per_room=N] [--test_room_every=N]\n"
    "                            [--goal_samples=N] [--threads=N] [--library=PATH]\n"
    "                            [--augment_share=F] [--switch_share=F] [--parametric=N]\n"
    "                            [--write_clips] [--quiet]\n"
    "  generates the MotionNet and GoalNet datasets (docs/datasets.md) in DIR from\n"
    "  clips in procedurally furnished rooms (default 150000 frames, 400 GoalNet\n"
    "  samples per object, 2 threads; --mini: 2500 frames, 10 samples per object,\n"
    "  for CI), then prints their composition and quality. A share F (default 0.5)\n"
    "  of the clips that sit or lie also get an augmented twin on the object scaled,\n"
    "  and a share (default 0.25) a switched twin on another object of the same\n"
    "  category and split put in its place. --parametric=N adds N generated seats\n"
    "  and beds (docs/furniture.md) to the library's.\n"
    "  exit: 0 done and all targets met, 3 a target missed, 2 usage error, 1 failure\n";

int RunGenerate(const std::vector<std::string>& args) {
  GenerateOptions options;
  std::string library_path(furniture::kDefaultCc0Library);
  bool quiet = false;
  bool mini = false;
  int parametric = 0;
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
    } else if (Flag(arg, "parametric", &v)) {
      if (!absl::SimpleAtoi(v, &parametric)) return Usage("--parametric: not a number: " + v);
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
  if (absl::Status s = parametric::AppendParametricItems(parametric, &*library); !s.ok()) {
    if (absl::IsInvalidArgument(s)) return Usage("--" + std::string(s.message()));
    std::fprintf(stderr, "samp-studio generate: %s\n", std::string(s.message()).c_str());
    return kExitFailure;
  }
  absl::StatusOr<GenerateReport> report =
      GenerateDatasets(*library, options, quiet ? nullptr : stderr);
  if (!report.ok()) {
    std::fprintf(stderr, "samp-studio generate: %s\n",
                 std::string(report.status().message()).c_str());
    return kExitFailure;
  }
  PrintReport(stdout, *report);
  // The data report, written with the dataset.
  const std::string report_path = options.out_dir + "/report.txt";
  if (std::FILE* file = std::fopen(report_path.c_str(), "w"); file != nullptr) {
    PrintReport(file, *report);
    PrintCoverage(file, *report);
    PrintObjects(file, *report);
    const bool written = std::fclose(file) == 0;
    if (!written) {
      std::fprintf(stderr, "samp-studio generate: %s: cannot write\n", report_path.c_str());
      return kExitFailure;
    }
    std::printf("data report: %s\n", report_path.c_str());
  } else {
    std::fprintf(stderr, "samp-studio generate: %s: cannot write\n", report_path.c_str());
    return kExitFailure;
  }
  return report->quality.Passes() && report->contacts.Passes() && report->penetration.Passes() &&
                 DatasetPasses(*report)
             ? kExitDone
             : kExitTargetMissed;
}

}  // namespace samp::studio
