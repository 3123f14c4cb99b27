// samp-studio: the motion-capture studio's command line.
//
//   samp-studio record --scenario=NAME [--seed=N | --seeds=A-B]
//                      [--route_seed=N] --out=CLIP [--picture=SVG] [--bvh=FILE]
//
// records the named scenario (studio/scenarios.h) performed by the style of
// each seed (studio/style.h) with the studio's procedural locomotion, and
// writes the clip (docs/clip-format.md), optionally a picture of it
// (core/clip_picture) and a BVH (core/bvh/export.h). "{seed}" in a path is
// replaced by the style seed; with --seeds every path must contain it. The
// route is planned once per call, so the clips of one call differ only by
// style.
// Exit status: 0 recorded, 2 usage error, 1 a scenario, locomotion or write
// failure.
//
//   samp-studio check [--floor=Y] [--room=FILE|auto] [--library=PATH]
//                     CLIP... [--group NAME CLIP...]...
//
// reads clip files (docs/clip-format.md) and prints, per clip and over all
// of them, each quality figure of studio/checks.h with its target and PASS or
// FAIL, then the diversity (APD) of each group: the clips after `--group
// NAME` up to the next --group, or, with no --group, all clips given (they
// are taken to be runs of one command with different seeds). A group named
// after an action (walk, run, sit, lie_down) also prints the paper's figures.
// With --room, each clip is also measured against the room it was recorded
// in (studio/room_file.h): body penetration and contacts on geometry
// (studio/penetration.h), with their targets.
// Exit status: 0 when every target passes, 3 when one fails, 2 on a usage
// error, 1 when a file cannot be read.
//
//   samp-studio furniture [--library=PATH]
//
// builds the furniture library (core/furniture/seats.h) from a Sweet Home 3D
// library (default: Debian's CC0 one) and prints each item (short id,
// category, size, goals, held-out flag, why its goals could not be found),
// the excluded entries and a summary per category (docs/furniture.md).
// Exit status: 0 listed, 2 usage error, 1 the library cannot be read.
//
//   samp-studio realism [--activity=...] [--plot=FILE.png] [--reference=PATH]... FILE...
//
// measures BVH files and clips against real motion capture
// (studio/realism/realism_command.h, docs/quality.md "Realism").
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_replace.h"
#include "core/bvh/bvh.h"
#include "core/bvh/export.h"
#include "core/clip/clip.h"
#include "core/clip_picture/clip_picture.h"
#include "core/furniture/catalog.h"
#include "core/furniture/seats.h"
#include "core/scene/object_category.h"
#include "studio/checks.h"
#include "studio/command_flags.h"
#include "studio/contact_sheet.h"
#include "studio/generate_command.h"
#include "studio/locomotion.h"
#include "studio/parametric/parametric_command.h"
#include "studio/penetration.h"
#include "studio/realism/realism_command.h"
#include "studio/report_print.h"
#include "studio/room_file.h"
#include "studio/scenarios.h"
#include "studio/style.h"

namespace {

using samp::studio::ClipReport;
using samp::studio::FlagValue;

constexpr int kExitPass = 0;
constexpr int kExitUnreadable = 1;
constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;
constexpr int kExitTargetFailed = 3;

constexpr char kUsage[] =
    "usage: samp-studio record --scenario=NAME [--seed=N | --seeds=A-B] [--route_seed=N]\n"
    "                          --out=CLIP [--picture=SVG] [--bvh=FILE]\n"
    "  records scenario NAME (idle, walk, run, turn, mixed, room) along the route of\n"
    "  --route_seed (default 1), performed by the style of --seed (default 1), and\n"
    "  writes the clip, optionally an SVG picture and a BVH. --seeds=A-B records each\n"
    "  seed from A to B (at most 1000); every path must then contain {seed}.\n"
    "  exit: 0 recorded, 2 usage error, 1 scenario, locomotion or write failure\n"
    "       samp-studio check [--floor=Y] [--room=FILE|auto] [--library=PATH]\n"
    "                         CLIP... [--group NAME CLIP...]...\n"
    "  prints foot skating, bone length error, feet below the floor, joint-limit\n"
    "  violations, goals reached and pelvis jerk per clip and overall, and the\n"
    "  diversity (APD) of each group of clips (all clips when no --group is given).\n"
    "  --room: also body penetration and contacts against the room the clips were\n"
    "  recorded in: a room file (docs/studio.md), or 'auto' for the one generate\n"
    "  wrote next to each clip (<name>.room beside <name>.sampclip if there is one,\n"
    "  as for augmented twins, else <room>-c<N>.sampclip -> <room>.room); its catalog\n"
    "  pieces come from --library (default: Debian's CC0 library).\n"
    "  exit: 0 all targets pass, 3 a target fails, 2 usage error, 1 unreadable file\n"
    "       samp-studio furniture [--library=PATH]\n"
    "  lists the furniture library built from PATH (default: Debian's CC0 library):\n"
    "  per item its category, size, goals, held-out flag and goal failure; then the\n"
    "  excluded entries and a summary per category.\n"
    "  exit: 0 listed, 2 usage error, 1 unreadable library\n";

struct Group {
  std::string name;  // empty: the clips given before any --group
  std::vector<std::string> paths;
};

struct PaperApd {
  std::string_view action;
  double captured;  // the paper's ground truth
  double samp;      // the paper's model
};
// method.md's results table.
constexpr PaperApd kPaperApd[] = {
    {"walk", 5.95, 5.63}, {"run", 7.74, 5.75}, {"sit", 5.18, 5.05}, {"lie_down", 7.52, 6.69}};

using samp::studio::Verdict;

// --room=auto: the room file generate wrote next to the clip: the clip's
// own, "<dir>/<name>.room" beside "<dir>/<name>.sampclip", when there is one
// (an augmented twin's variant room, "gen-s<seed>-r<room>-c<clip>-scaled"),
// else its room's, "<dir>/gen-s<seed>-r<room>-c<clip>.sampclip" ->
// "<dir>/gen-s<seed>-r<room>.room".
std::string AutoRoomPath(const std::string& clip_path) {
  const size_t slash = clip_path.find_last_of('/');
  const size_t name_start = slash == std::string::npos ? 0 : slash + 1;
  const size_t dot = clip_path.rfind('.');
  if (dot != std::string::npos && dot > name_start) {
    const std::string own = clip_path.substr(0, dot) + ".room";
    if (std::filesystem::exists(own)) return own;
  }
  const size_t clip_mark = clip_path.rfind("-c");
  if (clip_mark == std::string::npos || clip_mark < name_start) return "";
  return clip_path.substr(0, clip_mark) + ".room";
}

int RunCheck(const std::vector<std::string>& args) {
  samp::studio::CheckOptions options;
  std::vector<Group> groups(1);
  std::string room;  // "", "auto" or a room file
  std::string library_path(samp::furniture::kDefaultCc0Library);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--room=", 0) == 0) {
      room = arg.substr(7);
      if (room.empty()) {
        std::fprintf(stderr, "samp-studio: --room needs a file or 'auto'\n%s", kUsage);
        return kExitUsage;
      }
    } else if (arg.rfind("--library=", 0) == 0) {
      library_path = arg.substr(10);
    } else if (arg.rfind("--floor=", 0) == 0) {
      if (!absl::SimpleAtof(arg.substr(8), &options.floor_height)) {
        std::fprintf(stderr, "samp-studio: --floor: not a number: %s\n%s", arg.c_str(), kUsage);
        return kExitUsage;
      }
    } else if (arg == "--group" || arg.rfind("--group=", 0) == 0) {
      std::string name;
      if (arg == "--group") {
        if (i + 1 >= args.size()) {
          std::fprintf(stderr, "samp-studio: --group needs a name\n%s", kUsage);
          return kExitUsage;
        }
        name = args[++i];
      } else {
        name = arg.substr(8);
      }
      if (name.empty()) {
        std::fprintf(stderr, "samp-studio: --group needs a name\n%s", kUsage);
        return kExitUsage;
      }
      groups.push_back(Group{name, {}});
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "samp-studio: unknown option %s\n%s", arg.c_str(), kUsage);
      return kExitUsage;
    } else {
      groups.back().paths.push_back(arg);
    }
  }
  size_t clip_count = 0;
  for (const Group& g : groups) clip_count += g.paths.size();
  if (clip_count == 0) {
    std::fprintf(stderr, "samp-studio: no clips given\n%s", kUsage);
    return kExitUsage;
  }
  for (size_t g = 1; g < groups.size(); ++g) {
    if (groups[g].paths.empty()) {
      std::fprintf(stderr, "samp-studio: group %s has no clips\n%s", groups[g].name.c_str(),
                   kUsage);
      return kExitUsage;
    }
  }

  // Rooms: the catalog is opened once, each room file built once.
  std::unique_ptr<samp::furniture::Catalog> catalog;
  std::map<std::string, std::unique_ptr<const samp::scene::Scene>> scenes;
  if (!room.empty()) {
    absl::StatusOr<std::unique_ptr<samp::furniture::Catalog>> opened =
        samp::furniture::Catalog::Open(library_path);
    if (!opened.ok()) {
      std::fprintf(stderr, "samp-studio: --library: %s\n",
                   std::string(opened.status().message()).c_str());
      return kExitUnreadable;
    }
    catalog = *std::move(opened);
  }
  auto scene_for = [&](const std::string& clip_path) -> absl::StatusOr<const samp::scene::Scene*> {
    const std::string path = room == "auto" ? AutoRoomPath(clip_path) : room;
    if (path.empty()) {
      return absl::InvalidArgumentError(
          "--room=auto: the clip's name is not <room>-c<N>.sampclip, as generate writes");
    }
    auto found = scenes.find(path);
    if (found == scenes.end()) {
      absl::StatusOr<std::unique_ptr<const samp::scene::Scene>> loaded =
          samp::studio::LoadRoomScene(path, *catalog);
      if (!loaded.ok()) return loaded.status();
      found = scenes.emplace(path, *std::move(loaded)).first;
    }
    return found->second.get();
  };

  std::vector<std::vector<samp::clip::Clip>> clips(groups.size());
  std::vector<ClipReport> reports;
  std::vector<samp::studio::ClipPenetration> penetrations;
  std::vector<samp::studio::ContactConsistency> contacts;
  bool all_pass = true;
  for (size_t g = 0; g < groups.size(); ++g) {
    for (const std::string& path : groups[g].paths) {
      absl::StatusOr<samp::clip::Clip> clip = samp::clip::ReadClipFile(path);
      if (!clip.ok()) {
        std::fprintf(stderr, "samp-studio: %s: %s\n", path.c_str(),
                     std::string(clip.status().message()).c_str());
        return kExitUnreadable;
      }
      absl::StatusOr<ClipReport> report = samp::studio::CheckClip(*clip, options);
      if (!report.ok()) {
        std::fprintf(stderr, "samp-studio: %s: %s\n", path.c_str(),
                     std::string(report.status().message()).c_str());
        return kExitUnreadable;
      }
      // The objects the clip interacts with, in order.
      std::string targets;
      for (const samp::clip::Frame& frame : clip->frames) {
        if (!frame.target.has_value()) continue;
        const std::string& id = frame.target->id;
        if (targets.size() < id.size() ||
            targets.compare(targets.size() - id.size(), id.size(), id) != 0) {
          absl::StrAppend(&targets, targets.empty() ? "" : ", ", id);
        }
      }
      std::printf("clip %s (%lld frames at %g fps%s%s)\n", path.c_str(),
                  static_cast<long long>(report->frames), clip->frame_rate,
                  targets.empty() ? "" : "; on ", targets.c_str());
      samp::studio::PrintClipReport(stdout, *report, options);
      all_pass = all_pass && report->Passes();
      reports.push_back(*report);
      if (!room.empty()) {
        absl::StatusOr<const samp::scene::Scene*> scene = scene_for(path);
        if (!scene.ok()) {
          std::fprintf(stderr, "samp-studio: %s: room: %s\n", path.c_str(),
                       std::string(scene.status().message()).c_str());
          return kExitUnreadable;
        }
        absl::StatusOr<samp::studio::ClipPenetration> penetration =
            samp::studio::MeasurePenetration(*clip, **scene);
        if (!penetration.ok()) {
          std::fprintf(stderr, "samp-studio: %s: %s\n", path.c_str(),
                       std::string(penetration.status().message()).c_str());
          return kExitUnreadable;
        }
        const samp::studio::ContactConsistency consistency =
            samp::studio::MeasureContactConsistency(*clip, **scene, options.floor_height);
        samp::studio::PrintSceneReport(stdout, *penetration, consistency);
        all_pass = all_pass && penetration->Passes() && consistency.Passes();
        penetrations.push_back(*penetration);
        contacts.push_back(consistency);
      }
      clips[g].push_back(*std::move(clip));
    }
  }
  const ClipReport overall = samp::studio::CombineReports(reports);
  std::printf("overall (%zu clips, %lld frames)\n", reports.size(),
              static_cast<long long>(overall.frames));
  samp::studio::PrintClipReport(stdout, overall, options);
  if (!room.empty()) {
    samp::studio::PrintSceneReport(stdout, samp::studio::PoolPenetration(penetrations),
                                   samp::studio::PoolContacts(contacts));
  }

  for (size_t g = 0; g < groups.size(); ++g) {
    if (clips[g].size() < 2) continue;
    std::vector<const samp::clip::Clip*> members;
    for (const samp::clip::Clip& c : clips[g]) members.push_back(&c);
    const std::string label = groups[g].name.empty() ? "all ungrouped clips" : groups[g].name;
    absl::StatusOr<samp::studio::Diversity> diversity =
        samp::studio::MeasureDiversity(members, options);
    if (!diversity.ok()) {
      std::fprintf(stderr, "samp-studio: group %s: %s\n", label.c_str(),
                   std::string(diversity.status().message()).c_str());
      return kExitUnreadable;
    }
    std::printf("diversity APD %s (%lld clips, %lld common frames, per-frame mean)   %.3f",
                label.c_str(), static_cast<long long>(diversity->clips),
                static_cast<long long>(diversity->common_frames), diversity->apd);
    for (const PaperApd& paper : kPaperApd) {
      if (paper.action == groups[g].name) {
        std::printf("   paper: captured %.2f, SAMP %.2f", paper.captured, paper.samp);
      }
    }
    std::printf("\n");
  }
  std::printf("result: %s\n", Verdict(all_pass));
  return all_pass ? kExitPass : kExitTargetFailed;
}

// ---------------------------------------------------------------------------
// record

// One call writes at most this many clips, so that a mistyped range cannot
// fill a disk.
constexpr uint64_t kMaxClipsPerCall = 1000;
constexpr char kSeedPlaceholder[] = "{seed}";

struct RecordFlags {
  samp::studio::Scenario scenario = samp::studio::Scenario::kWalk;
  uint64_t first_seed = 1;
  uint64_t last_seed = 1;
  bool seed_range = false;  // --seeds given
  uint64_t route_seed = 1;
  std::string out;
  std::string picture;  // "" = none
  std::string bvh;      // "" = none
};

// An InvalidArgument status means a usage error; its message names the flag.
absl::StatusOr<RecordFlags> ParseRecordFlags(const std::vector<std::string>& args) {
  RecordFlags flags;
  bool have_scenario = false, have_seed = false;
  for (const std::string& arg : args) {
    if (std::optional<std::string> v = FlagValue(arg, "scenario")) {
      absl::StatusOr<samp::studio::Scenario> scenario = samp::studio::ParseScenario(*v);
      if (!scenario.ok()) {
        return absl::InvalidArgumentError(absl::StrCat("--", scenario.status().message()));
      }
      flags.scenario = *scenario;
      have_scenario = true;
    } else if (std::optional<std::string> v = FlagValue(arg, "seed")) {
      if (!absl::SimpleAtoi(*v, &flags.first_seed)) {
        return absl::InvalidArgumentError(absl::StrCat("--seed: not a non-negative integer: ", *v));
      }
      flags.last_seed = flags.first_seed;
      have_seed = true;
    } else if (std::optional<std::string> v = FlagValue(arg, "seeds")) {
      const size_t dash = v->find('-');
      if (dash == std::string::npos || !absl::SimpleAtoi(v->substr(0, dash), &flags.first_seed) ||
          !absl::SimpleAtoi(v->substr(dash + 1), &flags.last_seed)) {
        return absl::InvalidArgumentError(absl::StrCat("--seeds: must be A-B, got ", *v));
      }
      if (flags.first_seed > flags.last_seed) {
        return absl::InvalidArgumentError(
            absl::StrCat("--seeds: ", flags.first_seed, " is after ", flags.last_seed));
      }
      if (flags.last_seed - flags.first_seed >= kMaxClipsPerCall) {
        return absl::InvalidArgumentError(
            absl::StrCat("--seeds: at most ", kMaxClipsPerCall, " clips per call, got ", *v));
      }
      flags.seed_range = true;
    } else if (std::optional<std::string> v = FlagValue(arg, "route_seed")) {
      if (!absl::SimpleAtoi(*v, &flags.route_seed)) {
        return absl::InvalidArgumentError(
            absl::StrCat("--route_seed: not a non-negative integer: ", *v));
      }
    } else if (std::optional<std::string> v = FlagValue(arg, "out")) {
      flags.out = *v;
    } else if (std::optional<std::string> v = FlagValue(arg, "picture")) {
      flags.picture = *v;
    } else if (std::optional<std::string> v = FlagValue(arg, "bvh")) {
      flags.bvh = *v;
    } else if (arg.rfind("--", 0) == 0) {
      return absl::InvalidArgumentError(absl::StrCat("unknown option ", arg));
    } else {
      return absl::InvalidArgumentError(absl::StrCat("unexpected argument ", arg));
    }
  }
  if (!have_scenario) return absl::InvalidArgumentError("--scenario: required");
  if (have_seed && flags.seed_range) {
    return absl::InvalidArgumentError("--seed and --seeds: give one of them");
  }
  if (flags.out.empty()) return absl::InvalidArgumentError("--out: required");
  if (!flags.picture.empty() && !absl::EndsWithIgnoreCase(flags.picture, ".svg")) {
    // core/clip_picture draws SVG only; a PNG would need a rasteriser.
    return absl::InvalidArgumentError(
        absl::StrCat("--picture: must be an .svg path (pictures are SVG), got ", flags.picture));
  }
  if (flags.seed_range) {
    for (const auto& [name, path] : {std::pair<const char*, const std::string*>{"out", &flags.out},
                                     {"picture", &flags.picture},
                                     {"bvh", &flags.bvh}}) {
      if (!path->empty() && !absl::StrContains(*path, kSeedPlaceholder)) {
        return absl::InvalidArgumentError(
            absl::StrCat("--", name, ": must contain {seed} with --seeds, got ", *path));
      }
    }
  }
  return flags;
}

std::string ForSeed(const std::string& path, uint64_t seed) {
  return absl::StrReplaceAll(path, {{kSeedPlaceholder, absl::StrCat(seed)}});
}

absl::Status WriteTextFile(const std::string& path, const std::string& contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << contents;
  out.close();
  if (!out) return absl::InternalError(absl::StrCat(path, ": cannot write"));
  return absl::OkStatus();
}

struct ClipSummary {
  size_t frames = 0;
  double seconds = 0.0;     // frames / frame rate
  double distance_m = 0.0;  // horizontal path length of the root
  double mean_speed = 0.0;  // distance over the time from first to last frame
};

ClipSummary Summarize(const samp::clip::Clip& clip) {
  ClipSummary summary;
  summary.frames = clip.frames.size();
  summary.seconds = summary.frames / static_cast<double>(clip.frame_rate);
  for (size_t t = 1; t < clip.frames.size(); ++t) {
    const samp::geometry::Vec3 step =
        clip.frames[t].root.translation() - clip.frames[t - 1].root.translation();
    summary.distance_m += std::hypot(step.x(), step.z());
  }
  if (summary.frames > 1) {
    summary.mean_speed =
        summary.distance_m / ((summary.frames - 1) / static_cast<double>(clip.frame_rate));
  }
  return summary;
}

// Records, and writes the files of, one clip.
absl::Status RecordOne(const samp::studio::LocomotionScript& script, const RecordFlags& flags,
                       uint64_t seed) {
  const std::string sequence_id =
      absl::StrCat(std::string(samp::studio::ScenarioName(flags.scenario)), "-route-",
                   flags.route_seed, "-seed-", seed);
  absl::StatusOr<samp::clip::Clip> clip =
      samp::studio::Locomote(script, samp::studio::DrawStyle(seed));
  if (!clip.ok()) {
    return absl::Status(clip.status().code(),
                        absl::StrCat(sequence_id, ": locomotion: ", clip.status().message()));
  }
  clip->sequence_id = sequence_id;
  const std::string out = ForSeed(flags.out, seed);
  if (absl::Status written = samp::clip::WriteClipFile(*clip, out); !written.ok()) {
    return absl::Status(written.code(), absl::StrCat(out, ": ", written.message()));
  }
  if (!flags.picture.empty()) {
    std::vector<samp::skeleton::GlobalPose> frames;
    frames.reserve(clip->frames.size());
    for (const samp::clip::Frame& frame : clip->frames) frames.push_back(frame.joints);
    samp::clip_picture::PictureOptions options;
    options.title = sequence_id;
    absl::StatusOr<std::string> svg =
        samp::clip_picture::ClipPictureSvg(frames, clip->frame_rate, options);
    if (!svg.ok())
      return absl::Status(svg.status().code(), absl::StrCat("picture: ", svg.status().message()));
    if (absl::Status w = WriteTextFile(ForSeed(flags.picture, seed), *svg); !w.ok()) return w;
  }
  if (!flags.bvh.empty()) {
    absl::StatusOr<samp::bvh::Bvh> bvh = samp::bvh::ExportClipBvh(*clip);
    if (!bvh.ok())
      return absl::Status(bvh.status().code(), absl::StrCat("bvh: ", bvh.status().message()));
    absl::StatusOr<std::string> text = samp::bvh::WriteBvh(*bvh);
    if (!text.ok())
      return absl::Status(text.status().code(), absl::StrCat("bvh: ", text.status().message()));
    if (absl::Status w = WriteTextFile(ForSeed(flags.bvh, seed), *text); !w.ok()) return w;
  }
  const ClipSummary summary = Summarize(*clip);
  std::printf("%s: %zu frames, %.2f s, root travelled %.2f m, mean speed %.2f m/s -> %s\n",
              sequence_id.c_str(), summary.frames, summary.seconds, summary.distance_m,
              summary.mean_speed, out.c_str());
  return absl::OkStatus();
}

int RunRecord(const std::vector<std::string>& args) {
  absl::StatusOr<RecordFlags> flags = ParseRecordFlags(args);
  if (!flags.ok()) {
    std::fprintf(stderr, "samp-studio record: %s\n%s",
                 std::string(flags.status().message()).c_str(), kUsage);
    return kExitUsage;
  }
  // The route does not depend on the style seed: plan it (and, for kRoom,
  // build the room) once for all clips of the call.
  absl::StatusOr<samp::studio::LocomotionScript> script =
      samp::studio::BuildScenario(flags->scenario, flags->route_seed);
  if (!script.ok()) {
    std::fprintf(stderr, "samp-studio record: scenario %s, route seed %llu: %s\n",
                 std::string(samp::studio::ScenarioName(flags->scenario)).c_str(),
                 static_cast<unsigned long long>(flags->route_seed),
                 script.status().ToString().c_str());
    return kExitFailure;
  }
  const uint64_t count = flags->last_seed - flags->first_seed + 1;
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t seed = flags->first_seed + i;
    if (flags->seed_range) {
      std::fprintf(stderr, "samp-studio record: [%llu/%llu] seed %llu -> %s\n",
                   static_cast<unsigned long long>(i + 1), static_cast<unsigned long long>(count),
                   static_cast<unsigned long long>(seed), ForSeed(flags->out, seed).c_str());
    }
    if (absl::Status recorded = RecordOne(*script, *flags, seed); !recorded.ok()) {
      std::fprintf(stderr, "samp-studio record: %s\n", recorded.ToString().c_str());
      return kExitFailure;
    }
  }
  return kExitPass;
}

// ---------------------------------------------------------------------------
// furniture

std::string GoalCounts(const samp::furniture::FurnitureItem& item) {
  int sit = 0, lie = 0, any = 0;
  for (const samp::furniture::InteractionGoal& goal : item.goals) {
    if (goal.action == samp::furniture::GoalAction::kSit) ++sit;
    if (goal.action == samp::furniture::GoalAction::kLie) ++lie;
    if (goal.any_direction) ++any;
  }
  std::string counts = absl::StrCat(sit, " sit, ", lie, " lie");
  if (any > 0) absl::StrAppend(&counts, " (", any, " any direction)");
  return counts;
}

// `samp-studio sheet`: frames of generated clips on their furniture.
int RunSheet(const std::vector<std::string>& args) {
  std::string png, library_path(samp::furniture::kDefaultCc0Library);
  int frames_per_clip = 6;
  bool side = false;
  std::vector<std::string> clips;
  for (const std::string& arg : args) {
    if (arg == "--side") {
      side = true;
    } else if (std::optional<std::string> v = FlagValue(arg, "png")) {
      png = *v;
    } else if (std::optional<std::string> v = FlagValue(arg, "library")) {
      library_path = *v;
    } else if (std::optional<std::string> v = FlagValue(arg, "frames")) {
      if (!absl::SimpleAtoi(*v, &frames_per_clip) || frames_per_clip < 1 || frames_per_clip > 12) {
        std::fprintf(stderr, "samp-studio sheet: --frames: must be in [1, 12], got %s\n%s",
                     v->c_str(), kUsage);
        return kExitUsage;
      }
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "samp-studio sheet: unknown option %s\n%s", arg.c_str(), kUsage);
      return kExitUsage;
    } else {
      clips.push_back(arg);
    }
  }
  if (png.empty() || clips.empty()) {
    std::fprintf(stderr, "samp-studio sheet: needs --png=PATH and clips\n%s", kUsage);
    return kExitUsage;
  }
  absl::StatusOr<std::unique_ptr<samp::furniture::Catalog>> catalog =
      samp::furniture::Catalog::Open(library_path);
  if (!catalog.ok()) {
    std::fprintf(stderr, "samp-studio sheet: --library: %s\n",
                 std::string(catalog.status().message()).c_str());
    return kExitUnreadable;
  }
  std::vector<samp::studio::SheetFrame> frames;
  for (const std::string& path : clips) {
    absl::StatusOr<samp::clip::Clip> clip = samp::clip::ReadClipFile(path);
    const std::string room_path = AutoRoomPath(path);
    absl::StatusOr<std::vector<samp::scene::ObjectInput>> inputs =
        room_path.empty()
            ? absl::InvalidArgumentError("the clip's name is not <room>-c<N>.sampclip")
            : samp::studio::ReadRoomFile(room_path, **catalog);
    if (!clip.ok() || !inputs.ok() || clip->frames.empty()) {
      std::fprintf(stderr, "samp-studio sheet: %s: %s\n", path.c_str(),
                   !clip.ok()     ? clip.status().ToString().c_str()
                   : !inputs.ok() ? inputs.status().ToString().c_str()
                                  : "no frames");
      return kExitUnreadable;
    }
    // Frames evenly over the interaction: from a second before it to a
    // second after (the whole clip when it has none).
    std::optional<size_t> begins;
    size_t first = 0, last = clip->frames.size() - 1;
    for (size_t t = 0; t < clip->frames.size(); ++t) {
      const auto& a = clip->frames[t].actions;
      if (std::max(a[static_cast<int>(samp::clip::Action::kSit)],
                   a[static_cast<int>(samp::clip::Action::kLieDown)]) > 0.1f) {
        if (!begins.has_value()) begins = t;
        last = t;
      }
    }
    if (begins.has_value()) first = *begins;
    const size_t margin = static_cast<size_t>(clip->frame_rate);
    first = first > margin ? first - margin : 0;
    last = std::min(clip->frames.size() - 1, last + margin);
    const std::string name = std::filesystem::path(path).stem().string();
    for (int k = 0; k < frames_per_clip; ++k) {
      const size_t t = first + (last - first) * static_cast<size_t>(k) /
                                   static_cast<size_t>(std::max(1, frames_per_clip - 1));
      samp::studio::SheetFrame frame = samp::studio::MakeSheetFrame(
          *clip, t, *inputs,
          absl::StrCat(k == 0 ? name.substr(name.size() > 30 ? name.size() - 30 : 0) + " " : "",
                       "f", t));
      if (side) {
        // From the body's right, level: the seat's profile.
        frame.yaw_from_front_deg = 90;
        frame.pitch_deg = 5;
      }
      frames.push_back(std::move(frame));
    }
  }
  if (absl::Status s = samp::studio::WriteContactSheet(frames, "samp-studio sheet", png); !s.ok()) {
    std::fprintf(stderr, "samp-studio sheet: %s\n", s.ToString().c_str());
    return kExitUnreadable;
  }
  std::printf("wrote %s (%zu frames)\n", png.c_str(), frames.size());
  return kExitPass;
}

int RunFurniture(const std::vector<std::string>& args) {
  std::string path(samp::furniture::kDefaultCc0Library);
  for (const std::string& arg : args) {
    if (std::optional<std::string> v = FlagValue(arg, "library")) {
      path = *v;
    } else {
      std::fprintf(stderr, "samp-studio furniture: unexpected argument %s\n%s", arg.c_str(),
                   kUsage);
      return kExitUsage;
    }
  }
  absl::StatusOr<std::unique_ptr<samp::furniture::Catalog>> catalog =
      samp::furniture::Catalog::Open(path);
  if (!catalog.ok()) {
    std::fprintf(stderr, "samp-studio furniture: %s: %s\n", path.c_str(),
                 catalog.status().ToString().c_str());
    return kExitUnreadable;
  }
  absl::StatusOr<samp::furniture::FurnitureLibrary> library =
      samp::furniture::BuildFurnitureLibrary(**catalog);
  if (!library.ok()) {
    std::fprintf(stderr, "samp-studio furniture: %s: %s\n", path.c_str(),
                 library.status().ToString().c_str());
    return kExitUnreadable;
  }
  std::printf("library %s: %zu entries, %zu items, %zu excluded\n", path.c_str(),
              (*catalog)->entries().size(), library->items.size(), library->excluded.size());
  // One row per item: id, category, size, goals, held out, goal failure.
  constexpr char kRow[] = "%-22s %-16s %-20s %-30s %-8s %s\n";
  std::printf(kRow, "id", "category", "size w x d x h (m)", "goals", "held out", "goal failure");
  struct Tally {
    int items = 0, with_goals = 0, held_out = 0, sit = 0, lie = 0, failed = 0;
  };
  // Keyed by the category CategoriseEntry gave, so that failures count
  // where they belong.
  std::map<samp::scene::ObjectCategory, Tally> tallies;
  for (const samp::furniture::FurnitureItem& item : library->items) {
    const samp::geometry::Vec3 size = item.bounds.Size();
    std::string category(samp::scene::CategoryName(item.catalog_category));
    if (item.category != item.catalog_category) {
      absl::StrAppend(&category, "->", std::string(samp::scene::CategoryName(item.category)));
    }
    const bool seat = samp::scene::IsInteractable(item.catalog_category);
    std::printf(kRow, item.short_id.c_str(), category.c_str(),
                absl::StrFormat("%.2f x %.2f x %.2f", size.x(), size.z(), size.y()).c_str(),
                seat ? GoalCounts(item).c_str() : "-", item.held_out ? "yes" : "-",
                item.goal_failure.c_str());
    Tally& tally = tallies[item.catalog_category];
    ++tally.items;
    tally.with_goals += !item.goals.empty();
    tally.held_out += item.held_out;
    tally.failed += !item.goal_failure.empty();
    for (const samp::furniture::InteractionGoal& goal : item.goals) {
      (goal.action == samp::furniture::GoalAction::kSit ? tally.sit : tally.lie) += 1;
    }
  }
  std::printf("excluded (%zu):\n", library->excluded.size());
  for (const std::string& why : library->excluded) std::printf("  %s\n", why.c_str());
  std::printf("summary by category:\n");
  std::printf("  %-14s %6s %11s %9s %10s %10s %7s\n", "category", "items", "with goals", "held out",
              "sit goals", "lie goals", "failed");
  Tally total;
  for (const auto& [category, tally] : tallies) {
    std::printf("  %-14s %6d %11d %9d %10d %10d %7d\n",
                std::string(samp::scene::CategoryName(category)).c_str(), tally.items,
                tally.with_goals, tally.held_out, tally.sit, tally.lie, tally.failed);
    total.items += tally.items;
    total.with_goals += tally.with_goals;
    total.held_out += tally.held_out;
    total.sit += tally.sit;
    total.lie += tally.lie;
    total.failed += tally.failed;
  }
  std::printf("  %-14s %6d %11d %9d %10d %10d %7d\n", "total", total.items, total.with_goals,
              total.held_out, total.sit, total.lie, total.failed);
  std::printf("goals could not be found for (kept as obstacles):\n");
  for (const samp::furniture::FurnitureItem& item : library->items) {
    if (item.goal_failure.empty()) continue;
    std::printf("  %s (%s): %s\n", item.short_id.c_str(),
                std::string(samp::scene::CategoryName(item.catalog_category)).c_str(),
                item.goal_failure.c_str());
  }
  return kExitPass;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    std::fputs(samp::studio::kGenerateUsage, stderr);
    std::fputs(samp::studio::realism::kRealismUsage, stderr);
    std::fputs(samp::studio::parametric::kParametricUsage, stderr);
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "check") return RunCheck(std::vector<std::string>(argv + 2, argv + argc));
  if (command == "record") return RunRecord(std::vector<std::string>(argv + 2, argv + argc));
  if (command == "generate") {
    return samp::studio::RunGenerate(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (command == "sheet") return RunSheet(std::vector<std::string>(argv + 2, argv + argc));
  if (command == "parametric") {
    return samp::studio::parametric::RunParametric(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (command == "furniture") {
    return RunFurniture(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (command == "realism") {
    return samp::studio::realism::RunRealism(std::vector<std::string>(argv + 2, argv + argc));
  }
  if (command == "--help" || command == "help") {
    std::fputs(kUsage, stdout);
    std::fputs(samp::studio::kGenerateUsage, stdout);
    std::fputs(samp::studio::realism::kRealismUsage, stdout);
    return kExitPass;
  }
  std::fprintf(stderr, "samp-studio: unknown command %s\n%s", command.c_str(), kUsage);
  return kExitUsage;
}
