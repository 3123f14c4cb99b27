#include "studio/realism/realism.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"

namespace samp::studio::realism {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The real figures. Sources (docs/quality.md, "Realism: the real figures"):
// W: 12 CMU walking takes, 35 strides, 2 subjects: the mean and the range of
//    the per-take means;
// R: CMU take 09_01, a few running steps (2 strides): one figure;
// S: CMU take 13_01, sitting down on and standing up from a high stool;
// I: issue 17's bounds where the real figure is one take's (running,
//    sitting) or a limit (joint speed).
constexpr StatInfo kStats[kStatCount] = {
    {"froude", "speed / sqrt(g L)", "", 1, 2, 0.49, 0.35, 0.73, "W"},
    {"cadence", "cadence", "steps/min", 1, 0, 104, 76, 138, "W"},
    {"step_length", "step length", "/ L", 1, 2, 0.76, 0.60, 0.92, "W"},
    {"knee_heel_strike", "knee flexion at heel strike", "deg", 1, 1, 23, 19, 25, "W"},
    {"knee_loading", "knee flexion, loading peak", "deg", 1, 1, 40, 27, 50, "W"},
    {"knee_mid_stance", "knee flexion, mid-stance minimum", "deg", 1, 1, 4, 3, 6, "W"},
    {"knee_swing", "knee flexion, swing peak", "deg", 1, 1, 70, 63, 74, "W"},
    {"hip_extension", "hip extension, largest", "deg", 1, 1, 27, 18, 33, "W"},
    {"hip_flexion", "hip flexion, largest", "deg", 1, 1, 36, 29, 44, "W"},
    {"pitch_heel_strike", "foot pitch at heel strike (toe up +)", "deg", 1, 1, 33, 24, 38, "W"},
    {"pitch_toe_off", "foot pitch at toe off", "deg", 1, 1, -65, -77, -51, "W"},
    {"toe_clearance", "lowest toe clearance in mid-swing", "cm", 100, 1, 5.9, 3.1, 6.7, "W"},
    {"bob", "pelvis vertical bob", "/ L", 1, 3, 0.046, 0.022, 0.077, "W"},
    {"sway", "pelvis lateral sway", "cm", 100, 1, 8.5, 5.1, 12.2, "W"},
    {"head_lateral", "head lateral range", "cm", 100, 1, 8.2, 5.3, 11.9, "W"},
    {"wrist_swing", "wrist fore-aft swing", "/ L", 1, 2, 0.41, 0.20, 0.66, "W"},
    {"ball_speed", "stance ball speed in mid-stance", "m/s", 1, 3, 0.06, 0.04, 0.11, "W"},
    {"run_froude", "running: speed / sqrt(g L)", "", 1, 2, kNaN, kNaN, kNaN, "-"},
    {"run_cadence", "running: cadence", "steps/min", 1, 0, kNaN, kNaN, kNaN, "-"},
    {"run_knee_mid_stance", "running: knee, mid-stance minimum", "deg", 1, 1, 13, 0, 26, "R,I"},
    {"run_knee_heel_strike", "running: knee at heel strike", "deg", 1, 1, 32, kNaN, kNaN, "R"},
    {"run_hip_extension", "running: hip extension, largest", "deg", 1, 1, 26, kNaN, kNaN, "R"},
    {"run_flight_share", "running: flight share", "", 1, 2, 0.55, 0.35, kNaN, "R,I"},
    {"run_bob", "running: pelvis vertical oscillation", "/ L", 1, 3, 0.099, kNaN, kNaN, "R"},
    {"sit_trunk_lean", "sitting down: trunk lean, largest", "deg", 1, 1, 20, 15, 30, "S,I"},
    {"sit_height_change", "sitting down: pelvis height change", "/ L", 1, 2, kNaN, kNaN, kNaN, "-"},
    {"stand_trunk_lean", "standing up: trunk lean, largest", "deg", 1, 1, 17, kNaN, kNaN, "S"},
    {"stand_forward_travel", "standing up: pelvis forward travel", "/ L", 1, 2, 0.28, 0.2, kNaN,
     "S,I"},
    {"stand_height_change", "standing up: pelvis rise", "/ L", 1, 2, 0.17, kNaN, kNaN, "S"},
    {"transition_max_speed", "sit/stand: fastest joint", "m/s", 1, 2, 1, kNaN, 8, "S,I"},
    {"max_joint_speed", "fastest joint, whole file", "m/s", 1, 2, kNaN, kNaN, 8, "I"},
    {"jerk", "joint jerk, mean", "m/s^3", 1, 0, kNaN, kNaN, kNaN, "-"},
};

constexpr const char* kKeypointNames[kKeypointCount] = {
    "left_hip",      "right_hip",      "left_knee",  "right_knee",
    "left_ankle",    "right_ankle",    "left_ball",  "right_ball",
    "left_shoulder", "right_shoulder", "left_elbow", "right_elbow",
    "left_wrist",    "right_wrist",    "neck",       "head"};

double Mean(const std::vector<double>& v) {
  if (v.empty()) return kNaN;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}

// Keypoints that are real joints of the track (without a ball the ball
// entries repeat the ankles).
std::vector<int> OwnKeypoints(const KeypointTrack& track) {
  std::vector<int> out;
  for (int k = 0; k < kKeypointCount; ++k) {
    const bool ball = k == Index(Keypoint::kLeftBall) || k == Index(Keypoint::kRightBall);
    if (ball && !track.has_ball) continue;
    out.push_back(k);
  }
  return out;
}

// The fastest of `own`'s keypoints between frames from - 1 and to (both
// within the track): its speed, the keypoint and the frame; speed NaN when
// the range holds no pair of frames.
struct Fastest {
  double speed = kNaN;
  int keypoint = 0;
  int frame = 0;
};
Fastest FastestKeypoint(const KeypointTrack& track, const std::vector<int>& own, int from, int to) {
  Fastest f;
  for (int t = std::max(1, from); t <= to; ++t) {
    for (int k : own) {
      const double v = (track.frames[t][k] - track.frames[t - 1][k]).norm() * track.frame_rate;
      if (std::isnan(f.speed) || v > f.speed) f = {v, k, t};
    }
  }
  return f;
}

// One stride row per stride of `events`.
std::vector<StrideRow> RowsOf(const KeypointTrack& track, const GaitEvents& events,
                              const std::array<FootReference, 2>& feet,
                              const MeasureOptions& options) {
  std::vector<StrideRow> rows;
  const double leg = track.LegLength();
  for (Stride stride : events.strides) {
    if (options.activity == Activity::kWalk) stride.running = false;
    if (options.activity == Activity::kRun) stride.running = true;
    rows.push_back({stride, MeasureStride(track, events, stride, feet, leg)});
  }
  return rows;
}

bool WantsGait(Activity a) {
  return a == Activity::kAuto || a == Activity::kWalk || a == Activity::kRun;
}

std::string Value(Stat stat, double v) {
  if (std::isnan(v)) return "-";
  const StatInfo& info = Info(stat);
  return absl::StrFormat("%.*f", info.decimals, v * info.scale);
}

std::string RealColumn(Stat stat) {
  const StatInfo& info = Info(stat);
  std::string mean = std::isnan(info.real_mean)
                         ? std::string("-")
                         : absl::StrFormat("%.*f", info.decimals, info.real_mean);
  std::string range;
  if (!std::isnan(info.lo) && !std::isnan(info.hi)) {
    range = absl::StrFormat(" (%.*f to %.*f)", info.decimals, info.lo, info.decimals, info.hi);
  } else if (!std::isnan(info.lo)) {
    range = absl::StrFormat(" (>= %.*f)", info.decimals, info.lo);
  } else if (!std::isnan(info.hi)) {
    range = absl::StrFormat(" (<= %.*f)", info.decimals, info.hi);
  }
  return mean + range;
}

}  // namespace

absl::StatusOr<Activity> ParseActivity(std::string_view name) {
  if (name == "auto") return Activity::kAuto;
  if (name == "walk") return Activity::kWalk;
  if (name == "run") return Activity::kRun;
  if (name == "sit") return Activity::kSit;
  if (name == "stand") return Activity::kStand;
  return absl::InvalidArgumentError(absl::StrCat(
      "activity: must be auto, walk, run, sit or stand, got \"", std::string(name), "\""));
}

const StatInfo& Info(Stat stat) { return kStats[static_cast<int>(stat)]; }

bool Outside(Stat stat, double value) {
  if (std::isnan(value)) return false;
  const StatInfo& info = Info(stat);
  const double v = value * info.scale;
  // Compare at the printed precision, so that a figure printed as the bound
  // is inside it.
  const double half = 0.5 * std::pow(10.0, -info.decimals);
  return (!std::isnan(info.lo) && v < info.lo - half) ||
         (!std::isnan(info.hi) && v > info.hi + half);
}

std::vector<StrideRow> StrideRows(const KeypointTrack& track, const MeasureOptions& options) {
  if (!WantsGait(options.activity)) return {};
  const GaitEvents events = FindGait(track, options.gait);
  return RowsOf(track, events, FootReferences(track, events), options);
}

FileMeasure MeasureFile(const KeypointTrack& track, const std::string& path,
                        const MeasureOptions& options) {
  FileMeasure m;
  m.path = path;
  m.layout = track.layout;
  m.frame_rate = track.frame_rate;
  m.metres_per_unit = track.metres_per_unit;
  m.frames = static_cast<int>(track.frames.size());
  m.dropped_frames = track.dropped_frames;
  m.leg_length = track.LegLength();
  m.values.fill(kNaN);

  // Gait: the events found once, for the figures and the curves.
  GaitEvents events;
  std::array<FootReference, 2> feet;
  std::vector<StrideRow> rows;
  if (WantsGait(options.activity)) {
    events = FindGait(track, options.gait);
    feet = FootReferences(track, events);
    rows = RowsOf(track, events, feet, options);
  }
  std::array<std::vector<double>, kStatCount> per_stride;
  auto add = [&](Stat s, double v) {
    if (!std::isnan(v)) per_stride[static_cast<int>(s)].push_back(v);
  };
  for (const StrideRow& row : rows) {
    const StrideStats& st = row.stats;
    if (!row.stride.running) {
      ++m.walk_strides;
      add(Stat::kFroude, st.froude);
      add(Stat::kCadence, st.cadence);
      add(Stat::kStepLength, st.step_length);
      add(Stat::kKneeHeelStrike, st.knee_heel_strike);
      add(Stat::kKneeLoading, st.knee_loading);
      add(Stat::kKneeMidStance, st.knee_mid_stance);
      add(Stat::kKneeSwing, st.knee_swing);
      add(Stat::kHipExtension, st.hip_extension);
      add(Stat::kHipFlexion, st.hip_flexion);
      add(Stat::kPitchHeelStrike, st.pitch_heel_strike);
      add(Stat::kPitchToeOff, st.pitch_toe_off);
      add(Stat::kToeClearance, st.toe_clearance);
      add(Stat::kBob, st.bob);
      add(Stat::kSway, st.sway);
      add(Stat::kHeadLateral, st.head_lateral);
      add(Stat::kWristSwing, st.wrist_swing);
      add(Stat::kBallSpeed, st.ball_speed);
    } else {
      ++m.run_strides;
      add(Stat::kRunFroude, st.froude);
      add(Stat::kRunCadence, st.cadence);
      add(Stat::kRunKneeMidStance, st.knee_mid_stance);
      add(Stat::kRunKneeHeelStrike, st.knee_heel_strike);
      add(Stat::kRunHipExtension, st.hip_extension);
      add(Stat::kRunFlightShare, st.flight_share);
      add(Stat::kRunBob, st.bob);
    }
  }
  for (const StrideRow& row : rows) {
    (row.stride.running ? m.run_cycles : m.walk_cycles)
        .push_back(StrideCurves(track, events, row.stride, feet));
  }

  // Sitting down and standing up.
  const std::vector<int> own = OwnKeypoints(track);
  double transition_speed = kNaN;
  if (options.activity == Activity::kAuto || options.activity == Activity::kSit ||
      options.activity == Activity::kStand) {
    for (const Transition& tr : FindTransitions(track, options.transitions)) {
      const bool sit = tr.kind == TransitionKind::kSitDown;
      if (options.activity == Activity::kSit && !sit) continue;
      if (options.activity == Activity::kStand && sit) continue;
      if (sit) {
        ++m.sit_downs;
        add(Stat::kSitTrunkLean, tr.trunk_lean_deg);
        add(Stat::kSitHeightChange, tr.height_change);
      } else {
        ++m.stand_ups;
        add(Stat::kStandTrunkLean, tr.trunk_lean_deg);
        add(Stat::kStandForwardTravel, tr.forward_travel);
        add(Stat::kStandHeightChange, tr.height_change);
      }
      const double v = FastestKeypoint(track, own, tr.start, tr.end).speed;
      if (!std::isnan(v) && (std::isnan(transition_speed) || v > transition_speed)) {
        transition_speed = v;
      }
    }
  }
  for (int s = 0; s < kStatCount; ++s) m.values[s] = Mean(per_stride[s]);
  m.values[static_cast<int>(Stat::kTransitionMaxSpeed)] = transition_speed;

  // Speed and jerk over the whole file.
  const Fastest fastest = FastestKeypoint(track, own, 1, static_cast<int>(track.frames.size()) - 1);
  if (!std::isnan(fastest.speed)) {
    m.values[static_cast<int>(Stat::kMaxJointSpeed)] = fastest.speed;
    // A file that never moves names no keypoint.
    if (fastest.speed > 0) {
      m.max_speed_keypoint = kKeypointNames[fastest.keypoint];
      m.max_speed_time = fastest.frame / track.frame_rate;
    }
  }
  const double ratio = track.frame_rate / 30.0;
  const int step = std::abs(ratio - std::round(ratio)) < 1e-3 && ratio >= 1.5
                       ? static_cast<int>(std::round(ratio))
                       : 1;
  m.jerk_rate = track.frame_rate / step;
  double jerk_sum = 0;
  int64_t jerk_n = 0;
  const double rate3 = m.jerk_rate * m.jerk_rate * m.jerk_rate;
  for (size_t t = 0; t + 3 * step < track.frames.size(); t += step) {
    for (int k : own) {
      const Vec3d d = track.frames[t + 3 * step][k] - 3 * track.frames[t + 2 * step][k] +
                      3 * track.frames[t + step][k] - track.frames[t][k];
      jerk_sum += d.norm() * rate3;
      ++jerk_n;
    }
  }
  if (jerk_n > 0) m.values[static_cast<int>(Stat::kJerk)] = jerk_sum / jerk_n;
  return m;
}

std::array<StatSummary, kStatCount> Summarise(const std::vector<FileMeasure>& files) {
  std::array<StatSummary, kStatCount> out;
  for (int s = 0; s < kStatCount; ++s) {
    StatSummary& sum = out[s];
    double total = 0;
    for (const FileMeasure& f : files) {
      const double v = f.values[s];
      if (std::isnan(v)) continue;
      if (sum.files == 0) sum.min = sum.max = v;
      sum.min = std::min(sum.min, v);
      sum.max = std::max(sum.max, v);
      total += v;
      ++sum.files;
      if (Outside(static_cast<Stat>(s), v)) ++sum.outside;
    }
    sum.mean = sum.files > 0 ? total / sum.files : kNaN;
    if (sum.files == 0) sum.min = sum.max = kNaN;
  }
  return out;
}

int CountOutside(const std::vector<FileMeasure>& files) {
  int n = 0;
  for (const FileMeasure& f : files) {
    for (int s = 0; s < kStatCount; ++s) n += Outside(static_cast<Stat>(s), f.values[s]);
  }
  return n;
}

void PrintReport(std::FILE* out, const std::vector<FileMeasure>& files,
                 const std::vector<FileMeasure>& references) {
  constexpr char kRow[] = "  %-40s %-10s %10s   %-22s %-4s %s\n";
  for (const FileMeasure& f : files) {
    std::fprintf(out,
                 "%s: %s, %.0f fps, unit %g m, %d frames (%d T-pose frames left out), leg length "
                 "%.3f m, strides: %d walking, %d running; %d sit-down, %d stand-up\n",
                 f.path.c_str(), f.layout.c_str(), f.frame_rate, f.metres_per_unit, f.frames,
                 f.dropped_frames, f.leg_length, f.walk_strides, f.run_strides, f.sit_downs,
                 f.stand_ups);
    std::fprintf(out, kRow, "statistic", "unit", "value", "real (range)", "src", "");
    for (int s = 0; s < kStatCount; ++s) {
      const Stat stat = static_cast<Stat>(s);
      if (std::isnan(f.values[s])) continue;
      std::string value = Value(stat, f.values[s]);
      if (stat == Stat::kMaxJointSpeed) {
        absl::StrAppend(&value, "");
      }
      std::string note = Outside(stat, f.values[s]) ? "OUTSIDE" : "";
      if (stat == Stat::kMaxJointSpeed) {
        note =
            absl::StrCat(note, note.empty() ? "" : " ",
                         absl::StrFormat("(%s at %.2f s)", f.max_speed_keypoint, f.max_speed_time));
      }
      if (stat == Stat::kJerk) note = absl::StrFormat("(at %.0f Hz)", f.jerk_rate);
      std::fprintf(out, kRow, Info(stat).label, Info(stat).unit, value.c_str(),
                   RealColumn(stat).c_str(), Info(stat).source, note.c_str());
    }
  }
  if (files.size() < 2 && references.empty()) return;
  const std::array<StatSummary, kStatCount> sum = Summarise(files);
  const std::array<StatSummary, kStatCount> ref = Summarise(references);
  std::fprintf(
      out, "\nsummary over %zu files (mean of the per-file figures, their range)%s\n", files.size(),
      references.empty()
          ? ""
          : absl::StrFormat("; ref: %zu reference files measured the same way", references.size())
                .c_str());
  constexpr char kSumRow[] = "  %-40s %-10s %-24s %-22s %-4s %-24s %s\n";
  std::fprintf(out, kSumRow, "statistic", "unit", "measured", "real (range)", "src", "ref",
               "outside");
  for (int s = 0; s < kStatCount; ++s) {
    const Stat stat = static_cast<Stat>(s);
    if (sum[s].files == 0 && ref[s].files == 0) continue;
    auto cell = [&](const StatSummary& x) {
      if (x.files == 0) return std::string("-");
      return absl::StrCat(Value(stat, x.mean), " (", Value(stat, x.min), " to ", Value(stat, x.max),
                          ")");
    };
    std::string outside = absl::StrCat(sum[s].outside, " of ", sum[s].files);
    if (Outside(stat, sum[s].mean)) absl::StrAppend(&outside, ", mean OUTSIDE");
    if (stat == Stat::kJerk && ref[s].files > 0 && sum[s].files > 0) {
      outside = absl::StrFormat("%.2f x ref", sum[s].mean / ref[s].mean);
    }
    std::fprintf(out, kSumRow, Info(stat).label, Info(stat).unit, cell(sum[s]).c_str(),
                 RealColumn(stat).c_str(), Info(stat).source, cell(ref[s]).c_str(),
                 outside.c_str());
  }
}

}  // namespace samp::studio::realism
