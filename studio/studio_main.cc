// samp-studio: the motion-capture studio's command line. For now one
// subcommand:
//
//   samp-studio check [--floor=Y] CLIP... [--group NAME CLIP...]...
//
// reads clip files (docs/clip-format.md) and prints, per clip and over all
// of them, each quality figure of studio/checks.h with its target and PASS or
// FAIL, then the diversity (APD) of each group: the clips after `--group
// NAME` up to the next --group, or, with no --group, all clips given (they
// are taken to be runs of one command with different seeds). A group named
// after an action (walk, run, sit, lie_down) also prints the paper's figures.
//
// Exit status: 0 when every target passes, 3 when one fails, 2 on a usage
// error, 1 when a file cannot be read.
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "absl/strings/numbers.h"
#include "core/clip/clip.h"
#include "studio/checks.h"

namespace {

using samp::studio::ClipReport;

constexpr int kExitPass = 0;
constexpr int kExitUnreadable = 1;
constexpr int kExitUsage = 2;
constexpr int kExitTargetFailed = 3;

constexpr char kUsage[] =
    "usage: samp-studio check [--floor=Y] CLIP... [--group NAME CLIP...]...\n"
    "  prints foot skating, bone length error, feet below the floor, joint-limit\n"
    "  violations and pelvis jerk per clip and overall, and the diversity (APD)\n"
    "  of each group of clips (all clips when no --group is given).\n"
    "  exit: 0 all targets pass, 3 a target fails, 2 usage error, 1 unreadable file\n";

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

const char* Verdict(bool pass) { return pass ? "PASS" : "FAIL"; }

void PrintReport(const ClipReport& r, const samp::studio::CheckOptions& options) {
  std::printf("  foot skating         %7.3f %% of %lld frames   target < %.0f %%   %s\n",
              100.0 * r.skating.Share(), static_cast<long long>(r.skating.frames_with_velocity),
              100.0 * samp::studio::kMaxSkatingShare, Verdict(r.skating.Passes()));
  std::printf("  bone length error    %7.3f mm max   target < %.0f mm   %s\n",
              1e3 * r.bones.max_error_m, 1e3 * samp::studio::kMaxBoneLengthError,
              Verdict(r.bones.Passes()));
  std::printf(
      "  feet below floor     %7lld frames beyond %.1f cm, deepest %.2f cm   target none   %s\n",
      static_cast<long long>(r.below_floor.frames_beyond_tolerance),
      100.0 * options.below_floor_tolerance, 100.0 * r.below_floor.deepest_m,
      Verdict(r.below_floor.Passes()));
  std::printf("  joint limits         %7lld frame-joints beyond %.1f deg, worst %.2f deg",
              static_cast<long long>(r.limits.violations), options.limit_tolerance_deg,
              r.limits.worst_deg);
  if (r.limits.worst_deg > 0.0) {
    std::printf(" (%s)", std::string(samp::skeleton::JointName(r.limits.worst_joint)).c_str());
  }
  std::printf("   target none   %s\n", Verdict(r.limits.Passes()));
  if (r.jerk.samples == 0) {
    std::printf("  pelvis jerk          n/a (fewer than 4 frames)   no target\n");
  } else {
    std::printf("  pelvis jerk          mean %.3f, max %.3f m/s^3   no target\n", r.jerk.mean,
                r.jerk.max);
  }
}

int RunCheck(const std::vector<std::string>& args) {
  samp::studio::CheckOptions options;
  std::vector<Group> groups(1);
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg.rfind("--floor=", 0) == 0) {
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

  std::vector<std::vector<samp::clip::Clip>> clips(groups.size());
  std::vector<ClipReport> reports;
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
      std::printf("clip %s (%lld frames at %g fps)\n", path.c_str(),
                  static_cast<long long>(report->frames), clip->frame_rate);
      PrintReport(*report, options);
      all_pass = all_pass && report->Passes();
      reports.push_back(*report);
      clips[g].push_back(*std::move(clip));
    }
  }
  const ClipReport overall = samp::studio::CombineReports(reports);
  std::printf("overall (%zu clips, %lld frames)\n", reports.size(),
              static_cast<long long>(overall.frames));
  PrintReport(overall, options);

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

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return kExitUsage;
  }
  const std::string command = argv[1];
  if (command == "check") return RunCheck(std::vector<std::string>(argv + 2, argv + argc));
  if (command == "--help" || command == "help") {
    std::fputs(kUsage, stdout);
    return kExitPass;
  }
  std::fprintf(stderr, "samp-studio: unknown command %s\n%s", command.c_str(), kUsage);
  return kExitUsage;
}
