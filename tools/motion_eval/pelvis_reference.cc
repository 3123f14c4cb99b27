#include "tools/motion_eval/pelvis_reference.h"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <system_error>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "core/clip/clip.h"
#include "studio/locomotion.h"
#include "studio/scenarios.h"
#include "studio/style.h"

namespace samp::motion_eval {
namespace {

// Soft action labels below this are absent (ClipsPelvisReference).
constexpr float kNoLabel = 1e-3f;

float LevelFloor(float /*x*/, float /*z*/) { return 0.0f; }

}  // namespace

absl::StatusOr<PelvisReference> StudioPelvisReference(const StudioReferenceOptions& options,
                                                      const MetricOptions& metric) {
  // Scenario s of the set and its clip count, in the order that numbers
  // the style seeds.
  const std::pair<studio::Scenario, int> set[] = {{studio::Scenario::kWalk, options.walk_clips},
                                                  {studio::Scenario::kRun, options.run_clips},
                                                  {studio::Scenario::kTurn, options.turn_clips}};
  const char* names[] = {"options.walk_clips", "options.run_clips", "options.turn_clips"};
  for (size_t s = 0; s < std::size(set); ++s) {
    if (set[s].second < 0 || set[s].second > 1000) {
      return absl::InvalidArgumentError(
          absl::StrCat(names[s], ": must be in [0, 1000], got ", set[s].second));
    }
  }
  if (options.walk_clips + options.run_clips + options.turn_clips == 0) {
    return absl::InvalidArgumentError("options: no clip in the set");
  }
  PelvisReference out;
  for (size_t s = 0; s < std::size(set); ++s) {
    for (int i = 0; i < set[s].second; ++i) {
      const uint64_t route_seed = options.first_seed + static_cast<uint64_t>(i);
      // Styles apart from routes (and from the other scenarios' styles), so
      // that no performer records two clips of the set.
      const uint64_t style_seed = route_seed + 1000 * (s + 1);
      absl::StatusOr<studio::LocomotionScript> script =
          studio::BuildScenario(set[s].first, route_seed);
      if (!script.ok()) return script.status();
      absl::StatusOr<clip::Clip> clip = studio::Locomote(*script, studio::DrawStyle(style_seed));
      if (!clip.ok()) return clip.status();
      if (absl::Status st = AddPelvisHeights(
              *clip, [](size_t) { return true; }, LevelFloor, metric, &out.heights);
          !st.ok()) {
        return st;
      }
      ++out.clips;
    }
  }
  out.source = absl::StrCat("studio locomotion, ", out.clips, " clips");
  return out;
}

absl::StatusOr<PelvisReference> ClipsPelvisReference(const std::string& folder,
                                                     const MetricOptions& metric) {
  std::error_code error;
  std::vector<std::string> paths;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.is_regular_file() && entry.path().extension() == ".sampclip") {
      paths.push_back(entry.path().string());
    }
  }
  if (error) return absl::NotFoundError(absl::StrCat(folder, ": ", error.message()));
  if (paths.empty()) return absl::NotFoundError(absl::StrCat(folder, ": no .sampclip file"));
  std::sort(paths.begin(), paths.end());
  PelvisReference out;
  for (const std::string& path : paths) {
    absl::StatusOr<clip::Clip> clip = clip::ReadClipFile(path);
    if (!clip.ok()) return clip.status();
    const std::vector<clip::Frame>& frames = clip->frames;
    auto upright = [&](size_t f) {
      const clip::ActionWeights& a = frames[f].actions;
      return a[static_cast<int>(clip::Action::kSit)] < kNoLabel &&
             a[static_cast<int>(clip::Action::kLieDown)] < kNoLabel;
    };
    if (absl::Status st = AddPelvisHeights(*clip, upright, LevelFloor, metric, &out.heights);
        !st.ok()) {
      return absl::Status(st.code(), absl::StrCat(path, ": ", st.message()));
    }
    ++out.clips;
  }
  out.source = absl::StrCat(folder, ", ", out.clips, " clips");
  return out;
}

}  // namespace samp::motion_eval
