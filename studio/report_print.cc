#include "studio/report_print.h"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"

namespace samp::studio {

const char* Verdict(bool pass) { return pass ? "PASS" : "FAIL"; }

void PrintClipReport(std::FILE* out, const ClipReport& r, const CheckOptions& options) {
  std::fprintf(out, "  foot skating         %7.3f %% of %lld frames   target < %.0f %%   %s\n",
               100.0 * r.skating.Share(), static_cast<long long>(r.skating.frames_with_velocity),
               100.0 * kMaxSkatingShare, Verdict(r.skating.Passes()));
  std::fprintf(out, "  bone length error    %7.3f mm max   target < %.0f mm   %s\n",
               1e3 * r.bones.max_error_m, 1e3 * kMaxBoneLengthError, Verdict(r.bones.Passes()));
  std::fprintf(
      out,
      "  feet below floor     %7lld frames beyond %.1f cm, deepest %.2f cm%s   target none   %s\n",
      static_cast<long long>(r.below_floor.frames_beyond_tolerance),
      100.0 * options.below_floor_tolerance, 100.0 * r.below_floor.deepest_m,
      r.below_floor.deepest_frame >= 0
          ? absl::StrCat(" (frame ", r.below_floor.deepest_frame, ")").c_str()
          : "",
      Verdict(r.below_floor.Passes()));
  std::fprintf(out, "  joint limits         %7lld frame-joints beyond %.1f deg, worst %.2f deg",
               static_cast<long long>(r.limits.violations), options.limit_tolerance_deg,
               r.limits.worst_deg);
  if (r.limits.worst_deg > 0.0) {
    std::fprintf(out, " (%s)", std::string(skeleton::JointName(r.limits.worst_joint)).c_str());
  }
  std::fprintf(out, "   target none   %s\n", Verdict(r.limits.Passes()));
  if (r.goals.interactions > 0) {
    std::fprintf(
        out,
        "  goal reached         %lld of %lld interactions (worst closest %.1f cm, %.1f deg)   "
        "target all within %.0f cm and %.0f deg   %s\n",
        static_cast<long long>(r.goals.reached), static_cast<long long>(r.goals.interactions),
        100.0 * r.goals.worst_distance_m, r.goals.worst_angle_deg, 100.0 * options.goal_distance_m,
        options.goal_angle_deg, Verdict(r.goals.Passes()));
  }
  if (r.jerk.samples == 0) {
    std::fprintf(out, "  pelvis jerk          n/a (fewer than 4 frames)   no target\n");
  } else {
    std::fprintf(out, "  pelvis jerk          mean %.3f, max %.3f m/s^3   no target\n", r.jerk.mean,
                 r.jerk.max);
  }
}

void PrintSceneReport(std::FILE* out, const ClipPenetration& p, const ContactConsistency& c) {
  std::fprintf(out,
               "  penetration          %7.3f %% of %zu frames (worst %.1f cm beyond tolerance, "
               "%s)   target < %.1f %%   %s\n",
               100.0 * p.PenetratingShare(), p.frames, 100.0 * (p.worst.depth - p.worst.tolerance),
               p.worst.capsule >= 0 ? CapsuleName(p.worst.capsule).c_str() : "none",
               100.0 * kMaxPenetratingShare, Verdict(p.Passes()));
  // The capsules that penetrate most often: where to look first.
  std::vector<std::pair<size_t, int>> by_capsule;
  for (int k = 0; k < kBodyCapsuleCount; ++k) {
    if (p.frames_per_capsule[k] > 0) by_capsule.emplace_back(p.frames_per_capsule[k], k);
  }
  std::sort(by_capsule.rbegin(), by_capsule.rend());
  if (!by_capsule.empty()) {
    std::fprintf(out, "    most often:");
    for (size_t k = 0; k < std::min<size_t>(5, by_capsule.size()); ++k) {
      std::fprintf(
          out, " %s %.2f %%", CapsuleName(by_capsule[k].second).c_str(),
          100.0 * static_cast<double>(by_capsule[k].first) / static_cast<double>(p.frames));
    }
    std::fprintf(out, "\n");
  }
  std::fprintf(out,
               "  contacts on geometry %7.3f %% of %zu contact labels (%zu frames off)   "
               "target >= %.0f %%   %s\n",
               100.0 * c.Share(), c.labels, c.frames, 100.0 * kMinContactConsistency,
               Verdict(c.Passes()));
}

}  // namespace samp::studio
