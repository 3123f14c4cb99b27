// `samp-studio realism` (issue 17): how close a clip's motion is to real
// people's, statistic by statistic, against the real ranges measured on CMU
// motion capture (docs/quality.md, "Realism: the real figures").
//
//   MeasureFile(track, activity) -> FileMeasure   (one file's figures)
//   Summarise(files)             -> per statistic, mean and range over files
//   PrintReport(...)                              (figures next to the real ranges)
//
// Thread safety: pure functions over const inputs.
#ifndef SAMP_STUDIO_REALISM_REALISM_H_
#define SAMP_STUDIO_REALISM_REALISM_H_

#include <array>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "absl/status/statusor.h"
#include "studio/realism/gait.h"
#include "studio/realism/keypoints.h"
#include "studio/realism/transitions.h"

namespace samp::studio::realism {

// What a file is taken to show. kAuto measures every walking and running
// stride (gait.h tells them apart by the stance share) and every sit-down
// and stand-up (transitions.h); the others measure only theirs, and kWalk or
// kRun take every stride as that gait.
enum class Activity { kAuto, kWalk, kRun, kSit, kStand };
// "auto", "walk", "run", "sit", "stand". Errors: InvalidArgument.
absl::StatusOr<Activity> ParseActivity(std::string_view name);

enum class Stat : int {
  // Walking (per stride, averaged over the file's walking strides).
  kFroude = 0,
  kCadence,
  kStepLength,
  kKneeHeelStrike,
  kKneeLoading,
  kKneeMidStance,
  kKneeSwing,
  kHipExtension,
  kHipFlexion,
  kPitchHeelStrike,
  kPitchToeOff,
  kToeClearance,
  kBob,
  kSway,
  kHeadLateral,
  kWristSwing,
  kBallSpeed,
  // Running (over the running strides).
  kRunFroude,
  kRunCadence,
  kRunKneeMidStance,
  kRunKneeHeelStrike,
  kRunHipExtension,
  kRunFlightShare,
  kRunBob,
  // Sitting down and standing up (transitions.h).
  kSitTrunkLean,
  kSitHeightChange,
  kStandTrunkLean,
  kStandForwardTravel,
  kStandHeightChange,
  kTransitionMaxSpeed,
  // Every file.
  kMaxJointSpeed,
  kJerk,
};
inline constexpr int kStatCount = static_cast<int>(Stat::kJerk) + 1;

// A statistic's real figure and the range a figure must lie in to pass.
// NaN: none known (mean) or no bound on that side (lo, hi).
struct StatInfo {
  const char* key;    // short name for tests and scripts, e.g. "knee_mid_stance"
  const char* label;  // what it is, as the report prints it
  const char* unit;   // "deg", "/ L", "m/s", ...
  double scale;       // printed value = value * scale (metres -> cm)
  int decimals;
  double real_mean;
  double lo, hi;
  const char* source;  // where the real figures come from (a key into docs/quality.md)
};
const StatInfo& Info(Stat stat);

using StatValues = std::array<double, kStatCount>;  // NaN where not measured

struct FileMeasure {
  std::string path;
  std::string layout;
  double frame_rate = 0;
  double metres_per_unit = 1;
  int frames = 0;
  int dropped_frames = 0;
  double leg_length = 0;  // metres
  int walk_strides = 0;
  int run_strides = 0;
  int sit_downs = 0;
  int stand_ups = 0;
  StatValues values;
  std::string max_speed_keypoint;  // the fastest keypoint
  double max_speed_time = 0;       // [Units: s] when, from the first kept frame
  double jerk_rate = 0;            // [Units: Hz] the rate jerk was measured at
  // Cycle curves of every walking and every running stride, for the plot.
  std::vector<CycleCurves> walk_cycles;
  std::vector<CycleCurves> run_cycles;
};

struct MeasureOptions {
  Activity activity = Activity::kAuto;
  GaitOptions gait;
  TransitionOptions transitions;
};

// Every statistic of `track`. Max joint speed: the largest |p(t+1) - p(t)| x
// rate over the keypoints. Jerk: the mean over keypoints and frames of the
// third difference's norm x rate^3, at 30 Hz where the file's rate is a
// whole multiple of it (every k-th frame), else at its own rate, so that real
// 60 fps capture and 30 fps clips compare.
FileMeasure MeasureFile(const KeypointTrack& track, const std::string& path,
                        const MeasureOptions& options = {});

// The per-stride figures, one row per stride (for --strides).
struct StrideRow {
  Stride stride;
  StrideStats stats;
};
std::vector<StrideRow> StrideRows(const KeypointTrack& track, const MeasureOptions& options = {});

// Over files: the mean of the per-file figures and their range (NaN where no
// file has the statistic), and how many files lie outside the real range.
struct StatSummary {
  int files = 0;
  double mean = 0, min = 0, max = 0;
  int outside = 0;
};
std::array<StatSummary, kStatCount> Summarise(const std::vector<FileMeasure>& files);

// Whether `value` lies outside the statistic's range (false for NaN values
// and statistics without a range).
bool Outside(Stat stat, double value);

// The report: each file's figures, then (for more than one file) the
// summary, each next to the real figure and range, outside ones marked
// "OUTSIDE". With `references` (real clips measured by the same code) their
// summary is printed beside as "ref", and jerk also as a ratio to theirs.
void PrintReport(std::FILE* out, const std::vector<FileMeasure>& files,
                 const std::vector<FileMeasure>& references);

// Number of figures outside their range over `files` (per file).
int CountOutside(const std::vector<FileMeasure>& files);

}  // namespace samp::studio::realism

#endif  // SAMP_STUDIO_REALISM_REALISM_H_
