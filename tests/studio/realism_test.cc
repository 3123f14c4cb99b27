// studio/realism: keypoints, gait events and statistics, sitting down and
// standing up, on synthetic motion with known answers, on our own BVH
// export, and on the real CMU clips when they are present.
#include "studio/realism/realism.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "core/bvh/bvh.h"
#include "core/bvh/export.h"
#include "core/skeleton/skeleton.h"
#include "gtest/gtest.h"
#include "studio/realism/gait.h"
#include "studio/realism/keypoints.h"
#include "studio/realism/plot.h"
#include "studio/realism/transitions.h"
#include "tests/studio/synthetic_clips.h"

namespace samp::studio::realism {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRad = kPi / 180;

// A walker along +Z whose every angle is a known function of the phase phi
// of each leg (the right leg half a cycle behind):
//   thigh from the vertical  theta(phi) = A cos(2 pi phi)       (+ ahead)
//   knee flexion             kappa(phi) = K0 + K1 (1 - cos(2 pi phi)) / 2
//   foot angle               psi(phi)   = -20 deg + P cos(2 pi phi)
// so that the ankle is farthest ahead at phi = 0 (heel strike: knee K0,
// pitch +P) and the ball farthest behind at phi = 0.5 (toe off: pitch -P).
struct SyntheticGait {
  double fps = 60;
  double stride_s = 1.0;  // one stride; the heading window (+-0.5 s) spans it
  double speed = 1.3;     // m/s
  double thigh = 0.45, shank = 0.43, foot = 0.14;  // m, L = 0.88
  double hip_height = 0.9;
  double hip_half_width = 0.09;
  double amplitude_deg = 25;  // A
  double k0_deg = 10, k1_deg = 50;
  double pitch_deg = 30;      // P
  double bob = 0.02;          // m, amplitude (the range is twice it)
  double sway = 0.04;         // m, amplitude
  double head_sway = 0.05;    // m, amplitude
  double wrist_swing = 0.15;  // m, amplitude fore-aft about the shoulder
  double seconds = 6;

  KeypointTrack Build() const {
    KeypointTrack track;
    track.layout = "synthetic";
    track.frame_rate = fps;
    const int n = static_cast<int>(seconds * fps);
    for (int i = 0; i < n; ++i) {
      const double t = i / fps;
      const double cycle = t / stride_s;
      const Vec3d pelvis(sway * std::sin(2 * kPi * cycle),
                         hip_height + bob * std::cos(4 * kPi * cycle), speed * t);
      KeypointFrame f;
      for (Side side : {Side::kLeft, Side::kRight}) {
        const double phi = cycle + (side == Side::kLeft ? 0.0 : 0.5);
        const double c = std::cos(2 * kPi * phi);
        const double theta = amplitude_deg * kRad * c;
        const double kappa = (k0_deg + k1_deg * (1 - c) / 2) * kRad;
        const double psi = (-20 + pitch_deg * c) * kRad;
        const Vec3d hip =
            pelvis + Vec3d(side == Side::kLeft ? hip_half_width : -hip_half_width, 0, 0);
        const Vec3d knee = hip + thigh * Vec3d(0, -std::cos(theta), std::sin(theta));
        const Vec3d ankle =
            knee + shank * Vec3d(0, -std::cos(theta - kappa), std::sin(theta - kappa));
        const Vec3d ball = ankle + foot * Vec3d(0, std::sin(psi), std::cos(psi));
        const double x = side == Side::kLeft ? 0.18 : -0.18;
        const Vec3d shoulder = pelvis + Vec3d(x, 0.5, 0);
        // Arms swing against the same-side leg.
        const Vec3d wrist = shoulder + Vec3d(0, -0.55, -wrist_swing * c);
        f[Index(Hip(side))] = hip;
        f[Index(Knee(side))] = knee;
        f[Index(Ankle(side))] = ankle;
        f[Index(Ball(side))] = ball;
        f[Index(Shoulder(side))] = shoulder;
        f[Index(side == Side::kLeft ? Keypoint::kLeftElbow : Keypoint::kRightElbow)] =
            0.5 * (shoulder + wrist);
        f[Index(Wrist(side))] = wrist;
      }
      f[Index(Keypoint::kNeck)] = pelvis + Vec3d(0, 0.55, 0);
      f[Index(Keypoint::kHead)] =
          Vec3d(head_sway * std::sin(2 * kPi * cycle), pelvis.y() + 0.7, pelvis.z());
      track.frames.push_back(f);
    }
    return track;
  }
};

double Fig(const FileMeasure& m, Stat s) { return m.values[static_cast<int>(s)]; }

TEST(RealismSyntheticGait, FindsTheKnownEventsAndFigures) {
  const SyntheticGait gait;
  const KeypointTrack track = gait.Build();
  const double leg = gait.thigh + gait.shank;
  EXPECT_NEAR(track.LegLength(), leg, 1e-9);

  const GaitEvents events = FindGait(track);
  ASSERT_GE(events.strides.size(), 6u);
  for (const Stride& stride : events.strides) {
    // Heel strikes where the leg's phase is whole, toe offs where it is half.
    const double shift = stride.side == Side::kLeft ? 0.0 : 0.5;
    const double hs_cycle = stride.heel_strike / gait.fps / gait.stride_s + shift;
    const double to_cycle = stride.toe_off / gait.fps / gait.stride_s + shift;
    EXPECT_NEAR(hs_cycle - std::round(hs_cycle), 0, 1.0 / gait.fps);
    EXPECT_NEAR(to_cycle - std::round(to_cycle - 0.5) - 0.5, 0, 1.0 / gait.fps);
    EXPECT_EQ(stride.next_heel_strike - stride.heel_strike, 60);
  }

  MeasureOptions options;
  options.activity = Activity::kWalk;  // the synthetic feet glide: no contact to tell by
  const FileMeasure m = MeasureFile(track, "synthetic", options);
  EXPECT_NEAR(Fig(m, Stat::kCadence), 120.0 / gait.stride_s, 1e-6);
  EXPECT_NEAR(Fig(m, Stat::kStepLength), gait.speed * gait.stride_s / 2 / leg, 1e-3);
  EXPECT_NEAR(Fig(m, Stat::kFroude), gait.speed / std::sqrt(kGravity * leg), 1e-3);
  EXPECT_NEAR(Fig(m, Stat::kKneeHeelStrike), gait.k0_deg, 0.05);
  // Flexion only grows from heel strike to toe off: the loading peak and the
  // later minimum are both at a quarter of the cycle (the first half of stance).
  EXPECT_NEAR(Fig(m, Stat::kKneeLoading), gait.k0_deg + gait.k1_deg / 2, 0.5);
  EXPECT_NEAR(Fig(m, Stat::kKneeMidStance), gait.k0_deg + gait.k1_deg / 2, 0.5);
  EXPECT_NEAR(Fig(m, Stat::kKneeSwing), gait.k0_deg + gait.k1_deg, 0.05);
  EXPECT_NEAR(Fig(m, Stat::kHipFlexion), gait.amplitude_deg, 0.05);
  EXPECT_NEAR(Fig(m, Stat::kHipExtension), gait.amplitude_deg, 0.05);
  EXPECT_NEAR(Fig(m, Stat::kPitchHeelStrike), gait.pitch_deg, 0.5);
  EXPECT_NEAR(Fig(m, Stat::kPitchToeOff), -gait.pitch_deg, 0.5);
  EXPECT_NEAR(Fig(m, Stat::kBob), 2 * gait.bob / leg, 1e-3);
  EXPECT_NEAR(Fig(m, Stat::kSway), 2 * gait.sway, 1e-3);
  EXPECT_NEAR(Fig(m, Stat::kHeadLateral), 2 * gait.head_sway, 1e-3);
  EXPECT_NEAR(Fig(m, Stat::kWristSwing), 2 * gait.wrist_swing / leg, 1e-3);
  EXPECT_EQ(m.run_strides, 0);

  // The cycle curves start at heel strike.
  ASSERT_FALSE(m.walk_cycles.empty());
  EXPECT_NEAR(m.walk_cycles[0].knee[0], gait.k0_deg, 0.05);
  EXPECT_NEAR(m.walk_cycles[0].knee[50], gait.k0_deg + gait.k1_deg, 0.05);
  EXPECT_NEAR(m.walk_cycles[0].hip[50], -gait.amplitude_deg, 0.05);
  EXPECT_NEAR(m.walk_cycles[0].toe_off_percent, 50, 2);
}

TEST(RealismSyntheticGait, TracksTheDirectionOfTravel) {
  // The same walk turned to travel along -X: nothing depends on the axes.
  const SyntheticGait gait;
  KeypointTrack track = gait.Build();
  for (KeypointFrame& f : track.frames) {
    for (Vec3d& p : f) p = Vec3d(-p.z(), p.y(), p.x());
  }
  MeasureOptions options;
  options.activity = Activity::kWalk;
  const FileMeasure m = MeasureFile(track, "turned", options);
  EXPECT_NEAR(Fig(m, Stat::kKneeHeelStrike), gait.k0_deg, 0.05);
  EXPECT_NEAR(Fig(m, Stat::kHipExtension), gait.amplitude_deg, 0.05);
  EXPECT_NEAR(Fig(m, Stat::kSway), 2 * gait.sway, 1e-3);
}

TEST(RealismSyntheticGait, SlowerThanGaitHasNoStrides) {
  SyntheticGait gait;
  gait.speed = 0.1;  // Froude 0.03
  const GaitEvents events = FindGait(gait.Build());
  EXPECT_TRUE(events.strides.empty());
}

TEST(RealismSyntheticGait, FlaggedFiguresAreThoseOutsideTheRange) {
  SyntheticGait gait;  // knee at heel strike 10 deg: real 19-25
  MeasureOptions options;
  options.activity = Activity::kWalk;
  const FileMeasure m = MeasureFile(gait.Build(), "synthetic", options);
  EXPECT_TRUE(Outside(Stat::kKneeHeelStrike, Fig(m, Stat::kKneeHeelStrike)));
  gait.k0_deg = 22;
  const FileMeasure inside = MeasureFile(gait.Build(), "synthetic", options);
  EXPECT_FALSE(Outside(Stat::kKneeHeelStrike, Fig(inside, Stat::kKneeHeelStrike)));
  EXPECT_GT(CountOutside({m}), CountOutside({inside}));
}

// A person rising from a seat: seated (thighs horizontal) for 1 s, then over
// 1 s the pelvis goes forward by `forward` and up by `rise` while the trunk
// leans forward up to `lean` deg and back upright, then stands for 1 s.
KeypointTrack StandUp(double forward, double rise, double lean_deg) {
  KeypointTrack track;
  track.layout = "synthetic";
  track.frame_rate = 30;
  const double thigh = 0.45, shank = 0.45;
  for (int i = 0; i < 90; ++i) {
    const double s = std::clamp((i - 30) / 30.0, 0.0, 1.0);  // progress of the rise
    const double ease = (1 - std::cos(kPi * s)) / 2;
    const Vec3d pelvis(0, 0.9 - rise * (1 - ease), forward * ease);
    const double lean = lean_deg * kRad * std::sin(kPi * s);
    KeypointFrame f;
    for (Side side : {Side::kLeft, Side::kRight}) {
      const double x = side == Side::kLeft ? 0.09 : -0.09;
      const Vec3d hip = pelvis + Vec3d(x, 0, 0);
      const Vec3d ankle(x, 0.0, forward);  // the feet stay where the hips end
      // The knee from two-bone geometry in the sagittal plane.
      const Vec3d d = ankle - hip;
      const double len = d.norm();
      const double a = (thigh * thigh - shank * shank + len * len) / (2 * len);
      const double h = std::sqrt(std::max(0.0, thigh * thigh - a * a));
      const Vec3d along = d / len;
      const Vec3d perp = Vec3d(1, 0, 0).cross(along).normalized();  // ahead of the line
      const Vec3d knee = hip + a * along + h * (perp.z() > 0 ? perp : -perp);
      f[Index(Hip(side))] = hip;
      f[Index(Knee(side))] = knee;
      f[Index(Ankle(side))] = ankle;
      f[Index(Ball(side))] = ankle + Vec3d(0, 0, 0.14);
      const Vec3d shoulder = pelvis + Vec3d(2 * x, 0.5 * std::cos(lean), 0.5 * std::sin(lean));
      f[Index(Shoulder(side))] = shoulder;
      f[Index(side == Side::kLeft ? Keypoint::kLeftElbow : Keypoint::kRightElbow)] =
          shoulder + Vec3d(0, -0.28, 0);
      f[Index(Wrist(side))] = shoulder + Vec3d(0, -0.55, 0);
    }
    f[Index(Keypoint::kNeck)] = pelvis + 0.55 * Vec3d(0, std::cos(lean), std::sin(lean));
    f[Index(Keypoint::kHead)] = pelvis + 0.7 * Vec3d(0, std::cos(lean), std::sin(lean));
    track.frames.push_back(f);
  }
  return track;
}

TEST(RealismTransitions, MeasuresAStandUp) {
  const KeypointTrack track = StandUp(/*forward=*/0.25, /*rise=*/0.3, /*lean_deg=*/25);
  const double leg = track.LegLength();
  const std::vector<Transition> found = FindTransitions(track);
  ASSERT_EQ(found.size(), 1u);
  const Transition& tr = found[0];
  EXPECT_EQ(tr.kind, TransitionKind::kStandUp);
  EXPECT_NEAR(tr.trunk_lean_deg, 25, 0.5);
  // From where it starts to move (frame 30) to 90 % of the rise: the eased
  // profile has covered 90 % of its forward travel there too.
  // The eased start is slower than settle_speed (0.1 m/s) for a frame or two.
  EXPECT_GE(tr.start, 30);
  EXPECT_LE(tr.start, 33);
  EXPECT_NEAR(tr.forward_travel, 0.9 * 0.25 / leg, 0.02);
  EXPECT_NEAR(tr.height_change, 0.9 * 0.3 / leg, 0.02);
}

TEST(RealismTransitions, TimeReversedIsASitDown) {
  KeypointTrack track = StandUp(0.25, 0.3, 25);
  std::reverse(track.frames.begin(), track.frames.end());
  const std::vector<Transition> found = FindTransitions(track);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, TransitionKind::kSitDown);
  EXPECT_NEAR(found[0].trunk_lean_deg, 25, 0.5);
  EXPECT_LT(found[0].height_change, -0.2);
}

// Lying on a bed, then sitting up on its edge and standing: the lying body
// (trunk horizontal, pelvis a little higher on the mattress) is neither a
// seat nor a standing height, so the only transition is the stand-up.
TEST(RealismTransitions, LyingIsNoSeatAndNoStandingHeight) {
  const KeypointTrack rise = StandUp(0.25, 0.3, 25);
  KeypointTrack track = rise;
  track.frames.clear();
  KeypointFrame lying = rise.frames[0];
  const Vec3d pelvis = lying[Index(Keypoint::kLeftHip)] / 2 + lying[Index(Keypoint::kRightHip)] / 2;
  for (Vec3d& p : lying) p += Vec3d(0, 0.12, -0.3);  // onto the mattress
  lying[Index(Keypoint::kNeck)] = pelvis + Vec3d(0, 0.12, -0.3 - 0.55);
  lying[Index(Keypoint::kHead)] = pelvis + Vec3d(0, 0.12, -0.3 - 0.7);
  for (int i = 0; i < 60; ++i) track.frames.push_back(lying);
  for (int i = 0; i < 45; ++i) track.frames.push_back(rise.frames[0]);
  track.frames.insert(track.frames.end(), rise.frames.begin(), rise.frames.end());
  const std::vector<Transition> found = FindTransitions(track);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, TransitionKind::kStandUp);
  EXPECT_NEAR(found[0].forward_travel, 0.9 * 0.25 / track.LegLength(), 0.02);
}

// Standing up and running off: a runner in flight (both feet off the floor)
// is higher than standing, and no standing height: the rise ends where it
// does without the run.
TEST(RealismTransitions, ARunnersFlightIsNoStandingHeight) {
  KeypointTrack track = StandUp(0.25, 0.3, 25);
  const int rise_frames = static_cast<int>(track.frames.size());
  const KeypointFrame standing = track.frames.back();
  for (int i = 0; i < 30; ++i) {
    KeypointFrame f = standing;
    if (i % 6 >= 3) {
      for (Vec3d& p : f) p.y() += 0.12;  // thrown up, both feet well off the floor
    }
    track.frames.push_back(f);
  }
  const std::vector<Transition> found = FindTransitions(track);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].kind, TransitionKind::kStandUp);
  EXPECT_LT(found[0].end, rise_frames);
  EXPECT_NEAR(found[0].height_change, 0.9 * 0.3 / track.LegLength(), 0.02);
}

// Nor is a runner's stance (a foot on the floor) at running speed, where
// the pelvis may be higher than standing too.
TEST(RealismTransitions, ARunIsNoStandingHeight) {
  KeypointTrack track = StandUp(0.25, 0.3, 25);
  const int rise_frames = static_cast<int>(track.frames.size());
  const KeypointFrame standing = track.frames.back();
  for (int i = 1; i <= 45; ++i) {
    KeypointFrame f = standing;
    for (Vec3d& p : f) p.z() += 3.0 * i / track.frame_rate;  // 3 m/s
    if (i > 15) {  // up to speed (the speed is taken over +-0.5 s)
      for (Keypoint k :
           {Keypoint::kLeftHip, Keypoint::kRightHip, Keypoint::kNeck, Keypoint::kHead}) {
        f[Index(k)].y() += 0.06;
      }
    }
    track.frames.push_back(f);
  }
  const std::vector<Transition> found = FindTransitions(track);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_LT(found[0].end, rise_frames);
  EXPECT_NEAR(found[0].height_change, 0.9 * 0.3 / track.LegLength(), 0.02);
}

TEST(RealismTransitions, AWalkHasNone) {
  EXPECT_TRUE(FindTransitions(SyntheticGait().Build()).empty());
}

TEST(RealismKeypoints, OurExportReadsBackAsTheClip) {
  absl::StatusOr<skeleton::Skeleton> skel = skeleton::Skeleton::Create();
  ASSERT_TRUE(skel.ok());
  // Arms lowered (CleanWalk's rest arms are a T-pose, which reading drops).
  const clip::Clip clip = testing::CleanWalk(*skel, 90, -70);
  absl::StatusOr<bvh::Bvh> exported = bvh::ExportClipBvh(clip);
  ASSERT_TRUE(exported.ok()) << exported.status();
  EXPECT_EQ(*RecogniseLayout(*exported), "samp");
  absl::StatusOr<KeypointTrack> from_bvh = KeypointsFromBvh(*exported);
  ASSERT_TRUE(from_bvh.ok()) << from_bvh.status();
  const KeypointTrack from_clip = KeypointsFromClip(clip);
  EXPECT_EQ(from_bvh->metres_per_unit, 1.0);
  EXPECT_TRUE(from_bvh->has_ball);
  ASSERT_EQ(from_bvh->frames.size(), from_clip.frames.size());
  for (size_t t = 0; t < from_clip.frames.size(); ++t) {
    for (int k = 0; k < kKeypointCount; ++k) {
      EXPECT_LT((from_bvh->frames[t][k] - from_clip.frames[t][k]).norm(), 1e-4)
          << "frame " << t << " keypoint " << k;
    }
  }
}

TEST(RealismKeypoints, LeadingTPoseFramesAreDropped) {
  absl::StatusOr<skeleton::Skeleton> skel = skeleton::Skeleton::Create();
  ASSERT_TRUE(skel.ok());
  clip::Clip clip = testing::CleanWalk(*skel, 30, -70);
  const clip::Clip t_pose = testing::CleanWalk(*skel, 1, 0);
  clip.frames.insert(clip.frames.begin(), t_pose.frames[0]);
  absl::StatusOr<bvh::Bvh> exported = bvh::ExportClipBvh(clip);
  ASSERT_TRUE(exported.ok()) << exported.status();
  absl::StatusOr<KeypointTrack> track = KeypointsFromBvh(*exported);
  ASSERT_TRUE(track.ok()) << track.status();
  EXPECT_EQ(track->dropped_frames, 1);
  EXPECT_EQ(track->frames.size(), 30u);
  BvhReadOptions keep;
  keep.drop_t_pose = false;
  EXPECT_EQ(KeypointsFromBvh(*exported, keep)->frames.size(), 31u);
}

TEST(RealismKeypoints, UnitsComeFromTheLegLength) {
  absl::StatusOr<skeleton::Skeleton> skel = skeleton::Skeleton::Create();
  ASSERT_TRUE(skel.ok());
  absl::StatusOr<bvh::Bvh> bvh = bvh::ExportClipBvh(testing::CleanWalk(*skel, 10, -70));
  ASSERT_TRUE(bvh.ok());
  const double metres = KeypointsFromBvh(*bvh)->LegLength();
  for (double unit : {0.01, 0.0254}) {
    bvh::Bvh scaled = *bvh;
    for (bvh::BvhJoint& j : scaled.joints) {
      j.offset /= unit;
      if (j.end_site) *j.end_site /= unit;
    }
    for (int t = 0; t < scaled.num_frames; ++t) {
      for (int c = 0; c < 3; ++c) scaled.motion[t * scaled.NumChannels() + c] /= unit;
    }
    absl::StatusOr<KeypointTrack> track = KeypointsFromBvh(scaled);
    ASSERT_TRUE(track.ok());
    EXPECT_DOUBLE_EQ(track->metres_per_unit, unit);
    EXPECT_NEAR(track->LegLength(), metres, 1e-4);
  }
}

TEST(RealismKeypoints, UnknownLayoutIsAnError) {
  bvh::Bvh bvh;
  bvh::BvhJoint root;
  root.name = "Root";
  bvh.joints.push_back(root);
  bvh.num_frames = 1;
  EXPECT_FALSE(RecogniseLayout(bvh).ok());
  EXPECT_FALSE(KeypointsFromBvh(bvh).ok());
}

TEST(RealismPlot, WritesAPng) {
  SyntheticGait gait;
  MeasureOptions options;
  options.activity = Activity::kWalk;
  const FileMeasure m = MeasureFile(gait.Build(), "synthetic", options);
  const std::string path =
      (std::filesystem::temp_directory_path() / "realism_test_plot.png").string();
  ASSERT_TRUE(WriteGaitPlot({PlotGroup{"synthetic", {m}}}, path).ok());
  EXPECT_GT(std::filesystem::file_size(path), 10000u);
  std::filesystem::remove(path);
  EXPECT_FALSE(WriteGaitPlot({PlotGroup{"none", {}}}, path).ok());
}

// ---------------------------------------------------------------------------
// The real clips (docs/quality.md, "Realism: the real figures").

std::string MocapDir() { return SAMP_MOCAP_DIR; }

std::vector<FileMeasure> MeasureReal(const std::vector<std::string>& names) {
  std::vector<FileMeasure> out;
  for (const std::string& name : names) {
    const std::string path = MocapDir() + "/" + name;
    absl::StatusOr<KeypointTrack> track = ReadKeypoints(path);
    EXPECT_TRUE(track.ok()) << track.status();
    if (track.ok()) out.push_back(MeasureFile(*track, path));
  }
  return out;
}

#define SKIP_WITHOUT_MOCAP()                                                        \
  if (!std::filesystem::exists(MocapDir() + "/README.md")) {                        \
    GTEST_SKIP() << "the CMU clips are not at " << MocapDir() << " (shared/mocap)"; \
  }

TEST(RealismMocap, WalkingTakesAgreeWithTheRealTable) {
  SKIP_WITHOUT_MOCAP();
  const std::vector<FileMeasure> takes =
      MeasureReal({"cmu_iclone/005_01.bvh", "cmu_iclone/006_01.bvh", "cmu_iclone/007_02.bvh",
                   "cmu_iclone/007_03.bvh", "cmu_iclone/007_04.bvh", "cmu_iclone/007_05.bvh",
                   "cmu_iclone/007_06.bvh"});
  ASSERT_EQ(takes.size(), 7u);
  int strides = 0;
  for (const FileMeasure& f : takes) {
    EXPECT_EQ(f.layout, "cc_base");
    EXPECT_DOUBLE_EQ(f.metres_per_unit, 0.01);
    EXPECT_NEAR(f.leg_length, 0.975, 0.01);  // the CC_Base body's
    EXPECT_GE(f.walk_strides, 2) << f.path;
    EXPECT_EQ(f.run_strides, 0) << f.path;
    EXPECT_EQ(f.sit_downs + f.stand_ups, 0) << f.path;
    strides += f.walk_strides;
  }
  EXPECT_GE(strides, 20);
  const std::array<StatSummary, kStatCount> sum = Summarise(takes);
  for (int s = static_cast<int>(Stat::kFroude); s <= static_cast<int>(Stat::kBallSpeed); ++s) {
    const auto stat = static_cast<realism::Stat>(s);
    EXPECT_EQ(sum[s].files, 7) << Info(stat).key;
    // The mean of the per-take means lies in the range of the real table,
    // and most takes do (these 7 are not all of its 12; see docs/quality.md).
    EXPECT_FALSE(Outside(stat, sum[s].mean)) << Info(stat).key << " " << sum[s].mean;
    EXPECT_LE(sum[s].outside, 2) << Info(stat).key;
  }
}

TEST(RealismMocap, RunningHasFlightAndALongStance) {
  SKIP_WITHOUT_MOCAP();
  const std::vector<FileMeasure> run = MeasureReal({"cmu_sl/cmu_09_01_run_30fps.bvh"});
  ASSERT_EQ(run.size(), 1u);
  EXPECT_EQ(run[0].layout, "second_life");
  EXPECT_DOUBLE_EQ(run[0].metres_per_unit, 0.0254);
  EXPECT_EQ(run[0].walk_strides, 0);
  ASSERT_GE(run[0].run_strides, 1);
  EXPECT_FALSE(Outside(Stat::kRunFlightShare, Fig(run[0], Stat::kRunFlightShare)));
  EXPECT_FALSE(Outside(Stat::kRunKneeMidStance, Fig(run[0], Stat::kRunKneeMidStance)));
  // The take's own figure is the table's.
  EXPECT_NEAR(Fig(run[0], Stat::kRunBob), Info(Stat::kRunBob).real_mean, 0.0005);
}

TEST(RealismMocap, SitDownAndStandUpAgreeWithTheRealFigures) {
  SKIP_WITHOUT_MOCAP();
  const std::vector<FileMeasure> clips =
      MeasureReal({"cmu_sl/cmu_13_01_sit_down_15fps.bvh", "cmu_sl/cmu_13_01_stand_up_15fps.bvh"});
  ASSERT_EQ(clips.size(), 2u);
  const FileMeasure& sit = clips[0];
  const FileMeasure& stand = clips[1];
  EXPECT_EQ(sit.sit_downs, 1);
  EXPECT_EQ(sit.stand_ups, 0);
  EXPECT_EQ(stand.sit_downs, 0);
  EXPECT_EQ(stand.stand_ups, 1);
  EXPECT_NEAR(Fig(sit, Stat::kSitTrunkLean), 20, 3);
  EXPECT_NEAR(Fig(stand, Stat::kStandTrunkLean), 17, 3);
  EXPECT_NEAR(Fig(stand, Stat::kStandForwardTravel), 0.28, 0.03);
  EXPECT_NEAR(Fig(stand, Stat::kStandHeightChange), 0.17, 0.03);
  for (const FileMeasure& f : clips) {
    EXPECT_LT(Fig(f, Stat::kMaxJointSpeed), 1.2) << f.path;
    EXPECT_EQ(CountOutside({f}), 0) << f.path;
  }
}

}  // namespace
}  // namespace samp::studio::realism
