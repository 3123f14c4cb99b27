#include "studio/realism/realism_command.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string_view>
#include <system_error>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "studio/command_flags.h"
#include "studio/realism/plot.h"
#include "studio/realism/realism.h"

namespace samp::studio::realism {
namespace {

constexpr int kExitPass = 0;
constexpr int kExitUnreadable = 1;
constexpr int kExitUsage = 2;
constexpr int kExitOutside = 3;

// A reference path: a BVH or clip file, or a folder whose *.bvh and
// *.sampclip files are read in name order.
std::vector<std::string> ExpandReference(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return {path};
  std::vector<std::string> out;
  for (const auto& entry : std::filesystem::directory_iterator(path, ec)) {
    const std::string name = entry.path().string();
    if (absl::EndsWith(name, ".bvh") || absl::EndsWith(name, ".sampclip")) out.push_back(name);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void PrintStrides(const KeypointTrack& track, const std::string& path,
                  const MeasureOptions& options) {
  std::printf("%s: strides (frames after the T-pose; knee, hip, pitch in deg)\n", path.c_str());
  std::printf("  %-5s %5s %5s %5s %4s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s %6s\n", "side",
              "hs", "to", "next", "run", "froude", "cad", "step", "kneeHS", "load", "mid", "swing",
              "ext", "flex", "pHS", "pTO", "clr_cm");
  for (const StrideRow& row : StrideRows(track, options)) {
    const StrideStats& s = row.stats;
    std::printf(
        "  %-5s %5d %5d %5d %4s %6.2f %6.0f %6.2f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f %6.1f "
        "%6.1f\n",
        row.stride.side == Side::kLeft ? "left" : "right", row.stride.heel_strike,
        row.stride.toe_off, row.stride.next_heel_strike, row.stride.running ? "yes" : "no",
        s.froude, s.cadence, s.step_length, s.knee_heel_strike, s.knee_loading, s.knee_mid_stance,
        s.knee_swing, s.hip_extension, s.hip_flexion, s.pitch_heel_strike, s.pitch_toe_off,
        100 * s.toe_clearance);
  }
  for (const Transition& tr : FindTransitions(track, options.transitions)) {
    std::printf("  %s: frames %d to %d, trunk lean %.1f deg, pelvis forward %.2f L, up %.2f L\n",
                tr.kind == TransitionKind::kSitDown ? "sit-down" : "stand-up", tr.start, tr.end,
                tr.trunk_lean_deg, tr.forward_travel, tr.height_change);
  }
}

}  // namespace

const char kRealismUsage[] =
    "       samp-studio realism [--activity=auto|walk|run|sit|stand] [--plot=FILE.png]\n"
    "                           [--reference=PATH]... [--metres_per_unit=X] [--strides] FILE...\n"
    "  measures how close the motion of each FILE (BVH: iClone CC_Base, Second Life, CMU\n"
    "  cgspeed or our own export; or a .sampclip) is to real people's: gait statistics per\n"
    "  stride (walking and running told apart by the stance share unless --activity says),\n"
    "  sitting down and standing up, the fastest joint and the jerk, each next to the real\n"
    "  range (docs/quality.md), OUTSIDE where it is not in it. --reference: real clips (a\n"
    "  file, or a folder of .bvh) measured the same way, summarised beside and drawn in\n"
    "  the plot; --plot: knee, hip and foot pitch over the gait cycle; --strides: every\n"
    "  stride's figures; --metres_per_unit: the BVH unit (default: from the leg length).\n"
    "  exit: 0 all inside, 3 some figure outside, 2 usage error, 1 unreadable file or plot\n";

int RunRealism(const std::vector<std::string>& args) {
  MeasureOptions options;
  BvhReadOptions read;
  std::string plot;
  bool strides = false;
  std::vector<std::string> files, references;
  for (const std::string& arg : args) {
    if (std::optional<std::string> v = FlagValue(arg, "activity")) {
      absl::StatusOr<Activity> activity = ParseActivity(*v);
      if (!activity.ok()) {
        std::fprintf(stderr, "samp-studio realism: --%s\n%s",
                     std::string(activity.status().message()).c_str(), kRealismUsage);
        return kExitUsage;
      }
      options.activity = *activity;
    } else if (std::optional<std::string> v = FlagValue(arg, "plot")) {
      if (!absl::EndsWithIgnoreCase(*v, ".png")) {
        std::fprintf(stderr, "samp-studio realism: --plot: must be a .png path, got %s\n%s",
                     v->c_str(), kRealismUsage);
        return kExitUsage;
      }
      plot = *v;
    } else if (std::optional<std::string> v = FlagValue(arg, "reference")) {
      const std::vector<std::string> expanded = ExpandReference(*v);
      if (expanded.empty()) {
        std::fprintf(stderr, "samp-studio realism: --reference: no .bvh or .sampclip in %s\n",
                     v->c_str());
        return kExitUsage;
      }
      references.insert(references.end(), expanded.begin(), expanded.end());
    } else if (std::optional<std::string> v = FlagValue(arg, "metres_per_unit")) {
      if (!absl::SimpleAtod(*v, &read.metres_per_unit) || !(read.metres_per_unit > 0)) {
        std::fprintf(stderr, "samp-studio realism: --metres_per_unit: must be > 0, got %s\n%s",
                     v->c_str(), kRealismUsage);
        return kExitUsage;
      }
    } else if (arg == "--strides") {
      strides = true;
    } else if (arg.rfind("--", 0) == 0) {
      std::fprintf(stderr, "samp-studio realism: unknown option %s\n%s", arg.c_str(),
                   kRealismUsage);
      return kExitUsage;
    } else {
      files.push_back(arg);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr, "samp-studio realism: no files given\n%s", kRealismUsage);
    return kExitUsage;
  }
  auto measure = [&](const std::vector<std::string>& paths, const MeasureOptions& how,
                     const BvhReadOptions& units, bool print_strides,
                     std::vector<FileMeasure>* out) -> bool {
    for (const std::string& path : paths) {
      absl::StatusOr<KeypointTrack> track = ReadKeypoints(path, units);
      if (!track.ok()) {
        std::fprintf(stderr, "samp-studio realism: %s\n", track.status().ToString().c_str());
        return false;
      }
      if (print_strides) PrintStrides(*track, path, how);
      out->push_back(MeasureFile(*track, path, how));
    }
    return true;
  };
  std::vector<FileMeasure> measured, real;
  if (!measure(files, options, read, strides, &measured)) return kExitUnreadable;
  // References are real capture: measured with their own units and every
  // activity found in them.
  if (!measure(references, MeasureOptions{}, BvhReadOptions{}, false, &real)) {
    return kExitUnreadable;
  }
  PrintReport(stdout, measured, real);
  if (!plot.empty()) {
    std::vector<PlotGroup> groups;
    if (!real.empty()) groups.push_back(PlotGroup{"real (reference)", real});
    groups.push_back(PlotGroup{files.size() == 1 ? files[0] : "measured", measured});
    if (absl::Status written = WriteGaitPlot(groups, plot); !written.ok()) {
      std::fprintf(stderr, "samp-studio realism: --plot: %s\n", written.ToString().c_str());
      return kExitUnreadable;
    }
    std::printf("plot written to %s\n", plot.c_str());
  }
  return CountOutside(measured) > 0 ? kExitOutside : kExitPass;
}

}  // namespace samp::studio::realism
